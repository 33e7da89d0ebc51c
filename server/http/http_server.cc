#include "server/http/http_server.h"

#include <algorithm>
#include <cctype>
#include <random>
#include <stdexcept>
#include <thread>

#include "api/json_limits.h"
#include "api/service_request.h"
#include "core/common/errors.h"
#include "core/common/parse_number.h"
#include "server/http/openapi_document.h"
#include "server/http/request_headers.h"
#include "server/http/viewer_assets.h"
#include "server/service/json_log.h"
#include "server/service/problem.h"

namespace quadgrasp::server {
namespace {

using httplib::Request;
using httplib::Response;
using Clock = std::chrono::steady_clock;
using HandlerResponse = httplib::Server::HandlerResponse;

// httplib's regular expression for a table pattern.
std::string route_regex(std::string pattern) {
  const size_t id = pattern.find("{id}");
  if (id != std::string::npos) pattern.replace(id, 4, "([^/]+)");
  return pattern;
}

// The API key a request carries: its Authorization header; for the viewer's files
// without one, the cookie its key page sets (request_headers.h).
std::string credential_of(const Request& req) {
  if (req.has_header("Authorization")) return req.get_header_value("Authorization");
  return viewer_cookie_credential(req.path, req.get_header_value("Cookie"));
}

std::optional<size_t> content_length(const Request& req) {
  return parse_content_length(req.get_header_value("Content-Length"));
}

// The table's methods of the first pattern that matches `path`, as an Allow header
// ("GET, HEAD, DELETE"), and that pattern's first row; none: no route.
struct PathMatch {
  const RouteSpec* first = nullptr;
  std::string allow;
};

PathMatch match_path(const std::string& path) {
  PathMatch m;
  for (const RouteSpec& r : HttpServer::routes()) {
    if (m.first ? std::string_view(r.pattern) != m.first->pattern : !route_matches(r.pattern, path))
      continue;
    if (!m.first) m.first = &r;
    m.allow += std::string(m.allow.empty() ? "" : ", ") + r.method;
    if (std::string_view(r.method) == "GET") m.allow += ", HEAD";
  }
  return m;
}

const RouteSpec* route_for(const PathMatch& m, const std::string& method) {
  const std::string wanted = method == "HEAD" ? "GET" : method;
  for (const RouteSpec& r : HttpServer::routes())
    if (m.first && std::string_view(r.pattern) == m.first->pattern && r.method == wanted) return &r;
  return nullptr;
}

const char* label(const RequestContext& context) {
  return context.route ? context.route->pattern : "other";
}

// The serving connection's request context (made by on_request_begin).
RequestContext& context_of_current() {
  ConnectionControl* c = GuardedServer::current();
  if (!c->request_context) c->request_context = std::make_shared<RequestContext>();
  return *static_cast<RequestContext*>(c->request_context.get());
}

std::string new_request_id() {
  thread_local std::mt19937_64 rng(std::random_device{}() ^
                                   std::hash<std::thread::id>{}(std::this_thread::get_id()));
  char buf[33];
  std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(rng()),
                static_cast<unsigned long long>(rng()));
  return buf;
}

const std::string& request_id_for(RequestContext& context, const Request& req) {
  if (context.request_id.empty()) {
    const std::string given = req.get_header_value("X-Request-Id");
    context.request_id = sane_request_id(given) ? given : new_request_id();
  }
  return context.request_id;
}

void tag(RequestContext& context, const Request& req, Response& res) {
  if (!res.has_header("X-Request-Id")) res.set_header("X-Request-Id", request_id_for(context, req));
}

// Answer, then close the connection (the body, or the rest of it, stays unread).
// httplib 0.11 decides on "Connection: close" from the request's header alone, so
// that is where it goes; the Request is httplib's local and ours to edit.
void close_after(const Request& req) {
  if (ConnectionControl* c = GuardedServer::current()) c->close_after_response();
  auto& headers = const_cast<Request&>(req).headers;
  headers.erase("Connection");
  headers.emplace("Connection", "close");
}

void send_json(RequestContext& context, Response& res, int status, const api::Json& body,
               const char* type = "application/json") {
  res.status = status;
  res.set_content(body.dump(-1, ' ', false, api::Json::error_handler_t::replace), type);
  context.status = status;
}

void send_problem(RequestContext& context, const Request& req, Response& res, const Problem& p) {
  tag(context, req, res);
  for (const auto& [key, value] : p.headers) res.set_header(key, value);
  if (!p.internal.empty()) context.error = p.internal;
  send_json(context, res, p.status, problem_json(p, request_id_for(context, req)),
            kProblemContentType);
}

bool chunked(const Request& req) {
  return lower_trimmed(req.get_header_value("Transfer-Encoding")) == "chunked";
}

bool has_body(const Request& req) {
  return chunked(req) ||
         (req.has_header("Content-Length") && req.get_header_value("Content-Length") != "0");
}

std::string bytes_text(size_t n) {
  return std::to_string(n) + " bytes";
}

// Bytes of request bodies held at once, over all connections.
class BodyReservation {
 public:
  BodyReservation(std::atomic<size_t>& total, size_t limit) : total_(total), limit_(limit) {}
  ~BodyReservation() { total_.fetch_sub(held_); }
  BodyReservation(const BodyReservation&) = delete;
  BodyReservation& operator=(const BodyReservation&) = delete;
  bool grow_to(size_t bytes) {
    if (bytes <= held_) return true;
    const size_t add = bytes - held_;
    if (total_.fetch_add(add) + add > limit_) {
      total_.fetch_sub(add);
      return false;
    }
    held_ = bytes;
    return true;
  }

