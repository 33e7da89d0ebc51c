// quadgrasp-import: parses one untrusted mesh file with assimp and exits.
//
// import_mesh() uses one of these per file (core/import/import_worker_protocol.h),
// started for it or ahead of it (core/import/import_worker_pool.h): by the time it
// says it is ready, the dynamic loader has mapped and relocated assimp and its
// libraries, so a request waits only for its own parse. Before it reads a byte it
// limits itself: address space (a hostile header that makes assimp reserve gigabytes
// gets std::bad_alloc instead), CPU time, no file writes, no core dumps, no new file
// descriptors; then it enters a seccomp filter (sandbox.h) that allows nothing but its
// pipes, its memory and exit. If assimp still crashes, only this process dies and the
// caller turns the signal into a clear error.
#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/errors.h"
#include "core/common/parse_number.h"
#include "core/common/sanitizers.h"
#include "core/import/import_worker_protocol.h"
#include "core/import/mesh_import.h"
#include "server/import_worker/assimp_reader.h"
#include "server/import_worker/huge_page_heap.h"
#include "server/import_worker/sandbox.h"

// assimp's internal assertions call this; Debian builds them in and the default handler
// abort()s (a truncated ASCII PLY does). Defined here it overrides the library's through
// the dynamic linker, and throwing turns the abort into an import error that assimp's
// ReadFile catches. Where assimp cannot unwind (a noexcept frame) it still terminates,
// which the caller reports as a crash.
namespace Assimp {
void aiAssertViolation(const char* expression, const char* file, int line);
void aiAssertViolation(const char* expression, const char*, int) {
  throw std::runtime_error(std::string("assimp's internal check '") +
                           (expression ? expression : "?") + "' failed");
}
}  // namespace Assimp

#if defined(__SANITIZE_ADDRESS__)
// AddressSanitizer builds (scripts/sanitize.sh): no leak check at exit. The worker ends
// after one file (what it leaks, assimp's own leaks included, goes with it), and
// LeakSanitizer would need the descriptors the worker's limit has taken away.
extern "C" const char* __asan_default_options() {
  return "detect_leaks=0";
}
#endif

