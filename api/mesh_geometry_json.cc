#include "api/mesh_geometry_json.h"

#include <cstdint>
#include <cstring>
#include <string>

#include "api/base64.h"

namespace quadgrasp::api {
namespace {

// Appends v's 4 bytes, least significant first.
template <class T>
void put_le(std::string& out, T v) {
  static_assert(sizeof(T) == 4);
  uint32_t bits;
  std::memcpy(&bits, &v, 4);
  for (int i = 0; i < 4; ++i) out.push_back(char((bits >> (8 * i)) & 0xffu));
}

}  // namespace

Json mesh_geometry_json(const Mesh& mesh) {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  if (!mesh.vertices.empty()) {
    lo = hi = mesh.vertices[0];
    for (const Eigen::Vector3d& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d origin = (lo + hi) / 2;
  std::string positions, triangles;
  positions.reserve(12 * mesh.vertices.size());
  triangles.reserve(12 * mesh.faces.size());
  for (const Eigen::Vector3d& v : mesh.vertices)
    for (int i = 0; i < 3; ++i) put_le(positions, float(v[i] - origin[i]));
  for (const Face& f : mesh.faces)
    for (int i = 0; i < 3; ++i) put_le(triangles, uint32_t(f[i]));
  return {{"encoding", "base64-le"},
          {"origin", to_json(origin)},
          {"positions", encode_base64(positions)},
          {"triangles", encode_base64(triangles)},
          {"vertex_count", mesh.vertices.size()},
          {"triangle_count", mesh.faces.size()}};
}

}  // namespace quadgrasp::api
