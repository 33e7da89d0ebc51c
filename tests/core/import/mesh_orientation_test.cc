// The canonical form turns every closed component outward (mesh_canonical.h): an
// inside-out mesh is the same geometry, so it gets the same id and the same grasps;
// faces wound against their neighbours are turned; open components are left alone.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <bit>
#include <filesystem>

#include "core/import/mesh_canonical.h"
#include "core/import/mesh_import.h"
#include "core/planning/planner.h"
#include "core/shapes/mesh_generators.h"
#include "tests/support/test_meshes.h"

namespace quadgrasp {
namespace {

double signed_volume(const Mesh& m) {
  double v = 0;
  for (const Face& f : m.faces)
    v += m.vertices[f[0]].dot(m.vertices[f[1]].cross(m.vertices[f[2]])) / 6;
  return v;
}

ImportedMesh canonical(const Mesh& m) {
  return canonical_mesh(m.vertices, m.faces, LengthUnit::m, ImportLimits{});
}

Mesh reversed(Mesh m, size_t every = 1) {
  for (size_t f = 0; f < m.faces.size(); f += every) std::swap(m.faces[f][1], m.faces[f][2]);
  return m;
}

Mesh joined(const Mesh& a, const Mesh& b) {
  Mesh m = a;
  const auto offset = static_cast<int32_t>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (Face f : b.faces) m.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  return m;
}

Mesh shifted(const Mesh& m, const Eigen::Vector3d& d) {
  return transformed(m, Eigen::Isometry3d(Eigen::Translation3d(d)));
}

TEST(MeshOrientation, AnInsideOutMeshGetsTheIdOfTheOutwardOne) {
  const Mesh bottle = make_pet_bottle();
  const ImportedMesh out = canonical(bottle), in = canonical(reversed(bottle));
  EXPECT_EQ(out.info.faces_reoriented, 0u);
  EXPECT_EQ(in.info.faces_reoriented, bottle.faces.size());
  EXPECT_EQ(in.info.mesh_id, out.info.mesh_id);
  EXPECT_EQ(in.mesh.faces, out.mesh.faces);
  EXPECT_GT(signed_volume(in.mesh), 0);
}

TEST(MeshOrientation, FacesWoundAgainstTheirNeighboursAreTurned) {
  const Mesh sphere = make_sphere(0.04);
  const Mesh mixed = reversed(sphere, 7);  // every 7th face turned
  const ImportedMesh a = canonical(sphere), b = canonical(mixed);
  EXPECT_EQ(b.info.faces_reoriented, (sphere.faces.size() + 6) / 7);
  EXPECT_EQ(b.info.mesh_id, a.info.mesh_id);
  // The same, inside out: the majority is wrong, the minority right.
  const ImportedMesh c = canonical(reversed(mixed));
  EXPECT_EQ(c.info.faces_reoriented, sphere.faces.size() - (sphere.faces.size() + 6) / 7);
  EXPECT_EQ(c.info.mesh_id, a.info.mesh_id);
}

TEST(MeshOrientation, EachClosedComponentIsTurnedOnItsOwn) {
  const Mesh a = make_sphere(0.03), b = shifted(make_box({0.04, 0.05, 0.06}), {0.1, 0, 0});
  const ImportedMesh good = canonical(joined(a, b)), half = canonical(joined(a, reversed(b)));
  EXPECT_EQ(half.info.faces_reoriented, b.faces.size());
  EXPECT_EQ(half.info.mesh_id, good.info.mesh_id);
  const ImportedMesh both = canonical(joined(reversed(a), reversed(b)));
  EXPECT_EQ(both.info.faces_reoriented, a.faces.size() + b.faces.size());
  EXPECT_EQ(both.info.mesh_id, good.info.mesh_id);
}

TEST(MeshOrientation, OpenComponentsKeepTheWindingTheyCameWith) {
  // A box without its top: there is no inside to face away from.
  Mesh open = make_box({0.04, 0.05, 0.06}, 0.2);
  std::erase_if(open.faces, [&](const Face& f) {
    return open.vertices[f[0]].z() > 0.029 && open.vertices[f[1]].z() > 0.029 &&
           open.vertices[f[2]].z() > 0.029;
  });
  const ImportedMesh as_is = canonical(open), turned = canonical(reversed(open));
  EXPECT_EQ(as_is.info.faces_reoriented, 0u);
  EXPECT_EQ(turned.info.faces_reoriented, 0u);
  EXPECT_NE(turned.info.mesh_id, as_is.info.mesh_id);
  EXPECT_LT(signed_volume(turned.mesh) * signed_volume(as_is.mesh), 0);
  // Beside an outward sphere it stays as it came, either way round.
  const Mesh sphere = shifted(make_sphere(0.02), {0.1, 0, 0});
  EXPECT_EQ(canonical(joined(open, sphere)).info.faces_reoriented, 0u);
  EXPECT_EQ(canonical(joined(reversed(open), sphere)).info.faces_reoriented, 0u);
}

// A file written inside out is inside out as a whole: when the closed components had
// to be turned, the open ones (a figure's eyelids, a logo's decal) are turned with them,
// so a mesh and its reversed copy are still one mesh.
TEST(MeshOrientation, OpenComponentsFollowTheClosedOnesOfAnInsideOutFile) {
  Mesh open = shifted(make_box({0.04, 0.05, 0.06}, 0.2), {0, 0, 0.2});
  std::erase_if(open.faces, [&](const Face& f) {
    return open.vertices[f[0]].z() > 0.229 && open.vertices[f[1]].z() > 0.229 &&
           open.vertices[f[2]].z() > 0.229;
  });
  const Mesh sphere = make_sphere(0.04);
  const Mesh mesh = joined(sphere, open);
  const ImportedMesh good = canonical(mesh), turned = canonical(reversed(mesh));
  EXPECT_EQ(good.info.faces_reoriented, 0u);
  EXPECT_EQ(turned.info.faces_reoriented, mesh.faces.size());
  EXPECT_EQ(turned.info.mesh_id, good.info.mesh_id);
}

TEST(MeshOrientation, ASheetWeldedToItsOwnBackIsLeftAlone) {
  // A square written on both sides, each side cut along its other diagonal, the sides
  // facing away from each other: closed, no volume, no face on another's corners (a
  // triangle and its reversed copy are one sheet: mesh_repeats_test.cc).
  Mesh m;
  m.vertices = {{0, 0, 0}, {0.05, 0, 0}, {0.05, 0.05, 0}, {0, 0.05, 0}};
  m.faces = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}};
  const ImportedMesh c = canonical(m);
  EXPECT_EQ(c.info.faces_reoriented, 0u);
  EXPECT_EQ(c.info.duplicate_faces_dropped, 0u);
  EXPECT_EQ(c.mesh.faces.size(), 4u);
}