 private:
  std::atomic<size_t>& total_;
  size_t limit_, held_ = 0;
};

Overloaded too_many_bodies(size_t limit) {
  return Overloaded("the server holds " + bytes_text(limit) +
                    " of request bodies already (--max-inflight-body-bytes): retry later");
}

}  // namespace

HttpServer::HttpServer(const ServeConfig& config, Service& service, Metrics& metrics,
                       std::optional<ApiKey> api_key)
    : config_(config),
      service_(service),
      metrics_(metrics),
      api_key_(std::move(api_key)),
      server_(
          [&] {
            ConnectionLimits limits;
            auto ms = [](double s) { return std::chrono::milliseconds(int64_t(s * 1000)); };
            limits.io_timeout = ms(config.io_timeout_seconds);
            limits.keep_alive = ms(config.keep_alive_seconds);
            limits.keep_alive_requests = config.keep_alive_requests;
            limits.receive_timeout = ms(config.receive_seconds);
            // Chunk framing on top of the body; tiny chunks beyond 2x overhead get 413.
            limits.max_body_input_bytes = 2 * config.max_body_bytes + (size_t{1} << 20);
            return limits;
          }(),
          config.http_threads) {
  install_routes();
}

int HttpServer::bind() {
  const int port = server_.bind(config_.host, config_.port);
  if (port < 0)
    throw std::runtime_error("--listen: cannot listen on " + config_.listen +
                             " (in use, or not an address of this machine)");
  return port;
}

void HttpServer::serve() {
  server_.serve();
}

std::string HttpServer::metrics_text() const {
  std::vector<Gauge> gauges = service_.gauges();
  gauges.push_back(
      {"quadgrasp_http_connections", "Open HTTP connections", double(server_.open_connections())});
  gauges.push_back({"quadgrasp_http_connections_waiting",
                    "Accepted connections waiting for an HTTP thread",
                    double(server_.waiting_connections())});
  gauges.push_back(
      {"quadgrasp_http_threads", "HTTP threads (--http-threads)", double(config_.http_threads)});
  gauges.push_back({"quadgrasp_inflight_body_bytes", "Request body bytes held in memory",
                    double(inflight_body_bytes_.load())});
  gauges.push_back(
      {"quadgrasp_draining", "1 after SIGTERM or SIGINT", server_.draining() ? 1.0 : 0.0});
  return metrics_.render(gauges);
}

const std::vector<RouteSpec>& HttpServer::routes() {
  static const std::vector<RouteSpec> table = {
      {"POST", "/v1/segment", &HttpServer::segment, true, false},
      {"POST", "/v1/plan", &HttpServer::plan, true, false},
      {"POST", "/v1/score", &HttpServer::score, true, true},
      {"GET", "/v1/meshes/{id}", &HttpServer::get_mesh, true, false},
      {"DELETE", "/v1/meshes/{id}", &HttpServer::delete_mesh, true, false},
      {"GET", "/v1/version", &HttpServer::version, true, false},
      {"GET", "/healthz", &HttpServer::healthz, false, false},
      {"GET", "/readyz", &HttpServer::readyz, false, false},
      {"GET", "/metrics", &HttpServer::metrics, false, false},
      {"GET", "/openapi.json", &HttpServer::openapi, false, false},
      {"GET", "/viewer", &HttpServer::viewer, true, false},
      {"GET", "/viewer/login", &HttpServer::viewer, false, false},
      {"GET", "/viewer/login.js", &HttpServer::viewer, false, false},
      {"GET", "/viewer/{id}", &HttpServer::viewer, true, false},
  };
  return table;
}

