#include "api/mesh_request.h"

#include "api/bad_request.h"
#include "api/base64.h"
#include "api/json_limits.h"
#include "core/common/errors.h"
#include "core/import/mesh_canonical.h"

namespace quadgrasp::api {
namespace {

// Rows from a packed array or, for a DOM built elsewhere, from nested arrays.
std::vector<Eigen::Vector3d> vertex_rows(const Json& j, const std::string& field) {
  if (auto packed = packed_vertices(j)) return std::move(*packed);
  if (!j.is_array()) bad(field + ": must be an array of [x, y, z] rows");
  std::vector<Eigen::Vector3d> rows;
  rows.reserve(j.size());
  for (size_t r = 0; r < j.size(); ++r) {
    const Json& row = j[r];
    if (!row.is_array() || row.size() != 3 || !row[0].is_number() || !row[1].is_number() ||
        !row[2].is_number())
      bad(field + "[" + std::to_string(r) + "]: must be an array of 3 numbers");
    rows.emplace_back(row[0].get<double>(), row[1].get<double>(), row[2].get<double>());
  }
  return rows;
}

std::vector<Face> face_rows(const Json& j, const std::string& field) {
  if (auto packed = packed_faces(j)) return std::move(*packed);
  if (!j.is_array()) bad(field + ": must be an array of [i, j, k] rows");
  std::vector<Face> rows;
  rows.reserve(j.size());
  for (size_t r = 0; r < j.size(); ++r) {
    const Json& row = j[r];
    Face f{};
    if (!row.is_array() || row.size() != 3)
      bad(field + "[" + std::to_string(r) + "]: must be an array of 3 vertex indices");
    for (int k = 0; k < 3; ++k) {
      if (!row[k].is_number_integer() || row[k].get<int64_t>() < 0 ||
          row[k].get<int64_t>() > INT32_MAX)
        bad(field + "[" + std::to_string(r) + "][" + std::to_string(k) +
            "]: must be an integer vertex index");
      f[k] = row[k].get<int32_t>();
    }
    rows.push_back(f);
  }
  return rows;
}

}  // namespace

MeshPayload parse_mesh_json(const Json& j, const std::string& field) {
  if (!j.is_object()) bad(field + ": must be an object {format, data} or {vertices, faces}");
  const bool file = j.contains("format") || j.contains("data");
  const bool arrays = j.contains("vertices") || j.contains("faces");
  if (file && arrays) bad(field + ": either {format, data} or {vertices, faces}, not both");
  for (const auto& [key, value] : j.items())
    if (key != "format" && key != "data" && key != "vertices" && key != "faces")
      bad(field + "." + key + ": unknown field (a mesh is {format, data} or {vertices, faces})");
  if (file) {
    if (!j.contains("format") || !j["format"].is_string())
      bad(field + ".format: required, one of stl, obj, ply, off, glb");
    if (!j.contains("data") || !j["data"].is_string())
      bad(field + ".data: required, the mesh file as base64");
    const std::string name = j["format"].get<std::string>();
    const auto format = parse_mesh_format(name);
    if (!format)
      throw InputError(InputErrorKind::unsupported_format,
                       field + ".format: '" + name + "' is not one of stl, obj, ply, off, glb");
    Base64Error error;
    auto bytes = decode_base64(j["data"].get_ref<const std::string&>(), &error);
    if (!bytes)
      bad(field + ".data: not strict base64 at character " + std::to_string(error.offset) + ": " +
          error.reason);
    return MeshFile{*format, std::move(*bytes)};
  }
  if (!arrays) bad(field + ": must be an object {format, data} or {vertices, faces}");
  if (!j.contains("vertices")) bad(field + ".vertices: required with faces");
  if (!j.contains("faces")) bad(field + ".faces: required with vertices");
  MeshArrays out;
  out.vertices = vertex_rows(j["vertices"], field + ".vertices");
  out.faces = face_rows(j["faces"], field + ".faces");
  return out;
}

ImportedMesh import_mesh_payload(const MeshPayload& payload, LengthUnit unit,
                                 const ImportOptions& options) {
  if (const auto* file = std::get_if<MeshFile>(&payload)) {
    ImportOptions o = options;
    o.format = file->format;
    o.unit = unit;
    return import_mesh(file->bytes, o);
  }
  const auto& arrays = std::get<MeshArrays>(payload);
  return canonical_mesh(arrays.vertices, arrays.faces, unit, options.limits);
}

}  // namespace quadgrasp::api
