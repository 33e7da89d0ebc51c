// What the server knows about the request it is serving, for its answer headers, its
// log line and its metrics. One per request: made when the request begins (before its
// request line is read), passed to every handler, dropped when it is answered or given
// up. Only the request's serving thread touches it.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

namespace quadgrasp::server {

struct RouteSpec;

struct RequestContext {
  std::string request_id;  // the client's X-Request-Id if sane, else a fresh one
  std::string method, path;
  const RouteSpec* route = nullptr;  // null: no route matched
  bool parsed = false;               // a request line and headers arrived and were checked
  bool logged = false;
  int status = 0;
  std::string mesh_id;
  std::optional<bool> cache_hit;
  size_t body_bytes = 0;
  std::string error;  // what a 500 hid from the client
};

}  // namespace quadgrasp::server
