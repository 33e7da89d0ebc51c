// The settings of `quadgrasp serve`: one flag each, each with a QUADGRASP_* environment
// variable twin (the flag wins), all listed by `quadgrasp serve --help`.
//
// Memory: the server's peak is about
//   cache_bytes + workers × (the working set of one job: ~1.2 KB per face of the largest
//   mesh, bounded by max_faces) + max_inflight_body_bytes × 3 (a JSON body, its DOM and
//   the decoded mesh file) + http_threads × ~64 KB.
// The defaults (256 MiB cache, 2 workers, 250k faces, 128 MiB of bodies) keep that near
// 1 GB even under hostile load; the import worker processes are limited separately
// (ImportLimits::worker_memory_bytes each, at most `workers` parsing at a time, plus
// `import_pool` idle ones started ahead, ~8 MB resident each).
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "server/service/store_address.h"

// CLI11 costs ~10 s of compile per file that parses it: a declaration here, the
// header only in the files that add options.
namespace CLI {
class App;
}  // namespace CLI

namespace quadgrasp::server {

struct ServeConfig {
  std::string listen = "127.0.0.1:8080";  // HOST:PORT; port 0 picks a free one (logged)
  int workers = 2;                        // compute threads (one pool for all requests)
  size_t queue = 64;                      // compute jobs waiting beyond the running ones
  int http_threads = 128;                 // connections served at once (one thread each)
  size_t max_body_bytes = 32u << 20;
  size_t max_faces = 250'000;   // and as many vertices
  double timeout_seconds = 30;  // per request, from its first byte; 504 past it
  size_t cache_bytes = 256u << 20;
  size_t cache_shelf_percent = 25;  // of cache_bytes, at most, for shelved entries (MeshCache)
  size_t import_pool = 2;           // import workers started ahead (each still parses one mesh)
  std::string api_key_file;         // empty: no key needed

  double keep_alive_seconds = 5;      // an idle connection is closed after this
  size_t keep_alive_requests = 1000;  // requests per connection
  double io_timeout_seconds = 10;     // one read or write of the socket
  double receive_seconds = 30;        // the whole request (headers and body) must arrive within it
  size_t max_inflight_body_bytes = 128u << 20;  // request bodies held at once; beyond: 503
  double grace_seconds = 40;  // SIGTERM: in-flight requests get this long to finish

  // The shared store (shared_store.h): off when empty.
  std::string store;                // redis://HOST:PORT[/DB] or unix:///PATH[?db=N]
  std::string store_password_file;  // Redis AUTH password, first line; empty: none
  double store_ttl_seconds = 86400;
  double store_connect_timeout_seconds = 0.5;
  double store_timeout_seconds = 0.5;  // each call
  std::string replica_name;            // X-Quadgrasp-Replica; empty: the host name

  // Filled by validate().
  std::string host;
  int port = 0;
  std::optional<StoreAddress> store_address;  // `store` parsed; nullopt without a store
};

void add_serve_options(CLI::App& app, ServeConfig& config);

// Checks ranges, splits `listen`, checks `store` and fills in `replica_name`. Throws
// std::invalid_argument with a message that names the flag.
void validate(ServeConfig& config);

}  // namespace quadgrasp::server
