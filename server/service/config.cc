#include "server/service/config.h"

#include <unistd.h>
#include <CLI/CLI.hpp>
#include <optional>
#include <stdexcept>

#include "core/common/parse_number.h"
#include "core/import/mesh_import.h"

namespace quadgrasp::server {
namespace {

template <class T>
CLI::Option* flag(CLI::App& app, const std::string& name, T& value, const std::string& env,
                  const std::string& help) {
  return app.add_option(name, value, help)->envname(env)->capture_default_str();
}

}  // namespace

void add_serve_options(CLI::App& app, ServeConfig& c) {
  const auto bytes = CLI::AsSizeValue(false);  // 64MiB, 64MB (= MiB here), 1g, or a plain number
  flag(app, "--listen", c.listen, "QUADGRASP_LISTEN",
       "HOST:PORT to listen on (127.0.0.1 = this machine only; port 0 picks a free port and logs "
       "it)");
  flag(app, "--workers", c.workers, "QUADGRASP_WORKERS", "Compute threads shared by all requests")
      ->check(CLI::Range(1, 256));
  flag(app, "--queue", c.queue, "QUADGRASP_QUEUE",
       "Compute jobs that may wait for a worker; beyond them requests get 503 with Retry-After")
      ->check(CLI::Range(0, 100000));
  flag(app, "--http-threads", c.http_threads, "QUADGRASP_HTTP_THREADS",
       "Connections served at once (each keep-alive connection holds one thread)")
      ->check(CLI::Range(2, 4096));
  flag(app, "--max-body-bytes", c.max_body_bytes, "QUADGRASP_MAX_BODY_BYTES",
       "Largest request body (Content-Length or chunked); larger gets 413")
      ->transform(bytes);
  flag(app, "--max-faces", c.max_faces, "QUADGRASP_MAX_FACES",
       "Largest mesh, in faces (and vertices); larger gets 413")
      ->check(CLI::Range(size_t{1}, ImportLimits{}.max_faces));
  flag(app, "--timeout", c.timeout_seconds, "QUADGRASP_TIMEOUT",
       "Seconds a request may take from its first byte; past it the answer is 504")
      ->check(CLI::Range(0.1, 3600.0));
  flag(app, "--cache-bytes", c.cache_bytes, "QUADGRASP_CACHE_BYTES",
       "Memory for cached meshes and segmentations (LRU); 0 caches nothing")
      ->transform(bytes);
  flag(app, "--cache-shelf-percent", c.cache_shelf_percent, "QUADGRASP_CACHE_SHELF_PERCENT",
       "Share of --cache-bytes that evicted meshes may keep shelved (their mesh and segmentation, "
       "~0.1 KB a face: the next request rebuilds only the planning structures); 0 drops them "
       "at once")
      ->check(CLI::Range(size_t{0}, size_t{100}));
  flag(app, "--import-pool", c.import_pool, "QUADGRASP_IMPORT_POOL",
       "Import worker processes kept started ahead, so that a new mesh does not wait for one to "
       "start (each still parses one mesh and exits); 0 starts one per mesh")
      ->check(CLI::Range(size_t{0}, size_t{64}));
  flag(app, "--api-key-file", c.api_key_file, "QUADGRASP_API_KEY_FILE",
       "File holding the API key: every /v1 route then needs 'Authorization: Bearer <key>'")
      ->check(CLI::ExistingFile);
  flag(app, "--keep-alive-seconds", c.keep_alive_seconds, "QUADGRASP_KEEP_ALIVE_SECONDS",
       "An idle keep-alive connection is closed after this")
      ->check(CLI::Range(0.0, 3600.0));
  flag(app, "--keep-alive-requests", c.keep_alive_requests, "QUADGRASP_KEEP_ALIVE_REQUESTS",
       "Requests served on one connection before it is closed")
      ->check(CLI::Range(size_t{1}, size_t{1'000'000}));
  flag(app, "--io-timeout", c.io_timeout_seconds, "QUADGRASP_IO_TIMEOUT",
       "Seconds one socket read or write may wait")
      ->check(CLI::Range(0.1, 3600.0));
  flag(app, "--receive-timeout", c.receive_seconds, "QUADGRASP_RECEIVE_TIMEOUT",
       "Seconds the whole request (headers and body) may take to arrive; a client that trickles "
       "gets 408")
      ->check(CLI::Range(0.1, 3600.0));
  flag(
      app, "--max-inflight-body-bytes", c.max_inflight_body_bytes,
      "QUADGRASP_MAX_INFLIGHT_BODY_BYTES",
      "Request bodies held in memory at once, over all connections; beyond it 503 with Retry-After")
      ->transform(bytes);
  flag(app, "--grace-seconds", c.grace_seconds, "QUADGRASP_GRACE_SECONDS",
       "On SIGTERM or SIGINT, how long in-flight requests may take to finish before the process "
       "exits anyway")
      ->check(CLI::Range(0.0, 3600.0));
  flag(app, "--store", c.store, "QUADGRASP_STORE",
       "Shared store for several replicas: redis://HOST:PORT[/DB] or unix:///PATH[?db=N]; a "
       "mesh one replica received can then be planned by id on any (empty: none)");
  flag(app, "--store-password-file", c.store_password_file, "QUADGRASP_STORE_PASSWORD_FILE",
       "File holding the store's password (Redis AUTH), first line")
      ->check(CLI::ExistingFile);
  flag(app, "--store-ttl", c.store_ttl_seconds, "QUADGRASP_STORE_TTL",
       "Seconds a stored mesh lives after its last write")
      ->check(CLI::Range(1.0, 365 * 86400.0));
  flag(app, "--store-connect-timeout", c.store_connect_timeout_seconds,
       "QUADGRASP_STORE_CONNECT_TIMEOUT",
       "Seconds a connection to the store may take to open; past it the store counts as down "
       "for a second and requests work without it")
      ->check(CLI::Range(0.001, 60.0));
  flag(app, "--store-timeout", c.store_timeout_seconds, "QUADGRASP_STORE_TIMEOUT",
       "Seconds one store call may take (sending and the whole reply); past it the same")
      ->check(CLI::Range(0.001, 60.0));
  flag(app, "--replica-name", c.replica_name, "QUADGRASP_REPLICA_NAME",
       "Name sent in every answer's X-Quadgrasp-Replica header (default: the host name)");
}

void validate(ServeConfig& c) {
  const size_t colon = c.listen.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == c.listen.size())
    throw std::invalid_argument("--listen: '" + c.listen + "' is not HOST:PORT");
  c.host = c.listen.substr(0, colon);
  if (c.host.size() > 2 && c.host.front() == '[' && c.host.back() == ']')
    c.host = c.host.substr(1, c.host.size() - 2);
  const std::string port = c.listen.substr(colon + 1);
  const std::optional<long> p = parse_integer<long>(port, Blanks::leading);
  if (!p || *p < 0 || *p > 65535)
    throw std::invalid_argument("--listen: '" + port + "' is not a port number");
  c.port = int(*p);
  if (c.max_body_bytes < 1024) throw std::invalid_argument("--max-body-bytes: at least 1024");
  if (c.max_inflight_body_bytes < c.max_body_bytes)
    throw std::invalid_argument("--max-inflight-body-bytes: must be at least --max-body-bytes");
  c.store_address.reset();
  if (!c.store.empty()) c.store_address = parse_store_address(c.store);
  if (c.replica_name.empty()) {
    char host[256] = {};
    c.replica_name = gethostname(host, sizeof host - 1) == 0 && host[0] ? host : "quadgrasp";
  }
  for (char ch : c.replica_name)
    if (ch < 0x20 || ch == 0x7f)
      throw std::invalid_argument("--replica-name: control characters cannot go in a header");
}

}  // namespace quadgrasp::server
