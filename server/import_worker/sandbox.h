// The import worker's seccomp filter (issue 15), on top of its resource limits: once it
// is in, the worker can only read its request from standard input, write its reply to
// standard output and its last words to standard error, read its own /proc/self/status
// (opened before), manage its memory (never making any executable) and exit. No file can
// be opened, no socket made, no program run, no signal sent elsewhere: anything else
// kills the process at once (SIGSYS), which the client reports as a 422 that names the
// sandbox. Entered after the limits and before the ready notice, so every byte of every
// request is parsed inside it.
#pragma once

#include <string>

namespace quadgrasp {

// Installs the filter (no_new_privs first, so an unprivileged process may). False, with
// *error set, if the kernel or libseccomp refuses it: the worker then does not serve.
bool enter_import_sandbox(int status_fd, std::string* error);

// For tests (`quadgrasp-import --sandbox-test=WHAT`, after entering the sandbox): makes the
// call WHAT names (open, socket, exec) as a hostile parse would; it must not return.
void attempt_forbidden_call(const std::string& what);

}  // namespace quadgrasp
