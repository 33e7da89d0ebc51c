// A real redis-server for the store's tests: started on a Unix socket in its own temp
// directory, with no persistence, and killed (SIGKILL, as a crash would) by the test or
// at the end. available() is false on a machine without /usr/bin/redis-server: the
// tests that need one skip.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "server/service/redis_client.h"

namespace quadgrasp::testing {

class RedisProcess {
 public:
  static constexpr const char* kBinary = "/usr/bin/redis-server";
  static bool available() { return ::access(kBinary, X_OK) == 0; }

  explicit RedisProcess(std::string password = {}) : password_(std::move(password)) {
    char pattern[] = "/tmp/quadgrasp-redis-XXXXXX";
    if (!::mkdtemp(pattern)) throw std::runtime_error("mkdtemp failed");
    dir_ = pattern;
    start();
  }
  ~RedisProcess() {
    kill();
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  RedisProcess(const RedisProcess&) = delete;
  RedisProcess& operator=(const RedisProcess&) = delete;

  std::string socket() const { return dir_ + "/redis.sock"; }
  std::string url() const { return "unix://" + socket(); }
  server::RedisOptions options(double timeout_seconds = 0.5) const {
    server::RedisOptions o;
    o.address.socket_path = socket();
    o.password = password_;
    o.connect_timeout_seconds = o.timeout_seconds = timeout_seconds;
    return o;
  }

  // Starts it again on the same socket (empty: nothing persists), and waits for a PING.
  void start() {
    std::vector<std::string> args = {
        kBinary, "--port",       "0",  "--unixsocket", socket(), "--dir",      dir_,     "--save",
        "",      "--appendonly", "no", "--daemonize",  "no",     "--loglevel", "warning"};
    if (!password_.empty()) args.insert(args.end(), {"--requirepass", password_});
    pid_ = ::fork();
    if (pid_ == 0) {
      const std::string log = dir_ + "/redis.log";  // its start-up banner stays out of the test's
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
      }
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(kBinary, argv.data());
      ::_exit(127);
    }
    server::RedisClient client(options());
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    for (;;) {
      try {
        client.ping();
        return;
      } catch (const server::StoreError&) {
        if (std::chrono::steady_clock::now() > give_up)
          throw std::runtime_error("redis-server did not answer within 10 s");
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
  }
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGCONT);  // in case a test stopped it
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = 0;
    std::filesystem::remove(socket());
  }
  void pause() { ::kill(pid_, SIGSTOP); }  // a Redis that hangs: calls time out
  void resume() { ::kill(pid_, SIGCONT); }

 private:
  std::string password_;
  std::string dir_;
  pid_t pid_ = 0;
};

}  // namespace quadgrasp::testing