void HttpServer::install_routes() {
  server_.set_payload_max_length(
      config_.max_body_bytes);  // also httplib's own check, for DELETE bodies
  install_request_hooks();
  install_prechecks();
  install_error_handlers();
  install_logger();
  install_route_table();
}

void HttpServer::install_request_hooks() {
  server_.on_request_begin = [](ConnectionControl& c) {
    c.request_context = std::make_shared<RequestContext>();
  };
  server_.on_request_end = [this](ConnectionControl& c) {
    const RequestContext& context = *static_cast<RequestContext*>(c.request_context.get());
    // httplib refused the request line or headers itself: the stream cannot be trusted.
    if (!context.parsed) c.close_after_response();
    // The answer was never written (the client went away): count and log it anyway.
    if (context.parsed && !context.logged) {
      const double seconds =
          std::chrono::duration<double>(Clock::now() - c.request_start()).count();
      metrics_.observe_request(label(context), context.status, seconds);
      log_json({{"event", "request"},
                {"request_id", context.request_id},
                {"method", context.method},
                {"path", context.path},
                {"route", label(context)},
                {"status", context.status},
                {"ms", seconds * 1000},
                {"answer_sent", false}});
    }
  };
}

void HttpServer::install_prechecks() {
  server_.set_expect_100_continue_handler([this](const Request& req, Response& res) {
    return precheck(context_of_current(), req, res) ? 100 : res.status;
  });
  server_.set_pre_routing_handler([this](const Request& req, Response& res) {
    return precheck(context_of_current(), req, res) ? HandlerResponse::Unhandled
                                                    : HandlerResponse::Handled;
  });
}

// Everything that can be decided from the request line and headers, before a body is read.
bool HttpServer::precheck(RequestContext& context, const Request& req, Response& res) {
  tag(context, req, res);
  res.set_header("X-Quadgrasp-Replica", config_.replica_name);
  context.parsed = true;
  context.method = req.method;
  context.path = req.path;
  const PathMatch path = match_path(req.path);
  context.route = route_for(path, req.method);
  if (!context.route) context.route = path.first;  // the label of a 405
  auto refuse = [&](Problem p) {
    if (has_body(req)) close_after(req);
    send_problem(context, req, res, p);
    return false;
  };
  if (!path.first)
    return refuse({404, "no route " + req.path + " (the routes are in GET /openapi.json)", {}, {}});
  if (!route_for(path, req.method))
    return refuse({405,
                   req.method + " is not allowed on " + path.first->pattern +
                       " (allowed: " + path.allow + ")",
                   {{"Allow", path.allow}},
                   {}});
  if (context.route->needs_key && api_key_ && !api_key_->accepts(credential_of(req))) {
    // A browser opening the viewer: to the key page, which sets the cookie.
    if (std::string_view(context.route->pattern) == "/viewer") {
      const std::string id = req.get_param_value("mesh_id");
      res.status = context.status = 303;
      res.set_header("Location",
                     "/viewer/login" + (api::is_mesh_id(id) ? "?mesh_id=" + id : std::string()));
      return false;
    }
    return refuse({401,
                   req.has_header("Authorization")
                       ? "the API key is not accepted"
                       : "this route needs 'Authorization: Bearer <API key>'",
                   {{"WWW-Authenticate", "Bearer realm=\"quadgrasp\""}},
                   {}});
  }
  if (req.method != "POST") {
    if (has_body(req)) close_after(req);  // a GET or DELETE body is not read, nor wanted
    return true;
  }
  return precheck_post(context, req, res);
}