// What a planner makes of a mesh, reduced to what a client sees.
struct PlanSummary {
  std::string mesh_id;
  std::vector<Grasp> grasps;
};

PlanSummary import_and_plan(const std::string& bytes, MeshFormat format, LengthUnit unit) {
  ImportOptions o;
  o.format = format;
  o.unit = unit;
  ImportedMesh m = import_mesh(bytes, o);
  const Segmentation s = segment(m.mesh, SegmentationOptions{});
  const PlanningContext context = make_planning_context(m.mesh, s);
  ThreadPool pool(2);
  return {m.info.mesh_id, plan(context, PlanOptions{}, &pool).grasps};
}

void expect_same_grasps(const PlanSummary& a, const PlanSummary& b) {
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_TRUE(a.grasps[i].X_OG.isApprox(b.grasps[i].X_OG, 1e-12)) << "grasp " << i;
    EXPECT_EQ(a.grasps[i].width_m, b.grasps[i].width_m) << "grasp " << i;
    // Bitwise: the same mesh must give the same numbers, a NaN included (Wuson in cm
    // has a grasp with a NaN index; that is the contact model's business, not this test's).
    EXPECT_EQ(std::bit_cast<uint64_t>(a.grasps[i].stability_index),
              std::bit_cast<uint64_t>(b.grasps[i].stability_index))
        << "grasp " << i << ": " << a.grasps[i].stability_index << " vs "
        << b.grasps[i].stability_index;
  }
}

TEST(MeshOrientation, TheShippedBottleInsideOutGetsItsIdAndGrasps) {
  const std::string path = testing::source_dir() + "/clients/meshes/pet_bottle.stl";
  const std::string bytes = testing::read_file(path);
  ImportOptions o;
  o.format = MeshFormat::stl;
  const ImportedMesh m = import_mesh(bytes, o);
  // The same float32 corners, every face reversed.
  const std::string inside_out = to_binary_stl(reversed(m.mesh));
  const PlanSummary original = import_and_plan(bytes, MeshFormat::stl, LengthUnit::m);
  const PlanSummary turned = import_and_plan(inside_out, MeshFormat::stl, LengthUnit::m);
  ASSERT_FALSE(original.grasps.empty());
  EXPECT_EQ(turned.mesh_id, original.mesh_id);
  expect_same_grasps(turned, original);
}

// Debian's assimp models: OFF/Wuson.off is STL/Wuson.stl inside out.
TEST(MeshOrientation, WusonOffAndStlAreOneMeshWithTheSameGrasps) {
  // Whole paths: GCC 12 warns falsely (-Warray-bounds) on the temporary
  // std::filesystem::path that exists(a_dir + a_name) makes.
  const std::string off_path = "/usr/share/assimp/models/OFF/Wuson.off",
                    stl_path = "/usr/share/assimp/models/STL/Wuson.stl";
  if (!std::filesystem::exists(std::filesystem::path(off_path)) ||
      !std::filesystem::exists(std::filesystem::path(stl_path)))
    GTEST_SKIP() << "no Wuson in /usr/share/assimp/models";
  ImportOptions o;
  o.format = MeshFormat::off;
  const ImportedMesh off_mesh = import_mesh(testing::read_file(off_path), o);
  EXPECT_GT(off_mesh.info.faces_reoriented, 0u);
  EXPECT_GT(signed_volume(off_mesh.mesh), 0);
  for (LengthUnit unit : {LengthUnit::cm, LengthUnit::m}) {
    const PlanSummary off = import_and_plan(testing::read_file(off_path), MeshFormat::off, unit);
    const PlanSummary stl = import_and_plan(testing::read_file(stl_path), MeshFormat::stl, unit);
    EXPECT_EQ(off.mesh_id, stl.mesh_id);
    expect_same_grasps(off, stl);
  }
}

}  // namespace
}  // namespace quadgrasp
