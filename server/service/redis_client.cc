#include "server/service/redis_client.h"

#include <hiredis/hiredis.h>
#include <sys/time.h>

#include <cmath>
#include <csignal>

namespace quadgrasp::server {
namespace redis_detail {  // named: RedisClient::Reply holds a FreeReply

timeval redis_timeval(double seconds) {
  timeval tv{};
  tv.tv_sec = static_cast<time_t>(std::floor(seconds));
  tv.tv_usec = static_cast<suseconds_t>((seconds - double(tv.tv_sec)) * 1e6);
  return tv;
}

struct FreeReply {
  void operator()(redisReply* r) const { freeReplyObject(r); }
};

// One command, its whole reply read; null when the connection failed or timed out
// (it is then in an unknown state and must be closed).
std::unique_ptr<redisReply, FreeReply> send(redisContext* c,
                                            const std::vector<std::string_view>& args) {
  std::vector<const char*> argv;
  std::vector<size_t> lengths;
  for (std::string_view s : args) {
    argv.push_back(s.data());
    lengths.push_back(s.size());
  }
  return std::unique_ptr<redisReply, FreeReply>(
      static_cast<redisReply*>(redisCommandArgv(c, int(argv.size()), argv.data(), lengths.data())));
}

}  // namespace redis_detail

using redis_detail::FreeReply;
using redis_detail::redis_timeval;
using redis_detail::send;

struct RedisClient::Connection {
  redisContext* context = nullptr;
  ~Connection() {
    if (context) redisFree(context);
  }
};

struct RedisClient::Reply {
  std::unique_ptr<redisReply, FreeReply> reply;
  const redisReply* operator->() const { return reply.get(); }
};

RedisClient::RedisClient(RedisOptions options) : options_(std::move(options)) {
  // hiredis write()s to its socket: a Redis that went away would raise SIGPIPE and end
  // the process. The server's main() ignores it already; a program that only links
  // this client (a test) must too.
  std::signal(SIGPIPE, SIG_IGN);
}

RedisClient::~RedisClient() = default;

std::unique_ptr<RedisClient::Connection> RedisClient::open() const {
  const timeval connect = redis_timeval(options_.connect_timeout_seconds);
  const timeval tv = redis_timeval(options_.timeout_seconds);
  const StoreAddress& a = options_.address;
  auto c = std::make_unique<Connection>();
  c->context = a.unix_socket() ? redisConnectUnixWithTimeout(a.socket_path.c_str(), connect)
                               : redisConnectWithTimeout(a.host.c_str(), a.port, connect);
  if (!c->context) throw StoreError("cannot allocate a Redis connection");
  if (c->context->err)
    throw StoreError("cannot connect to " + a.describe() + ": " + c->context->errstr);
  if (redisSetTimeout(c->context, tv) != REDIS_OK)
    throw StoreError("cannot set the Redis timeout: " + std::string(c->context->errstr));
  auto setup = [&](const std::vector<std::string_view>& args) {
    const auto r = send(c->context, args);
    if (!r) throw StoreError(a.describe() + ": " + c->context->errstr);
    if (r->type == REDIS_REPLY_ERROR)
      throw StoreError(a.describe() + " refused " + std::string(args[0]) + ": " +
                       std::string(r->str, r->len));
  };
  if (!options_.password.empty()) setup({"AUTH", options_.password});
  const std::string db = std::to_string(a.db);
  if (a.db != 0) setup({"SELECT", db});
  return c;
}

std::unique_ptr<RedisClient::Connection> RedisClient::take(bool* reused) {
  {
    std::lock_guard lock(mutex_);
    if (!idle_.empty()) {
      auto c = std::move(idle_.back());
      idle_.pop_back();
      *reused = true;
      return c;
    }
  }
  *reused = false;
  return open();  // outside the lock: a connect may take up to the timeout
}

void RedisClient::give_back(std::unique_ptr<Connection> c) {
  std::lock_guard lock(mutex_);
  if (idle_.size() < options_.max_idle) idle_.push_back(std::move(c));
}

RedisClient::Reply RedisClient::command(const std::vector<std::string_view>& args) {
  bool reused = false;
  auto c = take(&reused);
  Reply reply{send(c->context, args)};
  // An idle connection may have been closed by the other end meanwhile (Redis
  // restarted, or its idle timeout): one more try, on a new connection.
  if (!reply.reply && reused) {
    c = open();
    reply.reply = send(c->context, args);
  }
  if (!reply.reply)  // the connection is dropped with c
    throw StoreError(options_.address.describe() + ": " + std::string(c->context->errstr));
  give_back(std::move(c));  // a whole reply was read: the connection is clean
  if (reply->type == REDIS_REPLY_ERROR)
    throw StoreError(options_.address.describe() + ": " + std::string(reply->str, reply->len));
  return reply;
}

std::optional<std::string> RedisClient::get(std::string_view key) {
  const Reply r = command({"GET", key});
  if (r->type == REDIS_REPLY_NIL) return std::nullopt;
  if (r->type != REDIS_REPLY_STRING) throw StoreError("GET: an unexpected reply type");
  return std::string(r->str, r->len);
}

void RedisClient::set(std::string_view key, std::string_view value, int64_t ttl_ms) {
  const std::string ttl = std::to_string(ttl_ms);
  command({"SET", key, value, "PX", ttl});
}

bool RedisClient::set_if_absent(std::string_view key, std::string_view value, int64_t ttl_ms) {
  const std::string ttl = std::to_string(ttl_ms);
  const Reply r = command({"SET", key, value, "NX", "PX", ttl});
  return r->type == REDIS_REPLY_STATUS;  // "OK"; nil when the key exists
}

bool RedisClient::del(std::string_view key) {
  const Reply r = command({"DEL", key});
  return r->type == REDIS_REPLY_INTEGER && r->integer > 0;
}

void RedisClient::del_if_equal(std::string_view key, std::string_view value) {
  static constexpr std::string_view script =
      "if redis.call('GET', KEYS[1]) == ARGV[1] then return redis.call('DEL', KEYS[1]) "
      "else return 0 end";
  command({"EVAL", script, "1", key, value});
}

void RedisClient::ping() {
  command({"PING"});
}

}  // namespace quadgrasp::server