// The headers of a POST: its framing, encoding, size and content type.
bool HttpServer::precheck_post(RequestContext& context, const Request& req, Response& res) {
  auto refuse = [&](Problem p) {
    if (has_body(req)) close_after(req);
    send_problem(context, req, res, p);
    return false;
  };
  const std::string te = req.get_header_value("Transfer-Encoding");
  if (!te.empty() && !chunked(req))
    return refuse(
        {415,
         "Transfer-Encoding '" + te + "' is not accepted: send the body as it is, or chunked",
         {},
         {}});
  const std::string ce = req.get_header_value("Content-Encoding");
  if (!ce.empty() && lower_trimmed(ce) != "identity")
    return refuse({415,
                   "Content-Encoding '" + ce +
                       "' is not accepted: send the body uncompressed (a compressed body could "
                       "inflate past the "
                       "body limit)",
                   {},
                   {}});
  if (req.get_header_value_count("Content-Length") > 1)
    return refuse({400, "more than one Content-Length", {}, {}});
  if (req.has_header("Content-Length")) {
    if (chunked(req))
      return refuse({400, "Content-Length and Transfer-Encoding: chunked together", {}, {}});
    const auto length = content_length(req);
    if (!length) return refuse({400, "Content-Length is not a number", {}, {}});
    if (*length > config_.max_body_bytes)
      return refuse({413,
                     "the body is " + bytes_text(*length) + ", over the limit of " +
                         bytes_text(config_.max_body_bytes) + " (--max-body-bytes)",
                     {},
                     {}});
  } else if (!chunked(req)) {
    return refuse({411, "a POST needs Content-Length or Transfer-Encoding: chunked", {}, {}});
  }
  const auto type = body_type(req.get_header_value("Content-Type"));
  if (!type)
    return refuse({415,
                   "Content-Type '" + req.get_header_value("Content-Type") +
                       "' is not accepted: send application/json, or the mesh file as model/stl, "
                       "model/obj, model/gltf-binary, application/ply or "
                       "application/octet-stream with ?format=",
                   {},
                   {}});
  if (context.route->json_only && !type->json)
    return refuse({415,
                   std::string("POST ") + context.route->pattern +
                       " takes application/json: it needs a grasp",
                   {},
                   {}});
  if (type->json && !req.params.empty())
    return refuse(
        {400,
         "query parameters go with a raw mesh body; with a JSON body put the options in it (" +
             req.params.begin()->first + ")",
         {},
         {}});
  return true;
}

void HttpServer::install_error_handlers() {
  // Errors httplib answers itself (a bad request line, 414, 416, ...) get a problem too.
  server_.set_error_handler(
      httplib::Server::HandlerWithResponse([this](const Request& req, Response& res) {
        if (!res.body.empty()) return HandlerResponse::Unhandled;
        RequestContext& context = context_of_current();
        const ConnectionControl* c = GuardedServer::current();
        if (c && c->receive_timed_out()) {
          send_problem(context, req, res,
                       {408,
                        "the request did not arrive within " +
                            std::to_string(int(config_.receive_seconds)) + " s (--receive-timeout)",
                        {},
                        {}});
          return HandlerResponse::Handled;
        }
        send_problem(context, req, res,
                     {res.status,
                      std::string(status_title(res.status)) + " (refused by the HTTP layer)",
                      {},
                      {}});
        return HandlerResponse::Handled;
      }));
  server_.set_exception_handler([](const Request& req, Response& res, std::exception_ptr error) {
    try {
      std::rethrow_exception(error);
    } catch (...) {
      send_problem(context_of_current(), req, res, problem_from_current_exception());
    }
  });
}

void HttpServer::install_logger() {
  server_.set_logger([this](const Request& req, const Response& res) {
    RequestContext& context = context_of_current();
    context.logged = true;
    const auto* c = GuardedServer::current();
    const double seconds =
        c ? std::chrono::duration<double>(Clock::now() - c->request_start()).count() : 0;
    metrics_.observe_request(label(context), res.status, seconds);
    api::Json line = {{"event", "request"},           {"request_id", request_id_for(context, req)},
                      {"method", req.method},         {"path", req.path},
                      {"route", label(context)},      {"status", res.status},
                      {"ms", seconds * 1000},         {"bytes_in", context.body_bytes},
                      {"bytes_out", res.body.size()}, {"remote", req.remote_addr}};
    if (!context.mesh_id.empty()) line["mesh_id"] = context.mesh_id;
    if (context.cache_hit) line["cache_hit"] = *context.cache_hit;
    if (!context.error.empty()) line["error"] = context.error;
    log_json(line);
  });
}

