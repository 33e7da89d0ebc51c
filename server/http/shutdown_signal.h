// SIGTERM and SIGINT as an ordinary callback (DESIGN §2: stop accepting, let in-flight
// requests finish, exit 0).
//
// The handler only writes the signal number to a pipe (async-signal-safe); a thread of
// this object reads it and calls on_first(signal) the first time. A second signal while
// draining calls on_second(signal) (e.g. exit at once: Ctrl-C twice). The constructing
// thread blocks the two signals until the destructor (so that they are handled on a
// thread started earlier; see the .cc); the import workers are spawned with an empty
// mask whatever thread starts them. No other signal's disposition changes (SIGCHLD stays
// as it is). One instance per process, made once other threads exist.
#pragma once

#include <csignal>
#include <functional>
#include <thread>

namespace quadgrasp::server {

class ShutdownSignal {
 public:
  ShutdownSignal(std::function<void(int)> on_first, std::function<void(int)> on_second);
  ~ShutdownSignal();  // restores the default dispositions and joins
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

 private:
  int pipe_[2] = {-1, -1};
  sigset_t previous_mask_{};
  std::thread watcher_;
};

}  // namespace quadgrasp::server
