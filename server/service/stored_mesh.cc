#include "server/service/stored_mesh.h"

#include <cmath>
#include <cstring>

#include "core/common/sha256.h"
#include "server/service/binary_form.h"

namespace quadgrasp::server {
namespace {

static_assert(sizeof(Eigen::Vector3d) == 24 && sizeof(Face) == 12, "copied as whole arrays");

constexpr std::string_view kMeshMagic = "QGMESH2\n";

using binary::put;
using binary::Reader;

// The header is outside what the id hashes: it carries a check of its own.
std::string mesh_header_check(std::string_view header) {
  return std::string(sha256_hex(header), 0, 16);
}

std::shared_ptr<ImportedMesh> refuse_mesh(std::string* why, std::string reason) {
  if (why) *why = std::move(reason);
  return nullptr;
}

}  // namespace

std::string encode_stored_mesh(const ImportedMesh& m) {
  std::string out;
  const auto& v = m.mesh.vertices;
  const auto& f = m.mesh.faces;
  out.reserve(kMeshMagic.size() + 1 + m.info.unit.size() + 32 + v.size() * 24 + f.size() * 12);
  out += kMeshMagic;
  put(out, uint8_t(m.info.unit.size()));
  out += m.info.unit.substr(0, 255);
  put(out, uint64_t(m.info.degenerate_faces_dropped));
  put(out, uint64_t(m.info.duplicate_faces_dropped));
  put(out, uint64_t(m.info.faces_reoriented));
  out += mesh_header_check(out);
  put(out, uint64_t(v.size()));
  put(out, uint64_t(f.size()));
  for (const Eigen::Vector3d& p : v)
    for (int k = 0; k < 3; ++k) put(out, p[k] == 0 ? 0.0 : p[k]);  // -0 as +0, as the hash
  for (const Face& face : f)
    for (int32_t i : face) put(out, i);
  return out;
}

std::shared_ptr<ImportedMesh> decode_stored_mesh(std::string_view value, const std::string& mesh_id,
                                                 const ImportLimits& limits, std::string* why) {
  Reader in(value);
  std::string_view magic, unit;
  uint8_t unit_size = 0;
  uint64_t dropped = 0, duplicates = 0, reoriented = 0, nv = 0, nf = 0;
  if (!in.get(magic, kMeshMagic.size()) || magic != kMeshMagic)
    return refuse_mesh(why, "not a stored mesh of this version");
  std::string_view check;
  if (!in.get(unit_size) || !in.get(unit, unit_size) || !in.get(dropped) || !in.get(duplicates) ||
      !in.get(reoriented) || !in.get(check, 16))
    return refuse_mesh(why, "cut short in its header");
  if (check != mesh_header_check(value.substr(0, value.size() - in.rest().size() - 16)))
    return refuse_mesh(why, "a header that fails its check");
  if (!parse_length_unit(unit)) return refuse_mesh(why, "an unknown unit");
  const std::string_view canonical = in.rest();  // what the id is the hash of
  if (!in.get(nv) || !in.get(nf)) return refuse_mesh(why, "cut short before its counts");
  if (nf == 0 || nf > limits.max_faces || nv > limits.max_vertices || nv < 3)
    return refuse_mesh(why, "counts beyond this server's limits");
  if (in.rest().size() != nv * 24 + nf * 12)
    return refuse_mesh(why, "the wrong length for its counts");
  if (sha256_hex(canonical) != mesh_id) return refuse_mesh(why, "does not hash to its mesh id");

  auto out = std::make_shared<ImportedMesh>();
  Mesh& mesh = out->mesh;
  mesh.vertices.resize(nv);
  mesh.faces.resize(nf);
  std::memcpy(static_cast<void*>(mesh.vertices.data()), in.rest().data(), nv * 24);
  std::memcpy(mesh.faces.data(), in.rest().data() + nv * 24, nf * 12);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const Eigen::Vector3d& p : mesh.vertices) {
    if (!p.allFinite()) return refuse_mesh(why, "a coordinate that is not finite");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  for (const Face& face : mesh.faces)
    for (int32_t i : face)
      if (i < 0 || uint64_t(i) >= nv) return refuse_mesh(why, "a face index out of range");
  out->info.mesh_id = mesh_id;
  out->info.unit = std::string(unit);
  out->info.degenerate_faces_dropped = dropped;
  out->info.duplicate_faces_dropped = duplicates;
  out->info.faces_reoriented = reoriented;
  out->info.bbox_min = lo;
  out->info.bbox_max = hi;
  return out;
}

}  // namespace quadgrasp::server
