// Whether this build runs under AddressSanitizer or ThreadSanitizer (scripts/sanitize.sh,
// tests/fuzz/run.sh). Their runtimes reserve terabytes of address space for shadow memory
// and make system calls of their own (LeakSanitizer stops the world with ptrace at exit),
// so the import worker's address-space limit and seccomp filter cannot hold them: those
// builds leave both out, and the tests of those two (checked by every ordinary build) skip.
#pragma once

namespace quadgrasp {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitizerBuild = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
inline constexpr bool kSanitizerBuild = true;
#else
inline constexpr bool kSanitizerBuild = false;
#endif
#else
inline constexpr bool kSanitizerBuild = false;
#endif

}  // namespace quadgrasp