// Each row of routes() registered with httplib; a handler that throws answers a problem.
void HttpServer::install_route_table() {
  for (const RouteSpec& route : routes()) {
    const std::string regex = route_regex(route.pattern);
    const RouteSpec::Handler handler = route.handler;
    auto run = [this, handler](const Request& req, Response& res,
                               const httplib::ContentReader* body) {
      RequestContext& context = context_of_current();
      try {
        (this->*handler)(context, req, res, body);
      } catch (...) {
        send_problem(context, req, res, problem_from_current_exception());
      }
    };
    const std::string_view method = route.method;
    if (method == "POST")
      server_.Post(regex, [run](const Request& req, Response& res,
                                const httplib::ContentReader& reader) { run(req, res, &reader); });
    else if (method == "DELETE")
      server_.Delete(regex, [run](const Request& req, Response& res) { run(req, res, nullptr); });
    else
      server_.Get(regex, [run](const Request& req, Response& res) { run(req, res, nullptr); });
  }
}

RequestClock HttpServer::request_clock() const {
  const ConnectionControl* control = GuardedServer::current();
  const auto start = control ? control->request_start() : Clock::now();
  return {start, Deadline(start + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(config_.timeout_seconds)))};
}

// The body under --max-body-bytes and --max-inflight-body-bytes, or an HttpError.
std::string HttpServer::read_body(RequestContext& context, const Request& req,
                                  const httplib::ContentReader& reader) {
  const ConnectionControl* control = GuardedServer::current();
  BodyReservation reservation(inflight_body_bytes_, config_.max_inflight_body_bytes);
  const auto announced = content_length(req);
  if (announced && !reservation.grow_to(*announced)) {
    close_after(req);
    throw too_many_bodies(config_.max_inflight_body_bytes);
  }
  std::string body;
  if (announced) body.reserve(*announced);
  bool too_large = false, over_budget = false;
  const bool complete = reader([&](const char* data, size_t n) {
    if (body.size() + n > config_.max_body_bytes) {
      too_large = true;
      return false;
    }
    // A chunked body reserves as it grows, 256 KiB at a time.
    constexpr size_t kStep = size_t{256} << 10;
    if (!announced && !reservation.grow_to((body.size() + n + kStep) / kStep * kStep)) {
      over_budget = true;
      return false;
    }
    body.append(data, n);
    return true;
  });
  context.body_bytes = body.size();
  if (too_large || (control && control->input_limit_exceeded())) {
    close_after(req);
    throw HttpError(413, "the body is larger than the limit of " +
                             bytes_text(config_.max_body_bytes) + " (--max-body-bytes)");
  }
  if (over_budget) {
    close_after(req);
    throw too_many_bodies(config_.max_inflight_body_bytes);
  }
  if (!complete) {
    close_after(req);
    if (control && control->receive_timed_out())
      throw HttpError(408, "the request did not arrive within " +
                               std::to_string(int(config_.receive_seconds)) +
                               " s (--receive-timeout)");
    throw HttpError(400,
                    "the body ended before it was complete (connection closed or a bad chunk)");
  }
  return body;
}

// `answer(json_body, raw_body, format, clock, trace)` computes; the trace reaches the log
// line whether it answers or throws.
template <class Answer>
void HttpServer::post(RequestContext& context, const Request& req, Response& res,
                      const httplib::ContentReader& body, Answer answer) {
  RequestTrace trace;
  try {
    const RequestClock clock = request_clock();
    std::string bytes = read_body(context, req, body);
    const BodyType type = *body_type(req.get_header_value("Content-Type"));
    std::optional<api::Json> json;
    if (type.json) {
      // The DOM and the raw text are dropped as soon as the request struct is built.
      json = api::parse_request_json(bytes);
      std::string().swap(bytes);
    }
    const api::Json result = answer(std::move(json), std::move(bytes), type.format, clock, trace);
    context.mesh_id = trace.mesh_id;
    context.cache_hit = trace.cache_hit;
    send_json(context, res, 200, result);
  } catch (...) {
    context.mesh_id = trace.mesh_id;
    context.cache_hit = trace.cache_hit;
    throw;
  }
}

void HttpServer::segment(RequestContext& context, const Request& req, Response& res,
                         const httplib::ContentReader* body) {
  post(context, req, res, *body,
       [&](std::optional<api::Json> json, std::string bytes, std::optional<MeshFormat> format,
           const RequestClock& clock, RequestTrace& trace) {
         const auto request =
             json ? api::parse_segment_request(*json)
                  : api::segment_request_from_query(std::move(bytes), format, req.params);
         json.reset();  // the DOM is not needed past the request struct
         return service_.segment(request, clock, trace);
       });
}

