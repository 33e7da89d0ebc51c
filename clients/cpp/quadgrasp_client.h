// A C++ client for the quadgrasp HTTP/JSON service (DESIGN §2, §3), over cpp-httplib's
// httplib::Client.
//
//   quadgrasp::client::Client client({.url = "http://127.0.0.1:8080"});
//   nlohmann::json plan = client.plan(MeshFile::read("bottle.stl"), {.unit = "mm", .max_grasps =
//   5}); nlohmann::json again = client.plan(MeshId{plan["mesh_id"]});   // by id: served from the
//   cache nlohmann::json scored = client.score(MeshId{plan["mesh_id"]}, plan["grasps"][0]);
//
// Every call returns the service's JSON answer as it is (field names as in DESIGN §3;
// no typed mirror to fall out of date): with an object a grasp carries
// required_grip_force (N), with gripper.max_grip_force holds and grip_force_margin,
// with a pose tolerance robust_index; each only when computed (check contains()). An answer that is
// not 2xx throws Error with the problem+json {type, title, status, detail, request_id}; a server
// that cannot be reached, or that does not answer within the timeout, throws Error with status() 0.
//
// A mesh goes out as the raw body (MeshFile, when every option fits in the query
// string), as JSON with base64 data (MeshFile with Upload::json, or when the request has
// a gripper, obstacles, an object pose or a grasp), as JSON arrays (MeshArrays), or by
// the id of a mesh the server already holds (MeshId; a 404 means: send the mesh).
//
// Thread safety: calls on one Client are serialised (one connection, kept alive);
// use one Client per thread for parallel requests.
#pragma once

#include <array>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace quadgrasp::client {

using Json = nlohmann::json;

// The bytes of a mesh file; format is stl, obj, ply, off or glb.
struct MeshFile {
  std::string bytes;
  std::string format;
  // Reads a file; the format from its ending unless given. Throws std::runtime_error.
  static MeshFile read(const std::string& path, const std::string& format = "");
};
// An indexed triangle mesh in the request's unit; faces 0-based, counter-clockwise
// seen from outside.
struct MeshArrays {
  std::vector<std::array<double, 3>> vertices;
  std::vector<std::array<int64_t, 3>> faces;
};
// A mesh the server holds: the mesh_id of an earlier answer (64 hex digits).
struct MeshId {
  std::string id;
};
using MeshInput = std::variant<MeshFile, MeshArrays, MeshId>;

enum class Upload { automatic, raw, json };

// Options left empty are not sent: the server's defaults apply (DESIGN §3).
struct SegmentOptions {
  std::optional<std::string> unit;  // m, cm, mm, in: the unit the mesh is written in
  std::vector<double> levels;       // error thresholds, metres
  bool face_ids = false;
  Upload upload = Upload::automatic;
};
struct PlanOptions {
  std::optional<std::string> unit;
  std::vector<double> levels;
  Json gripper;      // null or {max_opening, pad_width, ...} in metres
  Json obstacles;    // null or a list, world frame
  Json object_pose;  // null or {position, orientation} (X_WO)
  std::optional<int> max_grasps;
  std::optional<std::string> contact_model;  // quadric or mesh
  bool allow_non_force_closure = false;      // also grasps with epsilon 0
  // The load and robustness (SI units, README "Weight, grip force, ..."): object
  // {mass (kg) | density (kg/m³), center_of_mass [3] (m, O)}; gravity (m/s², W);
  // pose_tolerance {position (m), angle (rad)}, nullopt: the server's default, a null
  // Json: off; support "lowest"; rank_by stability_index | robust_index |
  // required_grip_force | epsilon; min_separation {position, angle}.
  Json object;
  std::optional<std::array<double, 3>> gravity;
  std::optional<Json> pose_tolerance;
  std::optional<std::string> support;
  std::optional<std::string> rank_by;
  Json min_separation;
  Upload upload = Upload::automatic;
};
struct ScoreOptions {
  std::optional<std::string> unit;
  std::vector<double> levels;
  Json gripper, obstacles, object_pose;
  std::optional<std::string> contact_model;
  Json object;  // as PlanOptions's; a score has no rank_by or min_separation
  std::optional<std::array<double, 3>> gravity;
  std::optional<Json> pose_tolerance;
  std::optional<std::string> support;
};

class Error : public std::runtime_error {
 public:
  Error(int status, std::string title, std::string detail, std::string request_id, Json problem);
  int status() const { return status_; }  // 0: no answer (connection, timeout)
  const std::string& title() const { return title_; }
  const std::string& detail() const { return detail_; }
  const std::string& request_id() const { return request_id_; }
  const Json& problem() const { return problem_; }  // the problem+json, or null
  bool client_error() const { return status_ >= 400 && status_ < 500; }

 private:
  int status_;
  std::string title_, detail_, request_id_;
  Json problem_;
};

struct ClientConfig {
  std::string url = "http://127.0.0.1:8080";  // http://HOST:PORT (https if httplib has OpenSSL)
  std::string api_key;                        // sent as Authorization: Bearer when not empty
  std::chrono::milliseconds timeout{60'000};  // connect, and each read or write
};

class Client {
 public:
  explicit Client(const ClientConfig& config = {});
  ~Client();
  Client(Client&&) noexcept;
  Client& operator=(Client&&) noexcept;

  Json segment(const MeshInput& mesh, const SegmentOptions& options = {});
  Json plan(const MeshInput& mesh, const PlanOptions& options = {});
  // grasp: {"pose": {position, orientation}} or a grasp of a plan answer. When the answer's
  // "rejected" is not null, its grasp's width, contacts, stability_index and epsilon are
  // null (read them only from a held score, or check is_null()).
  Json score(const MeshInput& mesh, const Json& grasp, const ScoreOptions& options = {});
  Json get_mesh(const std::string& mesh_id);
  Json delete_mesh(const std::string& mesh_id);  // null when the server answers 204
  Json health();
  Json ready();
  Json version();
  Json openapi();
  std::string metrics();  // Prometheus text

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadgrasp::client
