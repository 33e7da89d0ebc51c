#include "server/http/http_server.h"

#include <algorithm>
#include <cctype>
#include <random>
#include <stdexcept>
#include <thread>

#include "api/json_limits.h"
#include "api/service_request.h"
#include "core/common/errors.h"
#include "server/http/json_log.h"
#include "server/http/openapi_document.h"
#include "server/service/problem.h"

namespace quadgrasp::server {
namespace {

using httplib::Request;
using httplib::Response;
using Clock = std::chrono::steady_clock;
using HandlerResponse = httplib::Server::HandlerResponse;

enum class Route { segment, plan, score, mesh, version, healthz, readyz, metrics, openapi, none };

struct RouteInfo {
  Route route = Route::none;
  const char* name = "other";  // the pattern: the route label of metrics and logs
  const char* allow = "";
  bool v1 = false;  // needs the API key
};

RouteInfo match_route(const std::string& path) {
  static const RouteInfo table[] = {
      {Route::segment, "/v1/segment", "POST", true},
      {Route::plan, "/v1/plan", "POST", true},
      {Route::score, "/v1/score", "POST", true},
      {Route::version, "/v1/version", "GET, HEAD", true},
      {Route::healthz, "/healthz", "GET, HEAD", false},
      {Route::readyz, "/readyz", "GET, HEAD", false},
      {Route::metrics, "/metrics", "GET, HEAD", false},
      {Route::openapi, "/openapi.json", "GET, HEAD", false},
  };
  for (const RouteInfo& r : table)
    if (path == r.name) return r;
  constexpr std::string_view prefix = "/v1/meshes/";
  if (path.rfind(prefix, 0) == 0 && path.size() > prefix.size() &&
      path.find('/', prefix.size()) == std::string::npos)
    return {Route::mesh, "/v1/meshes/{id}", "GET, HEAD, DELETE", true};
  return {};
}

bool method_allowed(const RouteInfo& r, const std::string& method) {
  const std::string allow = std::string(", ") + r.allow + ",";
  return allow.find(", " + method + ",") != std::string::npos;
}

// What the serving thread knows about its current request, for the log and metrics.
struct RequestState {
  std::string request_id, method, path;
  RouteInfo route;
  bool parsed = false;  // a request line and headers arrived and were checked
  bool logged = false;
  int status = 0;
  std::string mesh_id;
  std::optional<bool> cache_hit;
  size_t body_bytes = 0;
  std::string error;  // what a 500 hid from the client
};
thread_local RequestState t_request;

std::string new_request_id() {
  thread_local std::mt19937_64 rng(std::random_device{}() ^
                                   std::hash<std::thread::id>{}(std::this_thread::get_id()));
  char buf[33];
  std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(rng()),
                static_cast<unsigned long long>(rng()));
  return buf;
}

bool sane_request_id(const std::string& id) {
  return !id.empty() && id.size() <= 128 && std::all_of(id.begin(), id.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' ||
           c == ':';
  });
}

const std::string& request_id_for(const Request& req) {
  if (t_request.request_id.empty()) {
    const std::string given = req.get_header_value("X-Request-Id");
    t_request.request_id = sane_request_id(given) ? given : new_request_id();
  }
  return t_request.request_id;
}