void HttpServer::plan(RequestContext& context, const Request& req, Response& res,
                      const httplib::ContentReader* body) {
  post(context, req, res, *body,
       [&](std::optional<api::Json> json, std::string bytes, std::optional<MeshFormat> format,
           const RequestClock& clock, RequestTrace& trace) {
         const auto request =
             json ? api::parse_plan_request(*json)
                  : api::plan_request_from_query(std::move(bytes), format, req.params);
         json.reset();  // the DOM is not needed past the request struct
         return service_.plan(request, clock, trace);
       });
}

void HttpServer::score(RequestContext& context, const Request& req, Response& res,
                       const httplib::ContentReader* body) {
  // precheck_post() let only application/json through.
  post(context, req, res, *body,
       [&](std::optional<api::Json> json, std::string, std::optional<MeshFormat>,
           const RequestClock& clock, RequestTrace& trace) {
         if (!json) throw HttpError(415, "POST /v1/score takes application/json: it needs a grasp");
         const auto request = api::parse_score_request(*json);
         json.reset();
         return service_.score(request, clock, trace);
       });
}

namespace {

std::string mesh_id_of(RequestContext& context, const Request& req) {
  const std::string id = req.matches[1];
  if (!api::is_mesh_id(id))
    throw HttpError(400, "'" + id + "' is not a mesh id (64 lowercase hex digits)");
  context.mesh_id = id;
  return id;
}

}  // namespace

void HttpServer::get_mesh(RequestContext& context, const Request& req, Response& res,
                          const httplib::ContentReader*) {
  send_json(context, res, 200, service_.mesh_status(mesh_id_of(context, req)));
}

void HttpServer::delete_mesh(RequestContext& context, const Request& req, Response& res,
                             const httplib::ContentReader*) {
  service_.delete_mesh(mesh_id_of(context, req));
  res.status = 204;
  context.status = 204;
}

void HttpServer::version(RequestContext& context, const Request&, Response& res,
                         const httplib::ContentReader*) {
  send_json(context, res, 200,
            {{"name", "quadgrasp"}, {"version", QUADGRASP_VERSION}, {"api", "v1"}});
}

void HttpServer::healthz(RequestContext& context, const Request&, Response& res,
                         const httplib::ContentReader*) {
  send_json(context, res, 200, {{"status", "ok"}});
}

void HttpServer::readyz(RequestContext& context, const Request&, Response& res,
                        const httplib::ContentReader*) {
  if (server_.draining())
    send_json(context, res, 503, {{"status", "draining"}});
  else if (service_.saturated())
    send_json(context, res, 503, {{"status", "saturated"}});
  else if (const std::optional<bool> store = service_.store_reachable(); store && !*store)
    // Still 200: requests that carry their mesh work, and a Redis outage must not take
    // every replica out of the load balancer at once.
    send_json(context, res, 200, {{"status", "degraded"}, {"store", "unreachable"}});
  else if (store)
    send_json(context, res, 200, {{"status", "ready"}, {"store", "reachable"}});
  else
    send_json(context, res, 200, {{"status", "ready"}});
}

void HttpServer::metrics(RequestContext& context, const Request&, Response& res,
                         const httplib::ContentReader*) {
  res.status = 200;
  context.status = 200;
  res.set_content(metrics_text(), "text/plain; version=0.0.4; charset=utf-8");
}

void HttpServer::openapi(RequestContext& context, const Request&, Response& res,
                         const httplib::ContentReader*) {
  res.status = 200;
  context.status = 200;
  const std::string_view doc = openapi_document();
  res.set_content(doc.data(), doc.size(), "application/json");
}

void HttpServer::viewer(RequestContext& context, const Request& req, Response& res,
                        const httplib::ContentReader*) {
  const std::string name = req.path.size() > 8 ? req.path.substr(8) : "";  // after "/viewer/"
  const ViewerAsset* asset = viewer_asset(name);
  if (!asset)
    throw HttpError(404, "no viewer file '" + name +
                             "' (the viewer is GET /viewer: index.html, viewer.js, three.min.js, "
                             "OrbitControls.js)");
  if (!viewer_has_three())
    throw HttpError(503,
                    "this build of quadgrasp has no three.js: install Debian's libjs-three "
                    "(scripts/install-deps.sh) and build again");
  res.status = 200;
  context.status = 200;
  // Nothing from anywhere but this server: the page works offline and cannot be made to
  // load a script from elsewhere.
  res.set_header(
      "Content-Security-Policy",
      "default-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data: blob:");
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_header("Cache-Control", "no-cache");
  res.set_content(asset->body.data(), asset->body.size(), std::string(asset->content_type));
}

}  // namespace quadgrasp::server
