// A small synchronous Redis client over hiredis: the few commands the shared store
// needs (GET, SET with PX and NX, DEL, PING), each with a timeout, and connects with one.
//
// Connections are pooled: a call takes an idle one or opens a new one (AUTH and SELECT
// when it opens), and gives it back only after a clean reply, so a connection that
// timed out or broke is closed, never reused half-read. A call whose idle connection
// turns out to be closed (Redis restarted meanwhile) is tried once more on a new one;
// that is all the reconnection there is. Every command the store sends is safe to
// send twice (GET, SET, DEL; a lock's SET NX sent twice at worst looks taken, and its
// caller then waits for the lock to expire).
// Every failure (refused, timed out, reset, an error reply) is a StoreError; a missing
// key is not a failure. Thread-safe; each call holds one connection for its duration.
// Constructing one ignores SIGPIPE for the whole process (a Redis that closes the
// socket must not end it), as the server does anyway.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "server/service/store_address.h"

struct redisContext;

namespace quadgrasp::server {

struct StoreError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RedisOptions {
  StoreAddress address;
  std::string password;  // empty: no AUTH
  double connect_timeout_seconds = 0.5;
  double timeout_seconds = 0.5;  // each command's write and read
  size_t max_idle = 8;           // connections kept open between calls
};

class RedisClient {
 public:
  explicit RedisClient(RedisOptions options);
  ~RedisClient();
  RedisClient(const RedisClient&) = delete;  // owns its connections
  RedisClient& operator=(const RedisClient&) = delete;

  std::optional<std::string> get(std::string_view key);
  void set(std::string_view key, std::string_view value, int64_t ttl_ms);
  // SET key value NX PX ttl: true if this call created the key.
  bool set_if_absent(std::string_view key, std::string_view value, int64_t ttl_ms);
  // DEL: true if the key existed.
  bool del(std::string_view key);
  // Deletes key only if it still holds value (a lock's owner releasing it).
  void del_if_equal(std::string_view key, std::string_view value);
  void ping();

  const RedisOptions& options() const { return options_; }

 private:
  struct Connection;
  struct Reply;
  Reply command(const std::vector<std::string_view>& args);
  std::unique_ptr<Connection> take(bool* reused);
  std::unique_ptr<Connection> open() const;
  void give_back(std::unique_ptr<Connection> c);

  const RedisOptions options_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Connection>> idle_;
};

}  // namespace quadgrasp::server
