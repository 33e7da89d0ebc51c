// A real `quadgrasp serve` for the integration tests: started from the build's bin/ on
// a free loopback port (--listen 127.0.0.1:0; the port is read from its "listening" log
// line), its stderr log collected, stopped with a signal and reaped.
#pragma once

#include <httplib.h>
#undef _res  // <resolv.h>, included by httplib.h, breaks Eigen

#include <sys/types.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "api/json_geometry.h"

namespace quadgrasp::testing {

class ServerProcess {
 public:
  // Starts `quadgrasp serve --listen 127.0.0.1:0 <args>`; throws if it does not log
  // "listening" within 20 s.
  explicit ServerProcess(const std::vector<std::string>& args = {});
  ~ServerProcess();  // SIGKILL if still running
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  std::unique_ptr<httplib::Client> client(double read_timeout_s = 60) const;

  void signal(int signo);
  // The exit status (as waitpid's WEXITSTATUS; 128 + n for a signal n), or nullopt if
  // it did not exit within the time.
  std::optional<int> wait_exit(double seconds);
  bool running();

  // Its peak resident memory (VmHWM), in bytes.
  size_t peak_rss_bytes() const;
  // Its log lines so far, parsed.
  std::vector<api::Json> log() const;

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  int stderr_fd_ = -1;
  std::thread reader_;
  mutable std::mutex mutex_;
  std::vector<std::string> lines_;
  std::optional<int> status_;
};

// The answer's body as JSON (throws on a body that is not JSON).
inline api::Json json_of(const httplib::Result& r) {
  return api::Json::parse(r->body);
}

// Seconds on the steady clock since t.
inline double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// A counter or gauge of /metrics (summed over label sets when `labels` is empty).
double metric(const std::string& metrics_text, const std::string& name,
              const std::string& labels = "");

}  // namespace quadgrasp::testing