namespace {

namespace iw = quadgrasp::import_worker;

// Once an ok header is out, an error reply cannot follow it: the worker then exits
// without a trailer and the caller discards the partial reply.
bool g_ok_header_written = false;

struct Arguments {
  size_t memory_bytes = 0;
  size_t cpu_seconds = 0;
  std::string sandbox_test;  // tests only: a forbidden call to make inside the sandbox
};

struct Request {
  quadgrasp::MeshFormat format = quadgrasp::MeshFormat::stl;
  size_t input_bytes = 0;
  size_t max_faces = 0;
};

std::optional<size_t> number_after(std::string_view arg, std::string_view key) {
  if (arg.substr(0, key.size()) != key) return std::nullopt;
  size_t value = 0;
  const char* end = arg.data() + arg.size();
  auto [ptr, ec] = std::from_chars(arg.data() + key.size(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

std::optional<Arguments> parse_arguments(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    std::string_view arg = argv[i];
    if (auto v = number_after(arg, "--memory-bytes=")) {
      a.memory_bytes = *v;
    } else if (auto v = number_after(arg, "--cpu-seconds=")) {
      a.cpu_seconds = *v;
    } else if (arg.substr(0, 15) == "--sandbox-test=") {
      a.sandbox_test = std::string(arg.substr(15));
    } else {
      return std::nullopt;
    }
  }
  if (!a.memory_bytes || !a.cpu_seconds) return std::nullopt;
  return a;
}

enum class HeaderRead { ok, none, bad };

// The request header from standard input. `none`: it ended before a header began (the
// client let this worker go unused).
HeaderRead read_request(Request* request) {
  iw::RequestHeader h;
  char* dst = reinterpret_cast<char*>(&h);
  size_t have = 0;
  while (have < sizeof h) {
    const ssize_t r = read(STDIN_FILENO, dst + have, sizeof h - have);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return have == 0 && r == 0 ? HeaderRead::none : HeaderRead::bad;
    have += static_cast<size_t>(r);
  }
  if (h.magic != iw::kRequestMagic || h.version != iw::kVersion ||
      h.format > static_cast<uint32_t>(quadgrasp::MeshFormat::glb) || h.input_bytes > SIZE_MAX - 1)
    return HeaderRead::bad;
  request->format = static_cast<quadgrasp::MeshFormat>(h.format);
  request->input_bytes = static_cast<size_t>(h.input_bytes);
  request->max_faces = static_cast<size_t>(h.max_faces);
  return HeaderRead::ok;
}

// Lowers a limit; never above the hard limit this process already has (raising it
// would fail and is not wanted anyway).
bool set_limit(int resource, rlim_t soft, rlim_t hard) {
  rlimit now{};
  if (getrlimit(resource, &now) != 0) return false;
  if (now.rlim_max != RLIM_INFINITY) {
    soft = std::min(soft, now.rlim_max);
    hard = std::min(hard, now.rlim_max);
  }
  const rlimit r{soft, hard};
  return setrlimit(resource, &r) == 0;
}

bool write_all(const void* data, size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = write(STDOUT_FILENO, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<size_t>(w);
  }
  return true;
}

// VmHWM of /proc/self/status, opened before the descriptor limit: the peak resident
// memory of this process since exec. getrusage() would not do: after posix_spawn's
// vfork it also counts the parent's peak.
size_t peak_rss_bytes(int status_fd) {
  if (status_fd < 0) return 0;
  char buf[4096];
  const ssize_t n = pread(status_fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return 0;
  buf[n] = '\0';
  const char* line = std::strstr(buf, "VmHWM:");
  if (!line) return 0;
  std::string_view kb(line + 6);  // "   1234 kB\n...": the kernel reports kB
  kb.remove_prefix(std::min(kb.find_first_not_of(" \t"), kb.size()));
  kb = kb.substr(0, kb.find_first_not_of("0123456789"));
  return quadgrasp::parse_integer<size_t>(kb).value_or(0) * 1024;
}

int reply_error(iw::Status status, std::string message, int status_fd) {
  if (g_ok_header_written) return 1;
  if (message.size() > iw::kMaxMessageBytes) message.resize(iw::kMaxMessageBytes);
  for (char& c : message)
    if (c == '\n' || c == '\r') c = ' ';  // one line, as InputError promises
  iw::ReplyHeader header;
  header.status = status;
  header.message_bytes = message.size();
  iw::ReplyTrailer trailer;
  trailer.peak_rss_bytes = peak_rss_bytes(status_fd);
  write_all(&header, sizeof header);
  write_all(message.data(), message.size());
  write_all(&trailer, sizeof trailer);
  return iw::kErrorExitStatus;
}

int run(const Request& args, int status_fd) {
  // The input, assimp's copy of it, and for OBJ its 16 MiB read cache (huge_page_heap.h);
  // at least 8 MiB, which a small file's scene and reply fit in (a 10k-face STL imports
  // in 20.5 ms instead of 22.4, an ASCII PLY in 23.0 instead of 28.8).
  const size_t obj_cache = args.format == quadgrasp::MeshFormat::obj ? size_t(16) << 20 : 0;
  quadgrasp::reserve_huge_page_heap(
      std::max(size_t(8) << 20, 2 * args.input_bytes + obj_cache + (size_t(2) << 20)));
  std::vector<char> input(args.input_bytes + 1);  // one spare byte detects excess input
  size_t have = 0;
  for (;;) {
    const ssize_t r = read(STDIN_FILENO, input.data() + have, input.size() - have);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return reply_error(iw::Status::malformed, "cannot read the input", status_fd);
    if (r == 0) break;
    have += static_cast<size_t>(r);
    if (have > args.input_bytes)
      return reply_error(iw::Status::too_large, "more input than announced", status_fd);
  }

  bool write_failed = false;
  quadgrasp::read_triangles_with_assimp(
      std::string_view(input.data(), have), args.format, args.max_faces,
      [&](size_t total) {
        iw::ReplyHeader header;
        header.triangles = total;
        g_ok_header_written = true;
        write_failed = !write_all(&header, sizeof header);
      },
      [&](const double* xyz, size_t triangles) {
        if (!write_failed) write_failed = !write_all(xyz, triangles * iw::kBytesPerTriangle);
      });
  if (!g_ok_header_written) throw std::logic_error("the reader produced no triangle count");
  iw::ReplyTrailer trailer;
  trailer.peak_rss_bytes = peak_rss_bytes(status_fd);
  if (write_failed || !write_all(&trailer, sizeof trailer)) return 1;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::optional<Arguments> args = parse_arguments(argc, argv);
  if (!args) {
    static constexpr char kUsage[] =
        "usage: quadgrasp-import --memory-bytes=N --cpu-seconds=N < request > reply\n"
        "(the request and reply: core/import/import_worker_protocol.h)\n";
    (void)!write(STDERR_FILENO, kUsage, sizeof kUsage - 1);
    return iw::kUsageExitStatus;
  }
  // Die with the server rather than linger. The kernel sends it when the thread that
  // started this process exits, not only the whole server: the pool starts its workers
  // from a thread that lives as long as the pool.
  prctl(PR_SET_PDEATHSIG, SIGKILL);

  const int status_fd = open("/proc/self/status", O_RDONLY | O_CLOEXEC);
  const rlim_t cpu = static_cast<rlim_t>(args->cpu_seconds);
  // The next descriptor number: open() beyond it fails, so whatever assimp does, it
  // opens nothing new.
  const rlim_t fds = static_cast<rlim_t>(status_fd >= 0 ? status_fd + 1 : 3);
  const bool as_limited = quadgrasp::kSanitizerBuild ||  // sanitizers.h
                          set_limit(RLIMIT_AS, args->memory_bytes, args->memory_bytes);
  if (!as_limited || !set_limit(RLIMIT_CPU, cpu, cpu + 1) || !set_limit(RLIMIT_FSIZE, 0, 0) ||
      !set_limit(RLIMIT_CORE, 0, 0) || !set_limit(RLIMIT_NOFILE, fds, fds)) {
    static constexpr char kNoLimits[] = "quadgrasp-import: cannot set resource limits\n";
    (void)!write(STDERR_FILENO, kNoLimits, sizeof kNoLimits - 1);
    return 70;
  }

  // The seccomp filter (sandbox.h): from here on, only the pipes, memory and exit.
  std::string sandbox_error;
  if (!quadgrasp::kSanitizerBuild && !quadgrasp::enter_import_sandbox(status_fd, &sandbox_error)) {
    const std::string message =
        "quadgrasp-import: cannot enter its sandbox: " + sandbox_error + "\n";
    (void)!write(STDERR_FILENO, message.data(), message.size());
    return 70;
  }
  if (!args->sandbox_test.empty()) quadgrasp::attempt_forbidden_call(args->sandbox_test);

  // Ready: the client (or the pool) learns that the start worked and the libraries are
  // in; from here on a request costs only its parse.
  const iw::ReadyNotice ready;
  if (!write_all(&ready, sizeof ready)) return 1;
  Request request;
  switch (read_request(&request)) {
    case HeaderRead::ok:
      break;
    case HeaderRead::none:
      return 0;
    case HeaderRead::bad:
      return iw::kUsageExitStatus;
  }

  try {
    return run(request, status_fd);
  } catch (const std::bad_alloc&) {
    return reply_error(iw::Status::out_of_memory, "out of memory", status_fd);
  } catch (const quadgrasp::InputError& e) {
    return reply_error(e.kind() == quadgrasp::InputErrorKind::too_large ? iw::Status::too_large
                                                                        : iw::Status::malformed,
                       e.what(), status_fd);
  } catch (const std::exception& e) {
    return reply_error(iw::Status::malformed, e.what(), status_fd);
  } catch (...) {
    return reply_error(iw::Status::malformed, "unknown error", status_fd);
  }
}