void tag(const Request& req, Response& res) {
  if (!res.has_header("X-Request-Id")) res.set_header("X-Request-Id", request_id_for(req));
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

void send_json(Response& res, int status, const api::Json& body,
               const char* type = "application/json") {
  res.status = status;
  res.set_content(body.dump(-1, ' ', false, api::Json::error_handler_t::replace), type);
  t_request.status = status;
}

void send_problem(const Request& req, Response& res, const Problem& p) {
  tag(req, res);
  for (const auto& [key, value] : p.headers) res.set_header(key, value);
  if (!p.internal.empty()) t_request.error = p.internal;
  send_json(res, p.status, problem_json(p, request_id_for(req)), kProblemContentType);
}

std::string lower_trimmed(std::string_view s) {
  const size_t b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  s = s.substr(b, s.find_last_not_of(" \t") - b + 1);
  std::string out(s);
  for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool chunked(const Request& req) {
  return lower_trimmed(req.get_header_value("Transfer-Encoding")) == "chunked";
}

bool has_body(const Request& req) {
  return chunked(req) ||
         (req.has_header("Content-Length") && req.get_header_value("Content-Length") != "0");
}

std::optional<size_t> content_length(const Request& req) {
  const std::string v = req.get_header_value("Content-Length");
  if (v.empty() || v.size() > 19 || !std::all_of(v.begin(), v.end(), ::isdigit))
    return std::nullopt;
  return size_t(std::stoull(v));
}

struct BodyType {
  bool json = false;
  std::optional<MeshFormat> format;  // what a mesh content type says; none for octet-stream
};

std::optional<BodyType> body_type(const std::string& content_type) {
  const std::string t =
      lower_trimmed(std::string_view(content_type).substr(0, content_type.find(';')));
  if (t == "application/json") return BodyType{true, std::nullopt};
  if (t == "model/stl") return BodyType{false, MeshFormat::stl};
  if (t == "model/obj") return BodyType{false, MeshFormat::obj};
  if (t == "model/gltf-binary") return BodyType{false, MeshFormat::glb};
  if (t == "application/octet-stream") return BodyType{false, std::nullopt};
  return std::nullopt;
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

void HttpServer::install_routes() {
  auto& s = server_;
  s.set_payload_max_length(config_.max_body_bytes);  // also httplib's own check, for DELETE bodies

  s.on_request_begin = [] { t_request = RequestState(); };
  s.on_request_end = [this] {
    // httplib refused the request line or headers itself: the stream cannot be trusted.
    if (!t_request.parsed)
      if (ConnectionControl* c = GuardedServer::current()) c->close_after_response();
    // The answer was never written (the client went away): count and log it anyway.
    if (t_request.parsed && !t_request.logged) {
      const auto* c = GuardedServer::current();
      const double seconds =
          c ? std::chrono::duration<double>(Clock::now() - c->request_start()).count() : 0;
      metrics_.observe_request(t_request.route.name, t_request.status, seconds);
      log_json({{"event", "request"},
                {"request_id", t_request.request_id},
                {"method", t_request.method},
                {"path", t_request.path},
                {"route", t_request.route.name},
                {"status", t_request.status},
                {"ms", seconds * 1000},
                {"answer_sent", false}});
    }
  };

  // Everything that can be decided from the request line and headers, before a body is
  // read. False: `res` holds the refusal.
  auto precheck = [this](const Request& req, Response& res) -> bool {
    tag(req, res);
    t_request.parsed = true;
    t_request.method = req.method;
    t_request.path = req.path;
    t_request.route = match_route(req.path);
    const RouteInfo& route = t_request.route;
    auto refuse = [&](Problem p) {
      if (has_body(req)) close_after(req);
      send_problem(req, res, p);
      return false;
    };
    if (route.route == Route::none)
      return refuse(
          {404, "no route " + req.path + " (the routes are in GET /openapi.json)", {}, {}});
    if (!method_allowed(route, req.method))
      return refuse(
          {405,
           req.method + " is not allowed on " + route.name + " (allowed: " + route.allow + ")",
           {{"Allow", route.allow}},
           {}});
    if (route.v1 && api_key_ && !api_key_->accepts(req.get_header_value("Authorization")))
      return refuse({401,
                     req.has_header("Authorization")
                         ? "the API key is not accepted"
                         : "this route needs 'Authorization: Bearer <API key>'",
                     {{"WWW-Authenticate", "Bearer realm=\"quadgrasp\""}},
                     {}});
    if (req.method != "POST") {
      if (has_body(req)) close_after(req);  // a GET or DELETE body is not read, nor wanted
      return true;
    }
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
                         "model/obj, "
                         "model/gltf-binary or application/octet-stream with ?format=",
                     {},
                     {}});
    if (route.route == Route::score && !type->json)
      return refuse({415, "POST /v1/score takes application/json: it needs a grasp", {}, {}});
    if (type->json && !req.params.empty())
      return refuse(
          {400,
           "query parameters go with a raw mesh body; with a JSON body put the options in it (" +
               req.params.begin()->first + ")",
           {},
           {}});
    return true;
  };

  s.set_expect_100_continue_handler([precheck](const Request& req, Response& res) {
    return precheck(req, res) ? 100 : res.status;
  });
  s.set_pre_routing_handler([precheck](const Request& req, Response& res) {
    return precheck(req, res) ? HandlerResponse::Unhandled : HandlerResponse::Handled;
  });

  // Errors httplib answers itself (a bad request line, 414, 416, ...) get a problem too.
  s.set_error_handler(
      httplib::Server::HandlerWithResponse([this](const Request& req, Response& res) {
        if (!res.body.empty()) return HandlerResponse::Unhandled;
        const ConnectionControl* c = GuardedServer::current();
        if (c && c->receive_timed_out()) {
          send_problem(req, res,
                       {408,
                        "the request did not arrive within " +
                            std::to_string(int(config_.receive_seconds)) + " s (--receive-timeout)",
                        {},
                        {}});
          return HandlerResponse::Handled;
        }
        send_problem(req, res,
                     {res.status,
                      std::string(status_title(res.status)) + " (refused by the HTTP layer)",
                      {},
                      {}});
        return HandlerResponse::Handled;
      }));
  s.set_exception_handler([](const Request& req, Response& res, std::exception_ptr error) {
    try {
      std::rethrow_exception(error);
    } catch (...) {
      send_problem(req, res, problem_from_current_exception());
    }
  });

  s.set_logger([this](const Request& req, const Response& res) {
    t_request.logged = true;
    const auto* c = GuardedServer::current();
    const double seconds =
        c ? std::chrono::duration<double>(Clock::now() - c->request_start()).count() : 0;
    metrics_.observe_request(t_request.route.name, res.status, seconds);
    api::Json line = {
        {"event", "request"},
        {"request_id", t_request.request_id.empty() ? request_id_for(req) : t_request.request_id},
        {"method", req.method},
        {"path", req.path},
        {"route", t_request.route.name},
        {"status", res.status},
        {"ms", seconds * 1000},
        {"bytes_in", t_request.body_bytes},
        {"bytes_out", res.body.size()},
        {"remote", req.remote_addr}};
    if (!t_request.mesh_id.empty()) line["mesh_id"] = t_request.mesh_id;
    if (t_request.cache_hit) line["cache_hit"] = *t_request.cache_hit;
    if (!t_request.error.empty()) line["error"] = t_request.error;
    log_json(line);
  });

  // The POST routes: read the body under the limits, parse it, hand it to the service.
  auto post = [this](Route route) {
    return [this, route](const Request& req, Response& res, const httplib::ContentReader& reader) {
      RequestTrace trace;
      try {
        const ConnectionControl* control = GuardedServer::current();
        const auto start = control ? control->request_start() : Clock::now();
        const RequestClock clock{
            start, Deadline(start + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(config_.timeout_seconds)))};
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
        t_request.body_bytes = body.size();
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
          throw HttpError(
              400, "the body ended before it was complete (connection closed or a bad chunk)");
        }
        const BodyType type = *body_type(req.get_header_value("Content-Type"));
        api::Json answer;
        if (type.json) {
          // The DOM and the raw text are dropped as soon as the request struct is built.
          auto parsed = [&](auto parse) {
            api::Json j = api::parse_request_json(body);
            std::string().swap(body);
            return parse(j);
          };
          if (route == Route::segment)
            answer = service_.segment(parsed(api::parse_segment_request), clock, trace);
          if (route == Route::plan)
            answer = service_.plan(parsed(api::parse_plan_request), clock, trace);
          if (route == Route::score)
            answer = service_.score(parsed(api::parse_score_request), clock, trace);
        } else {
          if (route == Route::segment)
            answer = service_.segment(
                api::segment_request_from_query(std::move(body), type.format, req.params), clock,
                trace);
          if (route == Route::plan)
            answer = service_.plan(
                api::plan_request_from_query(std::move(body), type.format, req.params), clock,
                trace);
        }
        t_request.mesh_id = trace.mesh_id;
        t_request.cache_hit = trace.cache_hit;
        send_json(res, 200, answer);
      } catch (...) {
        t_request.mesh_id = trace.mesh_id;
        t_request.cache_hit = trace.cache_hit;
        send_problem(req, res, problem_from_current_exception());
      }
    };
  };
  s.Post("/v1/segment", post(Route::segment));
  s.Post("/v1/plan", post(Route::plan));
  s.Post("/v1/score", post(Route::score));

  // GET and DELETE routes; `answer` fills res or throws.
  auto guarded = [](auto answer) {
    return [answer](const Request& req, Response& res) {
      try {
        answer(req, res);
      } catch (...) {
        send_problem(req, res, problem_from_current_exception());
      }
    };
  };
  auto mesh_id_of = [](const Request& req) {
    const std::string id = req.matches[1];
    if (!api::is_mesh_id(id))
      throw HttpError(400, "'" + id + "' is not a mesh id (64 lowercase hex digits)");
    t_request.mesh_id = id;
    return id;
  };
  s.Get("/v1/meshes/([^/]+)", guarded([this, mesh_id_of](const Request& req, Response& res) {
          send_json(res, 200, service_.mesh_status(mesh_id_of(req)));
        }));
  s.Delete("/v1/meshes/([^/]+)", guarded([this, mesh_id_of](const Request& req, Response& res) {
             service_.delete_mesh(mesh_id_of(req));
             res.status = 204;
             t_request.status = 204;
           }));
  s.Get(
      "/v1/version", guarded([](const Request&, Response& res) {
        send_json(res, 200, {{"name", "quadgrasp"}, {"version", QUADGRASP_VERSION}, {"api", "v1"}});
      }));
  s.Get("/healthz", guarded([](const Request&, Response& res) {
          send_json(res, 200, {{"status", "ok"}});
        }));
  s.Get("/readyz", guarded([this](const Request&, Response& res) {
          if (server_.draining())
            send_json(res, 503, {{"status", "draining"}});
          else if (service_.saturated())
            send_json(res, 503, {{"status", "saturated"}});
          else
            send_json(res, 200, {{"status", "ready"}});
        }));
  s.Get("/metrics", guarded([this](const Request&, Response& res) {
          res.status = 200;
          t_request.status = 200;
          res.set_content(metrics_text(), "text/plain; version=0.0.4; charset=utf-8");
        }));
  s.Get("/openapi.json", guarded([](const Request&, Response& res) {
          res.status = 200;
          t_request.status = 200;
          const std::string_view doc = openapi_document();
          res.set_content(doc.data(), doc.size(), "application/json");
        }));
}

}  // namespace quadgrasp::server
