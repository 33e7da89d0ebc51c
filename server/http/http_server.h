// The HTTP side of `quadgrasp serve` (DESIGN §2, issue 5): routes, request limits,
// authentication, problem answers, request ids, the request log and metrics. What a
// route computes is Service's business; connections are GuardedServer's.
//
// Routes: POST /v1/segment, /v1/plan, /v1/score; GET and DELETE /v1/meshes/{id};
// GET /v1/version, /healthz, /readyz, /metrics, /openapi.json, /viewer and
// /viewer/{file} (the web viewer, behind the API key like /v1 when there is one: from
// the Authorization header, or for a browser the cookie its key page /viewer/login sets;
// a browser without it is sent there). Another method on a known path is 405 with
// Allow; an unknown path 404.
//
// Before a POST body is read (from the headers alone, also before "100 Continue"):
// 401 without the API key on /v1 routes; 415 for a Content-Encoding (gzip, br, ...:
// refused rather than inflated, so a small body cannot become a large one) or a
// content type other than application/json, model/stl, model/obj, model/gltf-binary,
// the other names of STL and PLY (body_type()) and application/octet-stream (with
// ?format=); 411 without Content-Length or chunked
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
#include <vector>

#include "server/http/api_key.h"
#include "server/http/http_connection.h"
#include "server/http/request_context.h"
#include "server/service/config.h"
#include "server/service/metrics.h"
#include "server/service/service.h"

namespace quadgrasp::server {

class HttpServer;

// One row of the route table: everything the server knows about a route.
struct RouteSpec {
  using Handler = void (HttpServer::*)(RequestContext& context, const httplib::Request& req,
                                       httplib::Response& res, const httplib::ContentReader* body);
  const char* method;   // GET (which answers HEAD too), POST or DELETE
  const char* pattern;  // "/v1/meshes/{id}": what a path must match ({id}: one segment),
                        // and the route's label in logs and metrics
  Handler handler;      // body: the POST's reader, else null
  bool needs_key;       // the API key, when the server has one (the /v1 routes)
  bool json_only;       // a POST that takes application/json only
};

class HttpServer {
 public:
  HttpServer(const ServeConfig& config, Service& service, Metrics& metrics,
             std::optional<ApiKey> api_key);
  HttpServer(const HttpServer&) = delete;  // its handlers hold `this`
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds --listen; returns the port (the one picked for port 0). Throws
  // std::runtime_error when the address cannot be bound.
  int bind();
  // Serves until drain(); returns when every request let in has been answered.
  void serve();
  // Stops accepting and lets in-flight requests finish. Any thread, any number of times.
  void drain() { server_.drain(); }

  // The route table: every route's method, pattern, handler, key and label, once.
  static const std::vector<RouteSpec>& routes();

 private:
  void install_routes();
  void install_request_hooks();
  void install_prechecks();
  void install_error_handlers();
  void install_logger();
  void install_route_table();

  // Before a body is read; false: `res` holds the refusal.
  bool precheck(RequestContext& context, const httplib::Request& req, httplib::Response& res);
  bool precheck_post(RequestContext& context, const httplib::Request& req, httplib::Response& res);
  std::string read_body(RequestContext& context, const httplib::Request& req,
                        const httplib::ContentReader& reader);

  // The handlers of the route table.
  void segment(RequestContext& context, const httplib::Request& req, httplib::Response& res,
               const httplib::ContentReader* body);
  void plan(RequestContext& context, const httplib::Request& req, httplib::Response& res,
            const httplib::ContentReader* body);
  void score(RequestContext& context, const httplib::Request& req, httplib::Response& res,
             const httplib::ContentReader* body);
  void get_mesh(RequestContext& context, const httplib::Request& req, httplib::Response& res,
                const httplib::ContentReader* body);
  void delete_mesh(RequestContext& context, const httplib::Request& req, httplib::Response& res,
                   const httplib::ContentReader* body);
  void version(RequestContext& context, const httplib::Request& req, httplib::Response& res,
               const httplib::ContentReader* body);
  void healthz(RequestContext& context, const httplib::Request& req, httplib::Response& res,
               const httplib::ContentReader* body);
  void readyz(RequestContext& context, const httplib::Request& req, httplib::Response& res,
              const httplib::ContentReader* body);
  void metrics(RequestContext& context, const httplib::Request& req, httplib::Response& res,
               const httplib::ContentReader* body);
  void openapi(RequestContext& context, const httplib::Request& req, httplib::Response& res,
               const httplib::ContentReader* body);
  void viewer(RequestContext& context, const httplib::Request& req, httplib::Response& res,
              const httplib::ContentReader* body);

  // A POST route: read the body under the limits, parse it, let `answer` compute.
  template <class Answer>
  void post(RequestContext& context, const httplib::Request& req, httplib::Response& res,
            const httplib::ContentReader& body, Answer answer);
  RequestClock request_clock() const;
  std::string metrics_text() const;

  const ServeConfig& config_;
  Service& service_;
  Metrics& metrics_;
  std::optional<ApiKey> api_key_;
  GuardedServer server_;
  std::atomic<size_t> inflight_body_bytes_{0};
};

}  // namespace quadgrasp::server
