// Format and unit names, and import_mesh(): see mesh_import.h.
//
// import_mesh() = byte limit -> precheck_mesh_bytes() (in process, cheap) ->
// run_import_worker() (assimp in a limited child process) -> AssimpNumberFix (text
// formats: assimp's rounding undone) -> canonical_mesh().
#include "core/import/mesh_import.h"

#include <chrono>
#include <string>

#include "core/common/errors.h"
#include "core/import/assimp_number_fix.h"
#include "core/import/import_worker_client.h"
#include "core/import/mesh_canonical.h"
#include "core/import/prechecks/import_prechecks.h"

namespace quadgrasp {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c + 32 : c);
  return out;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

std::optional<MeshFormat> parse_mesh_format(std::string_view name) {
  const std::string n = lower(name);
  if (n == "stl") return MeshFormat::stl;
  if (n == "obj") return MeshFormat::obj;
  if (n == "ply") return MeshFormat::ply;
  if (n == "off") return MeshFormat::off;
  if (n == "glb" || n == "gltf") return MeshFormat::glb;
  return std::nullopt;
}

std::optional<MeshFormat> mesh_format_from_filename(std::string_view filename) {
  const size_t slash = filename.find_last_of('/');
  if (slash != std::string_view::npos) filename.remove_prefix(slash + 1);
  const size_t dot = filename.rfind('.');
  if (dot == std::string_view::npos || dot == 0) return std::nullopt;
  return parse_mesh_format(filename.substr(dot + 1));
}

std::string_view to_string(MeshFormat format) {
  switch (format) {
    case MeshFormat::stl:
      return "stl";
    case MeshFormat::obj:
      return "obj";
    case MeshFormat::ply:
      return "ply";
    case MeshFormat::off:
      return "off";
    case MeshFormat::glb:
      return "glb";
  }
  return "?";
}

std::optional<LengthUnit> parse_length_unit(std::string_view name) {
  const std::string n = lower(name);
  if (n == "m") return LengthUnit::m;
  if (n == "cm") return LengthUnit::cm;
  if (n == "mm") return LengthUnit::mm;
  if (n == "in") return LengthUnit::in;
  return std::nullopt;
}

std::string_view to_string(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::m:
      return "m";
    case LengthUnit::cm:
      return "cm";
    case LengthUnit::mm:
      return "mm";
    case LengthUnit::in:
      return "in";
  }
  return "?";
}

double metres_per_unit(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::m:
      return 1.0;
    case LengthUnit::cm:
      return 0.01;
    case LengthUnit::mm:
      return 0.001;
    case LengthUnit::in:
      return 0.0254;  // exact, by the 1959 international yard
  }
  return 1.0;
}

ImportedMesh import_mesh(std::string_view bytes, const ImportOptions& options) {
  return import_mesh(bytes, options, nullptr);
}

ImportedMesh import_mesh(std::string_view bytes, const ImportOptions& options, ImportStats* stats) {
  ImportStats ignored;
  ImportStats& st = stats ? *stats : ignored;
  const ImportLimits& limits = options.limits;
  if (bytes.size() > limits.max_input_bytes)
    throw InputError(InputErrorKind::too_large,
                     "the mesh file has " + std::to_string(bytes.size()) + " bytes; the limit is " +
                         std::to_string(limits.max_input_bytes));

  auto t = std::chrono::steady_clock::now();
  AssimpNumberFix fix;
  if (options.prechecks) precheck_mesh_bytes(bytes, options.format, limits, &fix);
  st.precheck_seconds = seconds_since(t);

  std::vector<Eigen::Vector3d> corners =
      run_import_worker(bytes, options.format, limits, find_import_worker(options.worker_path),
                        options.worker_pool, &st);

  t = std::chrono::steady_clock::now();
  fix.apply(corners);
  // The worker sends a triangle soup; canonical_mesh() welds it.
  std::vector<Face> faces(corners.size() / 3);
  for (size_t f = 0; f < faces.size(); ++f) {
    const auto i = static_cast<int32_t>(3 * f);
    faces[f] = {i, i + 1, i + 2};
  }
  ImportedMesh mesh = canonical_mesh(corners, faces, options.unit, limits);
  st.canonical_seconds = seconds_since(t);
  return mesh;
}

}  // namespace quadgrasp
