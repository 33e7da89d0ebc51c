#include "server/http/shutdown_signal.h"

#include <fcntl.h>
#include <pthread.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <stdexcept>

namespace quadgrasp::server {
namespace {

volatile sig_atomic_t g_write_fd = -1;

void on_signal(int signo) {
  const int saved = errno;
  const unsigned char b = static_cast<unsigned char>(signo);
  if (g_write_fd >= 0) {
    [[maybe_unused]] const ssize_t n = ::write(g_write_fd, &b, 1);
  }
  errno = saved;
}

}  // namespace

ShutdownSignal::ShutdownSignal(std::function<void(int)> on_first,
                               std::function<void(int)> on_second) {
  if (::pipe2(pipe_, O_CLOEXEC) != 0) throw std::runtime_error("cannot create the signal pipe");
  g_write_fd = pipe_[1];
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGTERM, &sa, nullptr);
  ::sigaction(SIGINT, &sa, nullptr);
  // This thread (and the threads it starts from now on, the watcher among them) blocks
  // the two, so they are handled on a thread started before: one that waits on a
  // condition variable, not in accept() or read(). Without that, ThreadSanitizer, which
  // runs a handler only once its thread leaves such a call, would keep an idle server's
  // SIGTERM until the next connection.
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGTERM);
  sigaddset(&stop, SIGINT);
  ::pthread_sigmask(SIG_BLOCK, &stop, &previous_mask_);
  watcher_ = std::thread([this, on_first = std::move(on_first), on_second = std::move(on_second)] {
    int seen = 0;
    for (;;) {
      unsigned char b = 0;
      const ssize_t n = ::read(pipe_[0], &b, 1);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0 || b == 0) return;  // 0: the destructor's wake-up
      if (seen++ == 0)
        on_first(b);
      else
        on_second(b);
    }
  });
}

ShutdownSignal::~ShutdownSignal() {
  struct sigaction sa {};
  sa.sa_handler = SIG_DFL;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGTERM, &sa, nullptr);
  ::sigaction(SIGINT, &sa, nullptr);
  ::pthread_sigmask(SIG_SETMASK, &previous_mask_, nullptr);
  g_write_fd = -1;
  const unsigned char zero = 0;
  [[maybe_unused]] ssize_t n = ::write(pipe_[1], &zero, 1);
  watcher_.join();
  ::close(pipe_[0]);
  ::close(pipe_[1]);
}

}  // namespace quadgrasp::server
