#include "server/http/http_connection.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <string>

namespace quadgrasp::server {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

namespace {

thread_local ConnectionControl* t_current = nullptr;

// Waits for `events` on fd up to `timeout`; false on timeout or error.
bool wait_for(int fd, short events, milliseconds timeout) {
  pollfd p{fd, events, 0};
  for (;;) {
    const int n = ::poll(&p, 1, int(std::max<int64_t>(0, timeout.count())));
    if (n < 0 && errno == EINTR) continue;
    return n > 0;
  }
}

void address(const sockaddr_storage& a, std::string& ip, int& port) {
  char buf[INET6_ADDRSTRLEN] = "";
  if (a.ss_family == AF_INET) {
    const auto* v4 = reinterpret_cast<const sockaddr_in*>(&a);
    ::inet_ntop(AF_INET, &v4->sin_addr, buf, sizeof buf);
    port = ntohs(v4->sin_port);
  } else if (a.ss_family == AF_INET6) {
    const auto* v6 = reinterpret_cast<const sockaddr_in6*>(&a);
    ::inet_ntop(AF_INET6, &v6->sin6_addr, buf, sizeof buf);
    port = ntohs(v6->sin6_port);
  }
  ip = buf;
}

// httplib's own ThreadPool, counting the connections that wait for a thread.
class CountingTaskQueue : public httplib::TaskQueue {
 public:
  CountingTaskQueue(size_t threads, std::atomic<size_t>& waiting)
      : pool_(threads), waiting_(waiting) {}
  void enqueue(std::function<void()> fn) override {
    waiting_.fetch_add(1);
    pool_.enqueue([this, fn = std::move(fn)] {
      waiting_.fetch_sub(1);
      fn();
    });
  }
  void shutdown() override { pool_.shutdown(); }

 private:
  httplib::ThreadPool pool_;
  std::atomic<size_t>& waiting_;
};

}  // namespace

// The socket, read through a buffer (httplib reads request lines a byte at a time),
// under the connection's limits.
class GuardedStream final : public httplib::Stream {
 public:
  GuardedStream(int fd, const ConnectionLimits& limits, ConnectionControl& control)
      : fd_(fd), limits_(limits), control_(control) {}

  void begin_request() {
    deadline_ = Clock::now() + limits_.receive_timeout;
    in_headers_ = true;
    header_bytes_ = 0;
    writing_ = false;
  }
  void end_headers() {
    in_headers_ = false;
    body_bytes_ = 0;
  }
  bool buffered() const { return off_ < len_; }

  bool is_readable() const override {
    return buffered() || wait_for(fd_, POLLIN, limits_.io_timeout);
  }
  bool is_writable() const override { return wait_for(fd_, POLLOUT, limits_.io_timeout); }

  ssize_t read(char* ptr, size_t size) override {
    // What is held goes first (a "100 Continue" the client waits for). Reading again
    // ends a write phase: the answer that follows a "100 Continue" is a write of its
    // own, with its own deadline from its first byte.
    if (!flush()) return -1;
    writing_ = false;
    if (in_headers_ && header_bytes_ >= limits_.max_header_bytes) return -1;
    if (!in_headers_ && body_bytes_ >= limits_.max_body_input_bytes) {
      control_.input_limited_ = true;
      return -1;
    }
    if (!buffered()) {
      const auto left = std::chrono::duration_cast<milliseconds>(deadline_ - Clock::now());
      if (left.count() <= 0) {
        control_.timed_out_ = true;
        return -1;
      }
      if (!wait_for(fd_, POLLIN, std::min(left, limits_.io_timeout))) {
        if (left <= limits_.io_timeout)
          control_.timed_out_ = true;  // the wait ran into the deadline
        return -1;
      }
      if (size >= buffer_.size()) {  // a large body read: no copy
        const ssize_t n =
            recv_some(ptr, std::min(size, limits_.max_body_input_bytes - body_bytes_));
        if (n > 0) body_bytes_ += size_t(n);
        return n;
      }
      const ssize_t n = recv_some(buffer_.data(), buffer_.size());
      if (n <= 0) return n;
      off_ = 0;
      len_ = size_t(n);
    }
    const size_t n = std::min(size, len_ - off_);
    std::memcpy(ptr, buffer_.data() + off_, n);
    off_ += n;
    if (in_headers_)
      header_bytes_ += n;
    else
      body_bytes_ += n;
    return ssize_t(n);
  }

  // An answer is held until it is complete (flush()) and then sent in one go: httplib
  // writes the status line and headers, then the body, and a process killed between
  // the two left a proxy (nginx) holding a header it had already passed on, so that it
  // could not retry the request on another replica and its client got a truncated 200.
  // An answer longer than kHeldBytes is sent as it is written.
  ssize_t write(const char* ptr, size_t size) override {
    if (held_.size() + size <= kHeldBytes) {
      held_.append(ptr, size);
      return ssize_t(size);
    }
    if (!flush()) return -1;
    return send_all(ptr, size) ? ssize_t(size) : -1;
  }

