// run_import_worker(): see import_worker_client.h; the protocol is in
// import_worker_protocol.h.
#include "core/import/import_worker_client.h"

#include <limits.h>
#include <poll.h>
#include <signal.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <utility>

#include "core/common/errors.h"
#include "core/import/import_worker_pool.h"
#include "core/import/import_worker_process.h"
#include "core/import/import_worker_protocol.h"
#include "core/import/import_worker_reply.h"

namespace quadgrasp {
namespace {

namespace iw = import_worker;
using iw::Clock;
using iw::ReplyReader;
using iw::WorkerProcess;

[[noreturn]] void fail_system(const std::string& what) {
  throw std::runtime_error(what + ": " + strerror(errno));
}

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(c >= 'a' && c <= 'z' ? c - 32 : c);
  return out;
}

std::string describe_bytes(size_t n) {
  if (n >= (size_t{1} << 30) && n % (size_t{1} << 30) == 0) return std::to_string(n >> 30) + " GiB";
  if (n >= (size_t{1} << 20) && n % (size_t{1} << 20) == 0) return std::to_string(n >> 20) + " MiB";
  return std::to_string(n) + " bytes";
}

std::string describe_seconds(double s) {
  char buf[32];
  snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

double cpu_seconds(const rusage& u) {
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// The steps of run_import_worker(), in the order it takes them.

// Feeds the request (header, then `bytes`) to the worker while reading its reply, in
// one poll loop, until the reply ends, turns out broken, or the deadline passes
// (returns true then). Closes both of our ends.
bool exchange_with_worker(const iw::RequestHeader& header, std::string_view bytes,
                          WorkerProcess& worker, ReplyReader& reply, Clock::time_point deadline) {
  const std::string_view head(reinterpret_cast<const char*>(&header), sizeof header);
  const size_t total = head.size() + bytes.size();
  size_t sent = 0;  // of head, then of bytes
  bool timed_out = false;
  for (bool open = true; open;) {
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd fds[2] = {{worker.from_worker(), POLLIN, 0}, {worker.to_worker(), POLLOUT, 0}};
    const int n = ::poll(fds, 2, static_cast<int>(std::min<int64_t>(left.count(), 1000)));
    if (n < 0 && errno != EINTR) fail_system("poll");
    if (n <= 0) continue;
    if (fds[1].revents) {
      const std::string_view part =
          sent < head.size() ? head.substr(sent) : bytes.substr(sent - head.size());
      const size_t chunk = std::min<size_t>(part.size(), size_t{1} << 20);
      const ssize_t w = ::send(worker.to_worker(), part.data(), chunk, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (w > 0) sent += static_cast<size_t>(w);
      // The worker stopped reading (it failed or died): its reply tells why.
      if (w < 0 && errno != EAGAIN && errno != EINTR) worker.close_to_worker();
      if (sent == total) worker.close_to_worker();  // EOF for the worker
    }
    if (fds[0].revents) {
      open = reply.read_some(worker.from_worker());
      if (!reply.broken().empty()) break;
    }
  }
  worker.close_to_worker();
  worker.close_from_worker();
  return timed_out;
}

// Reaps the worker (killed first when it timed out or broke the protocol, or when it
// does not exit by the deadline: *timed_out then) and records its time and peak memory.
void reap_worker(WorkerProcess& child, const ReplyReader& reply, Clock::time_point start,
                 Clock::time_point deadline, bool* timed_out, ImportStats& st) {
  if (*timed_out || !reply.broken().empty()) child.kill();
  if (!child.wait_until(deadline)) {
    *timed_out = true;
    child.kill();
    child.wait();
  }
  st.worker_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (reply.complete() && reply.trailer().peak_rss_bytes > 0) {
    st.worker_peak_rss_bytes = reply.trailer().peak_rss_bytes;
    st.worker_peak_rss_exact = true;
  } else {
    st.worker_peak_rss_bytes = static_cast<size_t>(child.usage().ru_maxrss) * 1024;
  }
}

// The InputError for a worker killed by a signal: a CPU limit, the OOM killer or a crash.
[[noreturn]] void throw_for_signal(int sig, const rusage& usage, size_t cpu_limit_s,
                                   const std::string& what) {
  // RLIMIT_CPU sends SIGXCPU at the soft limit and SIGKILL at the hard one.
  if (sig == SIGXCPU || (sig == SIGKILL && cpu_seconds(usage) >= static_cast<double>(cpu_limit_s)))
    throw InputError(InputErrorKind::too_large,
                     "the importer used more than " +
                         describe_seconds(static_cast<double>(cpu_limit_s)) + " of CPU on " + what +
                         ": it is too large or malformed");
  const char* abbrev = sigabbrev_np(sig);
  const std::string signal_name =
      "signal " + std::to_string(sig) + (abbrev ? std::string(", SIG") + abbrev : "");
  if (sig == SIGSYS)  // its seccomp filter (server/import_worker/sandbox.h)
    throw InputError(InputErrorKind::malformed,
                     "the importer was stopped by its sandbox on " + what +
                         ": parsing it made a system call that reading a mesh never needs (a "
                         "file, the network or a program): the file is malformed or hostile");
  if (sig == SIGKILL)  // not ours and not the CPU limit: the kernel's OOM killer
    throw InputError(InputErrorKind::too_large, "the importer was killed (" + signal_name +
                                                    ") on " + what +
                                                    ", most likely for running out of memory");
  throw InputError(InputErrorKind::malformed, "the importer crashed on " + what + " (" +
                                                  signal_name + "): the file is malformed");
}

// The triangles of a worker that answered and exited cleanly; otherwise the one error
// that says how it ended.
std::vector<Eigen::Vector3d> corners_or_error(ReplyReader& reply, const WorkerProcess& child,
                                              bool timed_out, const ImportLimits& limits,
                                              size_t cpu_limit_s, const std::string& what,
                                              const std::string& worker_path) {
  const int status = child.status();
  // A broken reply first: the worker was killed for it, so its signal says nothing.
  if (!reply.broken().empty())
    throw InputError(InputErrorKind::malformed, "the importer gave an inconsistent answer on " +
                                                    what + " (" + reply.broken() +
                                                    "): the file is malformed");
  if (timed_out)
    throw InputError(InputErrorKind::too_large,
                     "the importer took longer than " + describe_seconds(limits.worker_seconds) +
                         " on " + what + ": it is too large or malformed");
  if (WIFSIGNALED(status)) throw_for_signal(WTERMSIG(status), child.usage(), cpu_limit_s, what);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (reply.complete()) {
    const iw::ReplyHeader& h = reply.header();
    if (h.status == iw::Status::ok && code == 0) return std::move(reply.corners());
    if (code == iw::kErrorExitStatus) switch (h.status) {
        case iw::Status::ok:
          break;
        case iw::Status::malformed:
          throw InputError(InputErrorKind::malformed,
                           "cannot read " + what + ": " + reply.message());
        case iw::Status::too_large:
          throw InputError(InputErrorKind::too_large, what + " is too large: " + reply.message());
        case iw::Status::out_of_memory:
          throw InputError(InputErrorKind::too_large,
                           "the importer needed more than " +
                               describe_bytes(limits.worker_memory_bytes) + " of memory on " +
                               what + ": it is too large or malformed");
      }
  }
  throw std::runtime_error("the import worker " + worker_path + " exited with status " +
                           std::to_string(code) + " without a complete answer");
}

}  // namespace

std::string find_import_worker(const std::string& configured_path) {
  if (!configured_path.empty()) return configured_path;
  if (const char* env = std::getenv("QUADGRASP_IMPORT_WORKER"); env && *env) return env;
  char exe[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) fail_system("cannot find the running executable to locate quadgrasp-import");
  std::string path(exe, static_cast<size_t>(n));
  return path.substr(0, path.rfind('/') + 1) + "quadgrasp-import";
}

iw::WorkerLimits import_worker_limits(const ImportLimits& limits, const std::string& worker_path) {
  return {worker_path, limits.worker_memory_bytes,
          static_cast<size_t>(std::max(1.0, std::ceil(limits.worker_seconds)))};
}

std::vector<Eigen::Vector3d> run_import_worker(std::string_view bytes, MeshFormat format,
                                               const ImportLimits& limits,
                                               const std::string& worker_path,
                                               ImportWorkerPool* pool, ImportStats* stats) {
  ImportStats ignored;
  ImportStats& st = stats ? *stats : ignored;
  if (!(limits.worker_seconds > 0 && limits.worker_seconds < 1e6))
    throw std::invalid_argument("worker_seconds must be positive");
  const std::string what = "this " + upper(to_string(format)) + " file";
  const iw::WorkerLimits worker_limits = import_worker_limits(limits, worker_path);
  const size_t cpu_limit_s = worker_limits.cpu_seconds;

  // A pooled worker's clock starts now, when it gets the request; a worker of its own
  // counts its start too, as it always did.
  std::unique_ptr<WorkerProcess> child = pool ? pool->take(worker_limits) : nullptr;
  const bool pooled = child != nullptr;
  if (!pooled) child = std::make_unique<WorkerProcess>(worker_limits);
  const auto start = pooled ? Clock::now() : child->started();
  const auto deadline = start + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(limits.worker_seconds));
  st.worker_started = true;
  st.worker_pooled = pooled;

  iw::RequestHeader header;
  header.format = static_cast<uint32_t>(format);
  header.input_bytes = bytes.size();
  header.max_faces = limits.max_faces;
  ReplyReader reply(limits.max_faces, /*ready_notice_read=*/pooled);
  bool timed_out = exchange_with_worker(header, bytes, *child, reply, deadline);
  reap_worker(*child, reply, start, deadline, &timed_out, st);
  return corners_or_error(reply, *child, timed_out, limits, cpu_limit_s, what, worker_path);
}

}  // namespace quadgrasp
