#include "api/scene_json.h"

#include <cmath>
#include <map>
#include <set>

#include "api/bad_request.h"
#include "api/request_json.h"
#include "api/service_request.h"
#include "core/common/errors.h"

namespace quadgrasp::api {
namespace {

Eigen::Vector3d vector3(const Json& j, const std::string& field) {
  if (!j.is_array() || j.size() != 3) bad(field + ": must be an array of 3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number() || !std::isfinite(j[i].get<double>()))
      bad(field + ": must be 3 finite numbers");
    v[i] = j[i].get<double>();
  }
  return v;
}

// The obstacle's type, after refusing unknown fields and missing required ones.
std::string checked_type(const Json& o, const std::string& name) {
  if (!o.is_object() || !o.contains("type") || !o["type"].is_string())
    bad(name + ": must be an object with a type (plane, box or mesh)");
  const std::string type = o["type"].get<std::string>();
  static const std::map<std::string, std::set<std::string>> fields = {
      {"plane", {"type", "point", "normal"}},
      {"box", {"type", "pose", "size"}},
      {"mesh", {"type", "mesh_id", "mesh"}}};
  const auto known = fields.find(type);
  if (known == fields.end()) bad(name + ".type: '" + type + "' is not one of plane, box, mesh");
  for (const auto& [key, value] : o.items())
    if (!known->second.count(key)) {
      std::string list;
      for (const auto& k : known->second) list += (list.empty() ? "" : ", ") + k;
      bad(name + "." + key + ": unknown field of a " + type + " obstacle (known: " + list + ")");
    }
  for (const auto& key : known->second)
    if (type != "mesh" && !o.contains(key))
      bad(name + "." + key + ": required for a " + type + " obstacle");
  return type;
}

MeshObstacleRef mesh_obstacle(const Json& o, const std::string& name) {
  const auto id = o.find("mesh_id");
  const auto inline_mesh = o.find("mesh");
  if (id != o.end() && inline_mesh != o.end()) bad(name + ": mesh_id or mesh, not both");
  MeshObstacleRef ref;
  if (id != o.end()) {
    if (!id->is_string() || !is_mesh_id(id->get<std::string>()))
      bad(name + ".mesh_id: must be a mesh id (64 hex digits)");
    ref.mesh_id = id->get<std::string>();
  } else if (inline_mesh != o.end()) {
    ref.mesh = parse_mesh_json(*inline_mesh, name + ".mesh");
  } else {
    bad(name + ": a mesh obstacle needs mesh_id or mesh");
  }
  return ref;
}

ObstacleRequest obstacle(const Json& o, const std::string& name) {
  const std::string type = checked_type(o, name);
  if (type == "plane") {
    ObstaclePlane p;
    p.point_W = vector3(o.value("point", Json()), name + ".point");
    p.normal_W = vector3(o.value("normal", Json()), name + ".normal");
    if (!(p.normal_W.norm() > 1e-9)) bad(name + ".normal: must not be zero");
    p.normal_W.normalize();
    return p;
  }
  if (type == "box") {
    ObstacleBox b;
    b.X_WB = parse_pose(o["pose"], (name + ".pose").c_str());
    b.size = vector3(o.value("size", Json()), name + ".size");
    if (!(b.size.minCoeff() > 0) || b.size.maxCoeff() > 100)
      bad(name + ".size: must be 3 lengths in (0, 100] m");
    return b;
  }
  return mesh_obstacle(o, name);
}

}  // namespace

SceneRequest parse_scene(const Json& obstacles, const Json& object_pose) {
  SceneRequest scene;
  if (!object_pose.is_null()) scene.X_WO = parse_pose(object_pose, "object_pose");
  if (obstacles.is_null()) return scene;
  if (!obstacles.is_array()) bad("obstacles: must be a list");
  if (obstacles.size() > kMaxObstacles)
    bad("obstacles: at most " + std::to_string(kMaxObstacles) + " obstacles");
  for (size_t i = 0; i < obstacles.size(); ++i)
    scene.obstacles.push_back(obstacle(obstacles[i], "obstacles[" + std::to_string(i) + "]"));
  return scene;
}

Scene resolve_scene(const SceneRequest& request, const ObstacleMeshSource& source) {
  Scene scene;
  scene.X_WO = request.X_WO;
  for (size_t i = 0; i < request.obstacles.size(); ++i) {
    const auto* ref = std::get_if<MeshObstacleRef>(&request.obstacles[i]);
    if (!ref) {
      std::visit(
          [&](const auto& o) {
            if constexpr (!std::is_same_v<std::decay_t<decltype(o)>, MeshObstacleRef>)
              scene.obstacles.push_back(o);
          },
          request.obstacles[i]);
      continue;
    }
    const std::shared_ptr<const ImportedMesh> held =
        ref->mesh_id ? source.find(*ref->mesh_id, i) : source.import(*ref->mesh);
    if (!held) bad("obstacles[" + std::to_string(i) + "]: no mesh");
    scene.obstacles.push_back(ObstacleMesh{std::shared_ptr<const Mesh>(held, &held->mesh)});
  }
  return scene;
}

}  // namespace quadgrasp::api
