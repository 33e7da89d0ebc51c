#include "clients/cpp/quadgrasp_client.h"

#include <httplib.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>

namespace quadgrasp::client {
namespace {

constexpr const char* kFormats[] = {"stl", "obj", "ply", "off", "glb"};

bool known_format(const std::string& f) {
  return std::find(std::begin(kFormats), std::end(kFormats), f) != std::end(kFormats);
}

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string base64(const std::string& in) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const uint32_t n =
        uint32_t(uint8_t(in[i])) << 16 | uint32_t(uint8_t(in[i + 1])) << 8 | uint8_t(in[i + 2]);
    for (int s : {18, 12, 6, 0}) out += kAlphabet[(n >> s) & 63];
  }
  if (i + 1 == in.size()) {
    const uint32_t n = uint32_t(uint8_t(in[i])) << 16;
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const uint32_t n = uint32_t(uint8_t(in[i])) << 16 | uint32_t(uint8_t(in[i + 1])) << 8;
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += kAlphabet[(n >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string levels_text(const std::vector<double>& levels) {
  std::string out;
  for (double v : levels) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%.17g", out.empty() ? "" : ",", v);
    out += buf;
  }
  return out;
}

bool is_mesh_id(const std::string& id) {
  return id.size() == 64 && std::all_of(id.begin(), id.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

const std::string& checked_id(const std::string& id) {
  if (!is_mesh_id(id))
    throw std::invalid_argument("'" + id + "' is not a mesh id (64 lowercase hex digits)");
  return id;
}

using Query = std::vector<std::pair<std::string, std::string>>;

std::string with_query(const std::string& path, const Query& query) {
  std::string out = path;
  for (size_t i = 0; i < query.size(); ++i)
    out += (i == 0 ? "?" : "&") + query[i].first + "=" +
           httplib::detail::encode_query_param(query[i].second);
  return out;
}

// The mesh part of a JSON body.
void put_mesh(Json& body, const MeshInput& mesh, const std::optional<std::string>& unit) {
  if (const auto* id = std::get_if<MeshId>(&mesh)) {
    if (unit)
      throw std::invalid_argument(
          "unit describes a mesh sent with the request, not one named by mesh_id");
    body["mesh_id"] = checked_id(id->id);
    return;
  }
  if (const auto* file = std::get_if<MeshFile>(&mesh)) {
    body["mesh"] = {{"format", file->format}, {"data", base64(file->bytes)}};
  } else {
    const auto& arrays = std::get<MeshArrays>(mesh);
    body["mesh"] = {{"vertices", arrays.vertices}, {"faces", arrays.faces}};
  }
  if (unit) body["unit"] = *unit;
}

}  // namespace

MeshFile MeshFile::read(const std::string& path, const std::string& format) {
  MeshFile file;
  file.format = lower(format);
  if (file.format.empty()) {
    const size_t dot = path.find_last_of('.');
    file.format = dot == std::string::npos ? "" : lower(path.substr(dot + 1));
  }
  if (!known_format(file.format))
    throw std::runtime_error(path + ": format '" + file.format +
                             "' is not one of stl, obj, ply, off, glb");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  file.bytes = std::move(bytes).str();
  return file;
}

Error::Error(int status, std::string title, std::string detail, std::string request_id,
             Json problem)
    : std::runtime_error(status ? std::to_string(status) + " " + title + ": " + detail
                                : title + ": " + detail),
      status_(status),
      title_(std::move(title)),
      detail_(std::move(detail)),
      request_id_(std::move(request_id)),
      problem_(std::move(problem)) {}

struct Client::Impl {
  explicit Impl(const ClientConfig& config) : http(config.url), config(config) {
    if (!http.is_valid())
      throw std::invalid_argument("url '" + config.url + "': expected http://HOST:PORT");
    const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(config.timeout);
    const auto micros =
        std::chrono::duration_cast<std::chrono::microseconds>(config.timeout - seconds);
    http.set_connection_timeout(seconds.count(), micros.count());
    http.set_read_timeout(seconds.count(), micros.count());
    http.set_write_timeout(seconds.count(), micros.count());
    http.set_keep_alive(true);
    http.set_url_encode(false);  // with_query() encodes the values
    if (!config.api_key.empty()) http.set_bearer_token_auth(config.api_key);
  }

  // One exchange; a 2xx answer decoded (JSON, text or null), anything else thrown.
  Json send(const std::string& method, const std::string& path, const std::string& body = {},
            const std::string& content_type = {}) {
    std::lock_guard<std::mutex> lock(mutex);
    const httplib::Headers headers = {
        {"Accept", "application/json, application/problem+json, text/plain"}};
    httplib::Result result = method == "GET"      ? http.Get(path, headers)
                             : method == "DELETE" ? http.Delete(path, headers)
                                                  : http.Post(path, headers, body, content_type);
    if (!result) {
      const httplib::Error e = result.error();
      const bool timeout = e == httplib::Error::ConnectionTimeout || e == httplib::Error::Read;
      throw Error(0, timeout ? "no answer" : "cannot reach the server",
                  method + " " + config.url + path + ": " + httplib::to_string(e), "", nullptr);
    }
    const httplib::Response& response = *result;
    const std::string type = response.get_header_value("Content-Type");
    const bool is_json = type.find("json") != std::string::npos;
    if (response.status >= 200 && response.status < 300) {
      if (response.body.empty()) return nullptr;
      if (!is_json) return response.body;
      Json answer = Json::parse(response.body, nullptr, false);
      if (answer.is_discarded())
        throw Error(0, "unreadable answer",
                    method + " " + config.url + path + ": the body is not JSON", "", nullptr);
      return answer;
    }
    Json problem = is_json ? Json::parse(response.body, nullptr, false) : Json();
    if (problem.is_discarded() || !problem.is_object()) problem = nullptr;
    auto text = [&](const char* key, const std::string& fallback) {
      return problem.is_object() && problem.contains(key) && problem[key].is_string()
                 ? problem[key].get<std::string>()
                 : fallback;
    };
    // Named first: the arguments of one call are evaluated in no fixed order, and the
    // problem is moved into the last.
    std::string title = text("title", "HTTP " + std::to_string(response.status));
    std::string detail = text("detail", response.body);
    std::string request_id = text("request_id", response.get_header_value("X-Request-Id"));
    throw Error(response.status, std::move(title), std::move(detail), std::move(request_id),
                std::move(problem));
  }

  Json mesh_request(const std::string& path, const MeshInput& mesh,
                    const std::optional<std::string>& unit, Json options, Json json_only,
                    Upload upload) {
    const auto* file = std::get_if<MeshFile>(&mesh);
    const bool raw_possible = file != nullptr && json_only.empty();
    if (upload == Upload::raw && !raw_possible)
      throw std::invalid_argument(
          "a raw upload needs a MeshFile and options that fit in the query string (no gripper, "
          "obstacles, object_pose, grasp, object, gravity, pose_tolerance or min_separation)");
    if (raw_possible && upload != Upload::json) {
      Query query;
      if (unit) query.emplace_back("unit", *unit);
      for (const auto& [key, value] : options.items()) {
        if (key == "levels")
          query.emplace_back(key, levels_text(value.get<std::vector<double>>()));
        else
          query.emplace_back(key, value.is_string() ? value.get<std::string>() : value.dump());
      }
      std::string content_type = "application/octet-stream";
      if (file->format == "stl")
        content_type = "model/stl";
      else if (file->format == "obj")
        content_type = "model/obj";
      else
        query.emplace_back("format", file->format);
      return send("POST", with_query(path, query), file->bytes, content_type);
    }
    Json body = Json::object();
    put_mesh(body, mesh, unit);
    body.update(options);
    body.update(json_only);
    return send("POST", path, body.dump(), "application/json");
  }

  httplib::Client http;
  ClientConfig config;
  std::mutex mutex;
};

Client::Client(const ClientConfig& config) : impl_(std::make_unique<Impl>(config)) {}
Client::~Client() = default;
Client::Client(Client&&) noexcept = default;
Client& Client::operator=(Client&&) noexcept = default;

Json Client::segment(const MeshInput& mesh, const SegmentOptions& o) {
  Json options = Json::object();
  if (!o.levels.empty()) options["levels"] = o.levels;
  if (o.face_ids) options["face_ids"] = true;
  return impl_->mesh_request("/v1/segment", mesh, o.unit, options, Json::object(), o.upload);
}

Json Client::plan(const MeshInput& mesh, const PlanOptions& o) {
  Json options = Json::object(), json_only = Json::object();
  if (!o.levels.empty()) options["levels"] = o.levels;
  if (o.max_grasps) options["max_grasps"] = *o.max_grasps;
  if (o.contact_model) options["contact_model"] = *o.contact_model;
  if (o.allow_non_force_closure) options["allow_non_force_closure"] = true;
  if (!o.gripper.is_null()) json_only["gripper"] = o.gripper;
  if (!o.obstacles.is_null()) json_only["obstacles"] = o.obstacles;
  if (!o.object_pose.is_null()) json_only["object_pose"] = o.object_pose;
  if (o.support) options["support"] = *o.support;
  if (o.rank_by) options["rank_by"] = *o.rank_by;
  if (!o.object.is_null()) json_only["object"] = o.object;
  if (o.gravity) json_only["gravity"] = *o.gravity;
  if (o.pose_tolerance) json_only["pose_tolerance"] = *o.pose_tolerance;
  if (!o.min_separation.is_null()) json_only["min_separation"] = o.min_separation;
  return impl_->mesh_request("/v1/plan", mesh, o.unit, options, json_only, o.upload);
}

Json Client::score(const MeshInput& mesh, const Json& grasp, const ScoreOptions& o) {
  Json options = Json::object(), json_only = {{"grasp", grasp}};
  if (!o.levels.empty()) options["levels"] = o.levels;
  if (o.contact_model) options["contact_model"] = *o.contact_model;
  if (!o.gripper.is_null()) json_only["gripper"] = o.gripper;
  if (!o.obstacles.is_null()) json_only["obstacles"] = o.obstacles;
  if (!o.object_pose.is_null()) json_only["object_pose"] = o.object_pose;
  if (o.support) options["support"] = *o.support;
  if (!o.object.is_null()) json_only["object"] = o.object;
  if (o.gravity) json_only["gravity"] = *o.gravity;
  if (o.pose_tolerance) json_only["pose_tolerance"] = *o.pose_tolerance;
  return impl_->mesh_request("/v1/score", mesh, o.unit, options, json_only, Upload::json);
}

Json Client::get_mesh(const std::string& id) {
  return impl_->send("GET", "/v1/meshes/" + checked_id(id));
}
Json Client::delete_mesh(const std::string& id) {
  return impl_->send("DELETE", "/v1/meshes/" + checked_id(id));
}
Json Client::health() {
  return impl_->send("GET", "/healthz");
}
Json Client::ready() {
  return impl_->send("GET", "/readyz");
}
Json Client::version() {
  return impl_->send("GET", "/v1/version");
}
Json Client::openapi() {
  return impl_->send("GET", "/openapi.json");
}
std::string Client::metrics() {
  const Json text = impl_->send("GET", "/metrics");
  return text.is_string() ? text.get<std::string>() : text.dump();
}

}  // namespace quadgrasp::client
