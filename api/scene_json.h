// JSON of the scene: `obstacles` (a list in the world frame) and `object_pose` (X_WO),
// DESIGN §3:
//   {"type": "plane", "point": [3], "normal": [3]}
//   {"type": "box", "pose": {position, orientation}, "size": [3]}
//   {"type": "mesh", "mesh_id": "..."} or {"type": "mesh", "mesh": {...}} (inline, as
//   a request's mesh: format + base64 data, or vertices + faces)
// Errors throw InputError (invalid_argument) naming the entry, e.g. "obstacles[2].size".
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "api/json_geometry.h"
#include "core/planning/scene.h"

namespace quadgrasp::api {

constexpr size_t kMaxObstacles = 64;

// Resolves a mesh obstacle (by id or inline) to a mesh in its own frame; throws
// InputError when it cannot (an unknown id: the server says to send the mesh).
using ObstacleMeshResolver = std::function<std::shared_ptr<const Mesh>(const Json& obstacle, size_t index)>;

// obstacles: null or absent = none. A mesh obstacle needs a resolver (the command line
// reads inline meshes only; the server also looks ids up in its cache).
Scene parse_scene(const Json& obstacles, const Json& object_pose, const ObstacleMeshResolver& resolve_mesh);

}  // namespace quadgrasp::api
