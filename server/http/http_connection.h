// cpp-httplib's Server with our own connection loop, for what 0.11 cannot do itself.
//
// httplib::Server::process_and_close_socket() is virtual; GuardedServer replaces it
// with a loop over its own socket Stream, and otherwise leaves request parsing,
// routing and response writing to httplib. What that buys (DESIGN §2):
//  - A connection can be closed after an answer (close_after_response()), e.g. when a
//    body was refused unread (413 by Content-Length, 401, 415): httplib would read the
//    rest of the body as the next request. It is closed "lingering" (shutdown for
//    writing, then unread input drained for a moment) so the client gets the answer
//    instead of a reset.
//  - Each request has a receive deadline from its first byte (receive_timeout): a client
//    that trickles headers or body one byte at a time is cut off when it passes, not
//    after every read's own io_timeout. The request line and headers may take at most
//    max_header_bytes (httplib 0.11 grows a line without limit).
//  - Idle keep-alive connections end after keep_alive, at once when connections are
//    waiting for a free HTTP thread (so idle clients cannot starve new ones; a new
//    connection that sent nothing for a second yields too), and at once on drain().
//  - An answer goes out in one send() once it is complete (up to 256 KiB), not as a
//    header and then a body: a replica killed between the two left nginx a header it had
//    passed on, so it could not retry the request elsewhere (a truncated 200).
//  - TCP_NODELAY on every accepted socket (DESIGN §2: 287 vs 28,000 requests/s), a
//    listen backlog of 1024 instead of httplib's compiled-in 5, and no SO_REUSEPORT
//    (httplib's default: a second server could bind the same port).
// One thread per connection, `threads` of them (httplib's model); connections beyond
// wait in the accept queue. Thread-safe as httplib::Server is.
#pragma once

#include <httplib.h>
// httplib.h includes <resolv.h>, whose `_res` macro breaks Eigen's headers (a parameter
// of that name) in any file that includes both.
#undef _res

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>

namespace quadgrasp::server {

struct ConnectionLimits {
  std::chrono::milliseconds io_timeout{10'000};  // one read or write
  std::chrono::milliseconds keep_alive{5'000};   // idle between requests
  size_t keep_alive_requests = 1000;
  std::chrono::milliseconds receive_timeout{
      30'000};  // a request's headers and body; also its answer's writes
  size_t max_header_bytes = 64 * 1024;
  // Bytes a request may send after its headers, chunk framing included; past it reads
  // fail (input_limit_exceeded()). httplib 0.11 also grows a chunk-size line without
  // limit.
  size_t max_body_input_bytes = size_t{64} << 20;
  std::chrono::milliseconds linger{1'000};
};

// The connection of the request the calling thread is serving.
class ConnectionControl {
 public:
  // Answer, then close: the rest of the request's input is not to be read.
  void close_after_response() { close_ = true; }
  bool closing() const { return close_; }
  // The receive deadline passed during a read (a slow client, answer 408).
  bool receive_timed_out() const { return timed_out_; }
  // The request sent more than max_body_input_bytes after its headers (answer 413).
  bool input_limit_exceeded() const { return input_limited_; }
  std::chrono::steady_clock::time_point request_start() const { return start_; }

  // The request's own state for the layer above (HttpServer's RequestContext): made by
  // on_request_begin, dropped with the request.
  std::shared_ptr<void> request_context;

 private:
  friend class GuardedServer;
  friend class GuardedStream;
  bool close_ = false, timed_out_ = false, input_limited_ = false;
  std::chrono::steady_clock::time_point start_{};
};

class GuardedServer : public httplib::Server {
 public:
  GuardedServer(const ConnectionLimits& limits, int threads);

  // The calling thread's connection while it serves a request, else null.
  static ConnectionControl* current();

  // Binds host:port (port 0: any free one); returns the port, or -1.
  int bind(const std::string& host, int port);
  // Serves until drain() and every connection it let finish are done.
  bool serve();
  // Stops accepting; requests in progress are answered (with Connection: close), idle
  // connections are closed. Safe from any thread, once or more.
  void drain();
  bool draining() const { return draining_.load(); }

  size_t open_connections() const { return open_.load(); }
  size_t waiting_connections() const { return waiting_.load(); }

  // Called on the serving thread before each request is read, and after it is answered
  // (or given up), with the request's connection.
  std::function<void(ConnectionControl&)> on_request_begin, on_request_end;

 protected:
  bool process_and_close_socket(socket_t sock) override;

 private:
  bool wait_for_request(socket_t sock, bool first, bool buffered);
  void close_socket(socket_t sock, bool linger);

  ConnectionLimits limits_;
  std::atomic<bool> draining_{false};
  std::atomic<size_t> open_{0}, waiting_{0};
};

}  // namespace quadgrasp::server
