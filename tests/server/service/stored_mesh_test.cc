// server/service/stored_mesh.h: a mesh comes back from its stored form exactly, and any
// value that is not exactly what was stored for that id is refused (never trusted).
#include "server/service/stored_mesh.h"

#include <gtest/gtest.h>

#include "core/import/mesh_canonical.h"
#include "core/shapes/mesh_generators.h"

namespace quadgrasp::server {
namespace {

ImportedMesh canonical_box(double size_m, LengthUnit unit = LengthUnit::mm) {
  const Mesh box = make_box(Eigen::Vector3d::Constant(size_m / metres_per_unit(unit)));
  return canonical_mesh(box.vertices, box.faces, unit, ImportLimits{});
}

TEST(StoredMesh, ComesBackBitForBitWithItsInfo) {
  ImportedMesh m = canonical_box(0.05);
  m.info.duplicate_faces_dropped = 12;  // as from a double-sided file
  const std::string value = encode_stored_mesh(m);
  std::string why;
  const auto back = decode_stored_mesh(value, m.info.mesh_id, ImportLimits{}, &why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->mesh.vertices, m.mesh.vertices);
  EXPECT_EQ(back->mesh.faces, m.mesh.faces);
  EXPECT_EQ(back->info.mesh_id, m.info.mesh_id);
  EXPECT_EQ(back->info.unit, "mm");
  EXPECT_EQ(back->info.degenerate_faces_dropped, m.info.degenerate_faces_dropped);
  EXPECT_EQ(back->info.duplicate_faces_dropped, 12u);
  EXPECT_EQ(back->info.faces_reoriented, m.info.faces_reoriented);
  EXPECT_EQ(back->info.bbox_min, m.info.bbox_min);
  EXPECT_EQ(back->info.bbox_max, m.info.bbox_max);
  EXPECT_EQ(mesh_hash(back->mesh), m.info.mesh_id);
}

TEST(StoredMesh, IsAboutTwentyFourBytesAFace) {
  const Mesh sphere = make_sphere(0.04);
  const ImportedMesh m = canonical_mesh(sphere.vertices, sphere.faces, LengthUnit::m, {});
  const double per_face = double(encode_stored_mesh(m).size()) / double(m.mesh.faces.size());
  EXPECT_GT(per_face, 23.9);
  EXPECT_LT(per_face, 24.1);
}

TEST(StoredMesh, RefusesEveryTruncation) {
  const ImportedMesh m = canonical_box(0.05);
  const std::string value = encode_stored_mesh(m);
  for (size_t n = 0; n < value.size(); ++n)
    EXPECT_FALSE(decode_stored_mesh(value.substr(0, n), m.info.mesh_id, {}, nullptr)) << n;
  EXPECT_FALSE(decode_stored_mesh(value + "x", m.info.mesh_id, {}, nullptr));
}

TEST(StoredMesh, RefusesEveryFlippedByte) {
  const ImportedMesh m = canonical_box(0.05);
  const std::string value = encode_stored_mesh(m);
  for (size_t i = 0; i < value.size(); ++i) {
    std::string bad = value;
    bad[i] = char(bad[i] ^ 0x20);
    std::string why;
    EXPECT_FALSE(decode_stored_mesh(bad, m.info.mesh_id, {}, &why)) << "byte " << i;
  }
}

TEST(StoredMesh, RefusesAnotherMeshsValueUnderThisId) {
  const ImportedMesh a = canonical_box(0.05), b = canonical_box(0.06);
  std::string why;
  EXPECT_FALSE(decode_stored_mesh(encode_stored_mesh(b), a.info.mesh_id, {}, &why));
  EXPECT_EQ(why, "does not hash to its mesh id");
}

TEST(StoredMesh, RefusesAMeshBeyondThisServersLimits) {
  const ImportedMesh m = canonical_box(0.05);
  ImportLimits small;
  small.max_faces = m.mesh.faces.size() - 1;
  std::string why;
  EXPECT_FALSE(decode_stored_mesh(encode_stored_mesh(m), m.info.mesh_id, small, &why));
  EXPECT_EQ(why, "counts beyond this server's limits");
}

TEST(StoredMesh, RefusesGarbageAndOtherVersions) {
  const ImportedMesh m = canonical_box(0.05);
  std::string value = encode_stored_mesh(m);
  std::string why;
  EXPECT_FALSE(decode_stored_mesh("", m.info.mesh_id, {}, &why));
  EXPECT_FALSE(decode_stored_mesh("hello", m.info.mesh_id, {}, &why));
  for (char version : {'1', '3'}) {  // "QGMESH1\n" (without the repeated faces), a later one
    value[6] = version;
    EXPECT_FALSE(decode_stored_mesh(value, m.info.mesh_id, {}, &why)) << version;
    EXPECT_EQ(why, "not a stored mesh of this version");
  }
}

}  // namespace
}  // namespace quadgrasp::server
