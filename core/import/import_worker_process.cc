// WorkerProcess: see import_worker_process.h.
#include "core/import/import_worker_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "core/common/sanitizers.h"
#include "core/import/import_worker_protocol.h"

namespace quadgrasp::import_worker {
namespace {

[[noreturn]] void fail_system(const std::string& what) {
  throw std::runtime_error(what + ": " + strerror(errno));
}

// The child's ends must not sit on 0-2: with a server whose standard streams are
// closed, dup2 onto 0 and 1 could otherwise overwrite one end with the other.
Fd above_stdio(Fd fd) {
  if (fd.get() > 2) return fd;
  const int moved = fcntl(fd.get(), F_DUPFD_CLOEXEC, 3);
  if (moved < 0) fail_system("fcntl");
  return Fd(moved);
}

pid_t spawn(const std::string& path, const std::vector<std::string>& args, int child_stdin,
            int child_stdout) {
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attr;
  posix_spawn_file_actions_init(&actions);
  posix_spawnattr_init(&attr);
  posix_spawn_file_actions_adddup2(&actions, child_stdin, STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, child_stdout, STDOUT_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  // Descriptors another thread opened without O_CLOEXEC must not leak either.
  posix_spawn_file_actions_addclosefrom_np(&actions, 3);
  // The server may block or ignore signals; the worker starts with defaults.
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);

  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(path.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // The worker's environment holds nothing but the library path, and in a sanitizer
  // build the sanitizers' options (so that a report of the worker's reaches the file the
  // run collects instead of the worker's /dev/null stderr).
  std::vector<std::string> kept;
  std::vector<const char*> names = {"LD_LIBRARY_PATH"};
  if constexpr (kSanitizerBuild)
    names.insert(names.end(), {"ASAN_OPTIONS", "UBSAN_OPTIONS", "LSAN_OPTIONS", "TSAN_OPTIONS"});
  for (const char* name : names)
    if (const char* value = std::getenv(name)) kept.push_back(std::string(name) + "=" + value);
  std::vector<char*> envp;
  for (std::string& k : kept) envp.push_back(k.data());
  envp.push_back(nullptr);

  pid_t pid = -1;
  const int err = posix_spawn(&pid, path.c_str(), &actions, &attr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (err != 0) {
    // A worker that is not there or cannot run is an installation's fault: say the cure.
    const bool missing = err == ENOENT || err == EACCES || err == ENOEXEC;
    throw std::runtime_error("cannot start the import worker " + path + ": " + strerror(err) +
                             (missing ? std::string(" (") + kMissingWorkerCure + ")" : ""));
  }
  return pid;
}

}  // namespace

void Fd::reset() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

WorkerProcess::WorkerProcess(const WorkerLimits& limits) {
  // Input on a socket (send() takes MSG_NOSIGNAL; write() on a pipe would raise SIGPIPE
  // in the whole server when the worker exits early), reply on a pipe.
  int sv[2], out[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) fail_system("socketpair");
  to_worker_ = Fd(sv[0]);
  Fd child_in(sv[1]);
  if (::pipe2(out, O_CLOEXEC) != 0) fail_system("pipe2");
  from_worker_ = Fd(out[0]);
  Fd child_out(out[1]);
  child_in = above_stdio(std::move(child_in));
  child_out = above_stdio(std::move(child_out));
  if (::fcntl(from_worker_.get(), F_SETFL, O_NONBLOCK) != 0) fail_system("fcntl");
  ::fcntl(from_worker_.get(), F_SETPIPE_SZ, 1 << 20);  // fewer wake-ups for big replies

  started_ = Clock::now();
  pid_ = spawn(limits.path,
               {"--memory-bytes=" + std::to_string(limits.memory_bytes),
                "--cpu-seconds=" + std::to_string(limits.cpu_seconds)},
               child_in.get(), child_out.get());
}

WorkerProcess::~WorkerProcess() {
  if (pid_ > 0 && !reaped_) {
    ::kill(pid_, SIGKILL);
    int status;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
}

bool WorkerProcess::await_ready(Clock::time_point deadline, const std::atomic<bool>* stop) {
  ReadyNotice notice;
  char* dst = reinterpret_cast<char*>(&notice);
  size_t have = 0;
  while (have < sizeof notice) {
    if (stop && stop->load()) return false;
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) return false;
    // Short slices, so that *stop is seen soon.
    pollfd fd{from_worker_.get(), POLLIN, 0};
    const int n = ::poll(&fd, 1, static_cast<int>(std::min<int64_t>(left.count(), 50)));
    if (n < 0 && errno != EINTR) fail_system("poll");
    if (n <= 0) continue;
    const ssize_t r = ::read(from_worker_.get(), dst + have, sizeof notice - have);
    if (r < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (r <= 0) return false;  // it died before it was ready
    have += static_cast<size_t>(r);
  }
  return notice.magic == kReadyMagic && notice.version == kVersion;
}

bool WorkerProcess::idle_and_alive() {
  if (reaped_) return false;
  if (::waitpid(pid_, &status_, WNOHANG) == pid_) {
    reaped_ = true;
    return false;
  }
  // A worker killed a moment ago may not be waitable yet, but its end of the pipe is
  // closed already (POLLHUP); a live one has written nothing since its ReadyNotice.
  pollfd fd{from_worker_.get(), POLLIN, 0};
  return ::poll(&fd, 1, 0) == 0;
}

void WorkerProcess::kill() {
  ::kill(pid_, SIGKILL);
}

bool WorkerProcess::wait_until(Clock::time_point deadline) {
  for (int sleep_ms = 1;; sleep_ms = std::min(2 * sleep_ms, 20)) {
    const pid_t r = ::wait4(pid_, &status_, WNOHANG, &usage_);
    if (r == pid_) return reaped_ = true;
    if (r < 0 && errno != EINTR) fail_system("waiting for the import worker");
    if (Clock::now() >= deadline) return false;
    ::poll(nullptr, 0, sleep_ms);
  }
}

void WorkerProcess::wait() {
  while (::wait4(pid_, &status_, 0, &usage_) < 0)
    if (errno != EINTR) fail_system("waiting for the import worker");
  reaped_ = true;
}

}  // namespace quadgrasp::import_worker
