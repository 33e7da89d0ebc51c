#include "api/scene_json.h"

#include <cmath>
#include <map>
#include <set>

#include "api/request_json.h"
#include "core/common/errors.h"

namespace quadgrasp::api {
namespace {

[[noreturn]] void bad(const std::string& message) { throw InputError(InputErrorKind::invalid_argument, message); }

Eigen::Vector3d vector3(const Json& j, const std::string& field) {
  if (!j.is_array() || j.size() != 3) bad(field + ": must be an array of 3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number() || !std::isfinite(j[i].get<double>())) bad(field + ": must be 3 finite numbers");
    v[i] = j[i].get<double>();
  }
  return v;
}

}  // namespace

Scene parse_scene(const Json& obstacles, const Json& object_pose, const ObstacleMeshResolver& resolve_mesh) {
  Scene scene;
  if (!object_pose.is_null()) scene.X_WO = parse_pose(object_pose, "object_pose");
  if (obstacles.is_null()) return scene;
  if (!obstacles.is_array()) bad("obstacles: must be a list");
  if (obstacles.size() > kMaxObstacles) bad("obstacles: at most " + std::to_string(kMaxObstacles) + " obstacles");
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const Json& o = obstacles[i];
    const std::string name = "obstacles[" + std::to_string(i) + "]";
    if (!o.is_object() || !o.contains("type") || !o["type"].is_string())
      bad(name + ": must be an object with a type (plane, box or mesh)");
    const std::string type = o["type"].get<std::string>();
    static const std::map<std::string, std::set<std::string>> fields = {
        {"plane", {"type", "point", "normal"}}, {"box", {"type", "pose", "size"}}, {"mesh", {"type", "mesh_id", "mesh"}}};
    const auto known = fields.find(type);
    if (known == fields.end()) bad(name + ".type: '" + type + "' is not one of plane, box, mesh");
    for (const auto& [key, value] : o.items())
      if (!known->second.count(key)) {
        std::string list;
        for (const auto& k : known->second) list += (list.empty() ? "" : ", ") + k;
        bad(name + "." + key + ": unknown field of a " + type + " obstacle (known: " + list + ")");
      }
    for (const auto& key : known->second)
      if (type != "mesh" && !o.contains(key)) bad(name + "." + key + ": required for a " + type + " obstacle");
    if (type == "plane") {
      ObstaclePlane p;
      p.point_W = vector3(o.value("point", Json()), name + ".point");
      p.normal_W = vector3(o.value("normal", Json()), name + ".normal");
      if (!(p.normal_W.norm() > 1e-9)) bad(name + ".normal: must not be zero");
      p.normal_W.normalize();
      scene.obstacles.push_back(p);
    } else if (type == "box") {
      ObstacleBox b;
      b.X_WB = parse_pose(o["pose"], (name + ".pose").c_str());
      b.size = vector3(o.value("size", Json()), name + ".size");
      if (!(b.size.minCoeff() > 0) || b.size.maxCoeff() > 100) bad(name + ".size: must be 3 lengths in (0, 100] m");
      scene.obstacles.push_back(b);
    } else if (type == "mesh") {
      if (!resolve_mesh) bad(name + ": mesh obstacles are not supported here");
      ObstacleMesh m;
      m.mesh_W = resolve_mesh(o, i);
      if (!m.mesh_W) bad(name + ": no mesh");
      scene.obstacles.push_back(m);
    } else {
      bad(name + ".type: '" + type + "' is not one of plane, box, mesh");
    }
  }
  return scene;
}

}  // namespace quadgrasp::api
