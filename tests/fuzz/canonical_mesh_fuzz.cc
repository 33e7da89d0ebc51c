// canonical_mesh() on arbitrary triangles (any coordinates, NaN and infinities included,
// indices in and out of range): it refuses (InputError) or returns a mesh whose id is
// the hash of its canonical form and is canonical already: building the canonical form
// of the result again gives the same mesh, bit for bit.
//   bytes: [unit] [vertex count] then float32 x y z per vertex, then uint16 triples
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/common/errors.h"
#include "core/import/mesh_canonical.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace quadgrasp;
  if (size < 2) return 0;
  const LengthUnit units[] = {LengthUnit::m, LengthUnit::cm, LengthUnit::mm, LengthUnit::in};
  const LengthUnit unit = units[data[0] % 4];
  const size_t nv = data[1];
  size_t at = 2;
  std::vector<Eigen::Vector3d> vertices;
  for (size_t i = 0; i < nv && at + 12 <= size; ++i, at += 12) {
    float xyz[3];
    std::memcpy(xyz, data + at, 12);
    vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
  }
  std::vector<Face> faces;
  for (; at + 6 <= size; at += 6) {
    uint16_t f[3];
    std::memcpy(f, data + at, 6);
    faces.push_back({int32_t(f[0]) - 2, int32_t(f[1]), int32_t(f[2])});  // -2, -1: out of range
  }
  ImportLimits limits;
  limits.max_faces = limits.max_vertices = 20'000;
  ImportedMesh m;
  try {
    m = canonical_mesh(vertices, faces, unit, limits);
  } catch (const InputError&) {
    return 0;
  }
  auto broken = [](const char* what) {
    std::fprintf(stderr, "canonical_mesh_fuzz: %s\n", what);
    std::abort();
  };
  if (mesh_hash(m.mesh) != m.info.mesh_id) broken("the id is not the hash of the mesh");
  ImportedMesh again;
  try {
    again = canonical_mesh(m.mesh.vertices, m.mesh.faces, LengthUnit::m, limits);
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    broken("a canonical mesh was refused");
  }
  // The canonical form of a canonical mesh is itself.
  if (again.mesh.vertices != m.mesh.vertices) broken("canonical again: other vertices");
  if (again.mesh.faces != m.mesh.faces) {
    for (const auto* mesh : {&m, &again}) {
      for (const Face& f : mesh->mesh.faces) std::fprintf(stderr, "(%d %d %d) ", f[0], f[1], f[2]);
      std::fprintf(stderr, " reoriented %zu\n", mesh->info.faces_reoriented);
    }
    broken("canonical again: other faces");
  }
  if (again.info.mesh_id != m.info.mesh_id) broken("canonical again: another id");
  return 0;
}
