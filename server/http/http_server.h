// The HTTP side of `quadgrasp serve` (DESIGN §2, issue 5): routes, request limits,
// authentication, problem answers, request ids, the request log and metrics. What a
// route computes is Service's business; connections are GuardedServer's.
//
// Routes: POST /v1/segment, /v1/plan, /v1/score; GET and DELETE /v1/meshes/{id};
// GET /v1/version, /healthz, /readyz, /metrics, /openapi.json. Another method on a
// known path is 405 with Allow; an unknown path 404.
//
// Before a POST body is read (from the headers alone, also before "100 Continue"):
// 401 without the API key on /v1 routes; 415 for a Content-Encoding (gzip, br, ...:
// refused rather than inflated, so a small body cannot become a large one) or a
// content type other than application/json, model/stl, model/obj, model/gltf-binary
// and application/octet-stream (with ?format=); 411 without Content-Length or chunked
// encoding; 413 when Content-Length exceeds --max-body-bytes. A chunked body is
// counted as it arrives and refused with 413 as soon as it passes the limit. A refused
// body is never read: the connection closes after the answer. Bodies held at once are
// bounded by --max-inflight-body-bytes (503 beyond).
//
// Every answer carries X-Request-Id (the client's, if it sent a sane one, else a fresh
// one); errors are application/problem+json. One JSON log line per request on stderr.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "server/http/api_key.h"
#include "server/service/config.h"
#include "server/http/http_connection.h"
#include "server/service/metrics.h"
#include "server/service/service.h"

namespace quadgrasp::server {

class HttpServer {
 public:
  HttpServer(const ServeConfig& config, Service& service, Metrics& metrics,
             std::optional<ApiKey> api_key);

  // Binds --listen; returns the port (the one picked for port 0). Throws
  // std::runtime_error when the address cannot be bound.
  int bind();
  // Serves until drain(); returns when every request let in has been answered.
  void serve();
  // Stops accepting and lets in-flight requests finish. Any thread, any number of times.
  void drain() { server_.drain(); }

 private:
  void install_routes();
  std::string metrics_text() const;

  const ServeConfig& config_;
  Service& service_;
  Metrics& metrics_;
  std::optional<ApiKey> api_key_;
  GuardedServer server_;
  std::atomic<size_t> inflight_body_bytes_{0};
};

}  // namespace quadgrasp::server
