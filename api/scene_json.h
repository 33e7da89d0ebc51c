// JSON of the scene: `obstacles` (a list in the world frame) and `object_pose` (X_WO),
// DESIGN §3, the one parser of both for the HTTP API and the command line
// (--obstacles, --object-pose):
//   {"type": "plane", "point": [3], "normal": [3]}
//   {"type": "box", "pose": {position, orientation}, "size": [3]}
//   {"type": "mesh", "mesh_id": "..."} or {"type": "mesh", "mesh": {...}} (inline, as
//   a request's mesh: format + base64 data, or vertices + faces; in metres, as every
//   other obstacle field)
// parse_scene() checks every field before any work starts; it imports nothing. A mesh
// obstacle stays a reference until resolve_scene(), the one place it becomes a mesh.
// Errors throw InputError (invalid_argument) naming the entry, e.g. "obstacles[2].size".
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "api/json_geometry.h"
#include "api/mesh_request.h"
#include "core/planning/scene.h"

namespace quadgrasp::api {

constexpr size_t kMaxObstacles = 64;

// A mesh obstacle as sent: exactly one of the two is set.
struct MeshObstacleRef {
  std::optional<std::string> mesh_id;  // 64 lowercase hex digits, a mesh the server holds
  std::optional<MeshPayload> mesh;     // inline, in metres
};
using ObstacleRequest = std::variant<ObstaclePlane, ObstacleBox, MeshObstacleRef>;

// A scene as a request gives it: planes and boxes final, meshes still references.
struct SceneRequest {
  std::optional<Eigen::Isometry3d> X_WO;  // absent: W = O
  std::vector<ObstacleRequest> obstacles;
};

// obstacles, object_pose: null or absent = none.
SceneRequest parse_scene(const Json& obstacles, const Json& object_pose);

// Where mesh obstacles come from. `find(mesh_id, index)` returns the held mesh or throws
// (the server: MeshNotFound; the command line, which holds none: InputError);
// `import(payload)` imports an inline mesh in metres (the server on its compute queue).
struct ObstacleMeshSource {
  std::function<std::shared_ptr<const ImportedMesh>(const std::string& mesh_id, size_t index)> find;
  std::function<std::shared_ptr<const ImportedMesh>(const MeshPayload& mesh)> import;
};

// The scene for the planner; each mesh obstacle keeps its whole ImportedMesh alive.
Scene resolve_scene(const SceneRequest& request, const ObstacleMeshSource& source);

}  // namespace quadgrasp::api