  // Sends what write() holds; false when the client stopped taking it.
  bool flush() {
    if (held_.empty()) return true;
    const bool sent = send_all(held_.data(), held_.size());
    held_.clear();
    return sent;
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    if (::getpeername(fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0) address(a, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0) address(a, ip, port);
  }
  socket_t socket() const override { return fd_; }

 private:
  static constexpr size_t kHeldBytes = 256 * 1024;

  // All of [ptr, ptr + size) within the answer's write deadline, or false.
  bool send_all(const char* ptr, size_t size) {
    if (!writing_) {
      writing_ = true;
      write_deadline_ = Clock::now() + limits_.receive_timeout;
    }
    while (size > 0) {
      const auto left = std::chrono::duration_cast<milliseconds>(write_deadline_ - Clock::now());
      if (left.count() <= 0 || !wait_for(fd_, POLLOUT, std::min(left, limits_.io_timeout)))
        return false;
      const ssize_t n = ::send(fd_, ptr, size, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      ptr += n;
      size -= size_t(n);
    }
    return true;
  }

  ssize_t recv_some(char* ptr, size_t size) {
    for (;;) {
      const ssize_t n = ::recv(fd_, ptr, size, 0);
      if (n < 0 && errno == EINTR) continue;
      return n;
    }
  }

  int fd_;
  const ConnectionLimits& limits_;
  ConnectionControl& control_;
  std::array<char, 16 * 1024> buffer_{};
  size_t off_ = 0, len_ = 0;
  std::string held_;  // the answer so far (write())
  Clock::time_point deadline_{}, write_deadline_{};
  bool in_headers_ = true, writing_ = false;
  size_t header_bytes_ = 0, body_bytes_ = 0;
};

GuardedServer::GuardedServer(const ConnectionLimits& limits, int threads) : limits_(limits) {
  new_task_queue = [this, threads] { return new CountingTaskQueue(size_t(threads), waiting_); };
  set_tcp_nodelay(true);
  // httplib's default also sets SO_REUSEPORT, which lets a second server bind the same
  // port and silently take half the connections: keep SO_REUSEADDR only (a restart
  // must not wait for TIME_WAIT).
  set_socket_options([](socket_t sock) {
    const int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  // httplib sets these on accepted sockets (SO_RCVTIMEO / SO_SNDTIMEO); our stream polls
  // with the same limits.
  const auto io_s = limits.io_timeout.count() / 1000,
             io_us = (limits.io_timeout.count() % 1000) * 1000;
  set_read_timeout(io_s, io_us);
  set_write_timeout(io_s, io_us);
  // Only for the Keep-Alive header httplib writes ("timeout=5, max=1000"); our loop
  // applies them.
  set_keep_alive_max_count(limits.keep_alive_requests);
  set_keep_alive_timeout(std::max<time_t>(1, time_t(limits.keep_alive.count() / 1000)));
}

ConnectionControl* GuardedServer::current() {
  return t_current;
}

int GuardedServer::bind(const std::string& host, int port) {
  const int bound = port == 0 ? bind_to_any_port(host) : (bind_to_port(host, port) ? port : -1);
  if (bound >= 0) ::listen(svr_sock_, 1024);  // re-listen: raises httplib's backlog of 5
  return bound;
}

bool GuardedServer::serve() {
  return listen_after_bind();
}

void GuardedServer::drain() {
  if (!draining_.exchange(true)) stop();
}

bool GuardedServer::wait_for_request(socket_t sock, bool first, bool buffered) {
  if (buffered) return true;  // a pipelined request
  const auto limit = first ? std::max(limits_.io_timeout, limits_.keep_alive) : limits_.keep_alive;
  const auto start = Clock::now(), until = start + limit;
  for (;;) {
    const auto left = std::chrono::duration_cast<milliseconds>(until - Clock::now());
    if (wait_for(sock, POLLIN, std::min(left, milliseconds(50)))) return true;
    if (draining_.load() || Clock::now() >= until) return false;
    // An idle connection gives its thread up to one that waits for it (a new one after a
    // second of silence: it may just be slow to send its first request).
    if (waiting_.load() > 0 && (!first || Clock::now() - start > std::chrono::seconds(1)))
      return false;
  }
}

bool GuardedServer::process_and_close_socket(socket_t sock) {
  open_.fetch_add(1);
  const int one = 1;
  ::setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  ConnectionControl control;
  GuardedStream stream(sock, limits_, control);
  t_current = &control;
  bool linger = false;
  for (size_t served = 0; served < limits_.keep_alive_requests; ++served) {
    if (!wait_for_request(sock, served == 0, stream.buffered())) break;
    control = ConnectionControl();
    control.start_ = Clock::now();
    stream.begin_request();
    if (on_request_begin) on_request_begin(control);
    const bool last = served + 1 == limits_.keep_alive_requests || draining_.load();
    bool client_closes = false;
    const bool ok = process_request(stream, last, client_closes,
                                    [&](httplib::Request&) { stream.end_headers(); });
    const bool sent = stream.flush();
    if (on_request_end) on_request_end(control);
    if (!ok || !sent || client_closes || last || control.closing()) {
      linger = ok && sent && control.closing();
      break;
    }
  }
  t_current = nullptr;
  close_socket(sock, linger);
  open_.fetch_sub(1);
  return true;
}

void GuardedServer::close_socket(socket_t sock, bool linger) {
  if (linger) {
    // Let the answer reach the client before unread input turns the close into a reset.
    ::shutdown(sock, SHUT_WR);
    const auto until = Clock::now() + limits_.linger;
    std::array<char, 16 * 1024> sink;
    size_t drained = 0;
    while (drained < (size_t{4} << 20)) {
      const auto left = std::chrono::duration_cast<milliseconds>(until - Clock::now());
      if (left.count() <= 0 || !wait_for(sock, POLLIN, left)) break;
      const ssize_t n = ::recv(sock, sink.data(), sink.size(), 0);
      if (n <= 0) break;
      drained += size_t(n);
    }
  } else {
    ::shutdown(sock, SHUT_RDWR);
  }
  ::close(sock);
}

}  // namespace quadgrasp::server
