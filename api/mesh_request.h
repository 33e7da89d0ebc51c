// A mesh as a request carries it (DESIGN §2, §3): a JSON object that is either
//   {"format": "stl" | "obj" | "ply" | "off" | "glb", "data": "<strict base64 of the file>"}
// or
//   {"vertices": [[x, y, z], ...], "faces": [[i, j, k], ...]}   (counter-clockwise, 0-based)
// and nothing else. The same form serves a request's `mesh` and the inline mesh of an
// obstacle. Errors throw InputError naming the field (`mesh.data: ...`): invalid_argument
// for the shape of the JSON, unsupported_format for an unknown format; what the bytes or
// arrays hold is judged by import_mesh_payload().
#pragma once

#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "api/json_geometry.h"
#include "core/common/mesh.h"
#include "core/import/mesh_import.h"

namespace quadgrasp::api {

struct MeshFile {
  MeshFormat format = MeshFormat::stl;
  std::string bytes;  // decoded
};
struct MeshArrays {
  std::vector<Eigen::Vector3d> vertices;  // in the request's unit
  std::vector<Face> faces;
};
using MeshPayload = std::variant<MeshFile, MeshArrays>;

// `j` as parsed by parse_request_json() (vertices / faces packed) or any other DOM.
MeshPayload parse_mesh_json(const Json& j, const std::string& field);

// Import (a file, through the isolated importer) or canonicalise (arrays): a welded
// mesh in metres with its id. Throws InputError with the importer's message.
ImportedMesh import_mesh_payload(const MeshPayload& payload, LengthUnit unit,
                                 const ImportOptions& options);

}  // namespace quadgrasp::api
