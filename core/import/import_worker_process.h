// One quadgrasp-import process and our ends of its pipes: started, waited for, killed
// and reaped. Shared by run_import_worker() (a worker of its own, or one from the pool)
// and ImportWorkerPool (workers started ahead); not part of import_mesh()'s interface.
//
// A worker is started with posix_spawn (fork-safe in a threaded server: no code runs in
// the child between clone and exec), with an empty environment but for LD_LIBRARY_PATH,
// its standard error on /dev/null, every descriptor above 2 closed, and default signal
// dispositions. Its standard input is a socket (send() takes MSG_NOSIGNAL: a worker that
// exits early costs the server no SIGPIPE), its standard output a pipe read without
// blocking. The worker sets its memory and CPU limits itself, from its command line,
// before it reads a byte (import_worker_protocol.h).
//
// A worker dies with the thread that started it (the worker sets PR_SET_PDEATHSIG,
// which follows the parent thread, not the process): start one only from a thread that
// outlives its import.
//
// Not thread-safe; each object has one owner. Destroying a WorkerProcess whose child
// was not reaped kills it (SIGKILL) and reaps it, so no way out leaves a zombie.
#pragma once

#include <sys/resource.h>
#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <string>
#include <utility>

namespace quadgrasp::import_worker {

using Clock = std::chrono::steady_clock;

// The cure a message about a worker that is not there or cannot run ends with (where
// find_import_worker() looks: beside the running quadgrasp, or the variable's path).
inline constexpr char kMissingWorkerCure[] =
    "install quadgrasp-import beside quadgrasp, or name it with QUADGRASP_IMPORT_WORKER";

// An owned descriptor, closed on destruction.
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  Fd(Fd&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
  Fd& operator=(Fd&& o) noexcept {
    reset();
    fd_ = std::exchange(o.fd_, -1);
    return *this;
  }
  ~Fd() { reset(); }
  int get() const { return fd_; }
  void reset();

 private:
  int fd_ = -1;
};

// The limits a worker is started with: its command line. A worker serves only requests
// made under the same ones.
struct WorkerLimits {
  std::string path;
  size_t memory_bytes = 0;  // RLIMIT_AS
  size_t cpu_seconds = 0;   // RLIMIT_CPU (soft; hard one more)
  bool operator==(const WorkerLimits& o) const {
    return path == o.path && memory_bytes == o.memory_bytes && cpu_seconds == o.cpu_seconds;
  }
  bool operator!=(const WorkerLimits& o) const { return !(*this == o); }
};

class WorkerProcess {
 public:
  // Spawns the worker. Throws std::runtime_error if it cannot be started.
  explicit WorkerProcess(const WorkerLimits& limits);
  // One owner per child: a copy would kill and reap it a second time (or another
  // process that got its pid).
  WorkerProcess(const WorkerProcess&) = delete;
  WorkerProcess& operator=(const WorkerProcess&) = delete;
  ~WorkerProcess();

  pid_t pid() const { return pid_; }
  int to_worker() const { return to_worker_.get(); }      // its standard input
  int from_worker() const { return from_worker_.get(); }  // its standard output
  void close_to_worker() { to_worker_.reset(); }          // EOF for the worker
  void close_from_worker() { from_worker_.reset(); }
  Clock::time_point started() const { return started_; }

  // Reads the worker's ReadyNotice (exec'd, libraries loaded, limits set), waiting at
  // most until `deadline` or until *stop turns true. False if it died, answered
  // something else, or did not get ready in time.
  bool await_ready(Clock::time_point deadline, const std::atomic<bool>* stop = nullptr);
  // Ready and still waiting for its request: not exited, nothing on its standard output
  // and its end of the pipe still open. For a worker that sat idle: it may have been
  // killed meanwhile (by a person, the OOM killer).
  bool idle_and_alive();

  void kill();
  // Waits for the child to exit until `deadline`; false if it is still running.
  bool wait_until(Clock::time_point deadline);
  void wait();
  bool reaped() const { return reaped_; }
  int status() const { return status_; }
  const rusage& usage() const { return usage_; }

 private:
  pid_t pid_ = -1;
  Fd to_worker_, from_worker_;
  Clock::time_point started_;
  bool reaped_ = false;
  int status_ = 0;
  rusage usage_{};
};

}  // namespace quadgrasp::import_worker
