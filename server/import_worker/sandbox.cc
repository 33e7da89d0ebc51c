#include "server/import_worker/sandbox.h"

#include <fcntl.h>
#include <seccomp.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <memory>

namespace quadgrasp {
namespace {

struct ReleaseFilter {
  void operator()(void* ctx) const { seccomp_release(ctx); }
};

}  // namespace

bool enter_import_sandbox(int status_fd, std::string* error) {
  auto fail = [&](const char* what, int rc) {
    *error = std::string(what) + ": " + std::strerror(rc < 0 ? -rc : rc);
    return false;
  };
  if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0) return fail("no_new_privs", errno);
  std::unique_ptr<void, ReleaseFilter> ctx(seccomp_init(SCMP_ACT_KILL_PROCESS));
  if (!ctx) return fail("seccomp_init", ENOMEM);
  struct Rule {
    int syscall;
    unsigned count;
    scmp_arg_cmp arg;
  };
  const Rule rules[] = {
      // The pipes: the request in, the reply and a last message out.
      {SCMP_SYS(read), 1, SCMP_A0(SCMP_CMP_EQ, STDIN_FILENO)},
      {SCMP_SYS(write), 1, SCMP_A0(SCMP_CMP_EQ, STDOUT_FILENO)},
      {SCMP_SYS(write), 1, SCMP_A0(SCMP_CMP_EQ, STDERR_FILENO)},
      // The peak memory in the reply's trailer, from the descriptor opened before.
      {SCMP_SYS(pread64), 1, SCMP_A0(SCMP_CMP_EQ, scmp_datum_t(status_fd))},
      // Memory: malloc's brk and mmap, realloc's mremap, free's munmap and madvise; the
      // protection of a mapping may change, but never to executable.
      {SCMP_SYS(brk), 0, {}},
      {SCMP_SYS(mmap), 1, SCMP_A2(SCMP_CMP_MASKED_EQ, PROT_EXEC, 0)},
      {SCMP_SYS(mprotect), 1, SCMP_A2(SCMP_CMP_MASKED_EQ, PROT_EXEC, 0)},
      {SCMP_SYS(mremap), 0, {}},
      {SCMP_SYS(munmap), 0, {}},
      {SCMP_SYS(madvise), 0, {}},
      // libstdc++'s one-time initialisation and locks.
      {SCMP_SYS(futex), 0, {}},
      // Clocks (normally the vDSO's, without a system call).
      {SCMP_SYS(clock_gettime), 0, {}},
      {SCMP_SYS(gettimeofday), 0, {}},
      // Ending: exit, and abort() (assimp's terminate paths) raising SIGABRT on itself.
      {SCMP_SYS(exit_group), 0, {}},
      {SCMP_SYS(exit), 0, {}},
      {SCMP_SYS(rt_sigreturn), 0, {}},
      {SCMP_SYS(rt_sigprocmask), 0, {}},
      {SCMP_SYS(rt_sigaction), 0, {}},
      {SCMP_SYS(getpid), 0, {}},
      {SCMP_SYS(gettid), 0, {}},
      {SCMP_SYS(tgkill), 1, SCMP_A0(SCMP_CMP_EQ, scmp_datum_t(getpid()))},
  };
  for (const Rule& r : rules) {
    const int rc = r.count ? seccomp_rule_add(ctx.get(), SCMP_ACT_ALLOW, r.syscall, 1, r.arg)
                           : seccomp_rule_add(ctx.get(), SCMP_ACT_ALLOW, r.syscall, 0);
    if (rc != 0) return fail("seccomp_rule_add", rc);
  }
  if (const int rc = seccomp_load(ctx.get()); rc != 0) return fail("seccomp_load", rc);
  return true;
}

void attempt_forbidden_call(const std::string& what) {
  if (what == "open") {
    (void)!::open("/etc/passwd", O_RDONLY);
  } else if (what == "socket") {
    (void)!::socket(AF_INET, SOCK_STREAM, 0);
  } else if (what == "exec") {
    char sh[] = "/bin/sh";
    char* const argv[] = {sh, nullptr};
    ::execv(sh, argv);
  }
}

}  // namespace quadgrasp
