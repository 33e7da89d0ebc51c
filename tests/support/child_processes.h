// For tests that start worker processes: stand-in workers (shell scripts), and what is
// checked afterwards: this process's children (zombies included) and its open
// descriptors, read from /proc.
#pragma once

#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "tests/support/test_meshes.h"

namespace quadgrasp::testing {

// An executable /bin/sh script with this body in the test's temp directory; its path.
inline std::string shell_script(const std::string& name, const std::string& body) {
  const std::string path = write_temp_file(name, "#!/bin/sh\n" + body + "\n");
  ::chmod(path.c_str(), 0755);
  return path;
}

// This process's children, zombies included, from every thread's list (a child belongs
// to the thread that started it).
inline std::set<pid_t> children() {
  std::set<pid_t> pids;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream in(task.path() / "children");
    for (pid_t pid; in >> pid;) pids.insert(pid);
  }
  return pids;
}

inline bool has_children() {  // of this process, reaped or not
  errno = 0;
  return ::waitpid(-1, nullptr, WNOHANG) != -1 || errno != ECHILD;
}

inline size_t open_descriptors() {
  size_t n = 0;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) {
    (void)entry;
    ++n;
  }
  return n;
}

}  // namespace quadgrasp::testing
