// Candidates judged by what a cluster is (its area and extent), not by how finely it
// is triangulated: a CAD box of 12 triangles gets the plane-pair grasps of the same box
// subdivided, and the cubes among Debian's assimp test models get grasps.
#include <gtest/gtest.h>
#include <numbers>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "core/grasp/candidates.h"
#include "core/import/mesh_import.h"
#include "core/planning/planner.h"
#include "core/shapes/mesh_generators.h"
#include "tests/support/test_meshes.h"

namespace quadgrasp {
namespace {

struct Planned {
  Mesh mesh;
  Segmentation segmentation;
  PlanningContext context;
  PlanResult result;
};

std::unique_ptr<Planned> plan_on(Mesh mesh, size_t max_grasps = 100) {
  auto p = std::make_unique<Planned>();
  p->mesh = std::move(mesh);
  p->segmentation = segment(p->mesh, SegmentationOptions{});
  p->context = make_planning_context(p->mesh, p->segmentation);
  PlanOptions options;
  options.max_grasps = max_grasps;
  ThreadPool pool(2);
  p->result = plan(p->context, options, &pool);
  return p;
}

// The object-frame axis (0, 1, 2) a grasp closes along; -1 if along none.
int closing_axis(const Grasp& g) {
  const Eigen::Vector3d x = g.X_OG.linear().col(0);
  for (int a = 0; a < 3; ++a)
    if (std::abs(x[a]) > std::cos(2.0 * std::numbers::pi / 180)) return a;
  return -1;
}

// The 12-triangle box: make_box with one cell per face.
Mesh cad_box(const Eigen::Vector3d& size_m) {
  Mesh m = make_box(size_m, 1e-6);
  EXPECT_EQ(m.faces.size(), 12u);
  return m;
}

TEST(CandidatesByArea, ClustersOfTwoBigTrianglesAreBigEnoughButThinStripsAreNot) {
  GripperParams g;
  Cluster c;
  c.form.type = QuadricType::plane;
  c.faces = {0, 1};  // one face of a CAD box: two triangles
  c.area_m2 = 0.05 * 0.08;
  c.form.extent_min = Eigen::Vector3d(-0.025, -0.04, 0);
  c.form.extent_max = Eigen::Vector3d(0.025, 0.04, 0);
  EXPECT_TRUE(cluster_can_hold_a_pad(c, g));
  // A chamfer strip of the same area, 3 mm wide: a pad cannot press on it.
  c.form.extent_min = Eigen::Vector3d(-0.0015, -0.667, 0);
  c.form.extent_max = Eigen::Vector3d(0.0015, 0.667, 0);
  EXPECT_FALSE(cluster_can_hold_a_pad(c, g));
  // Wide enough but too small in area: a 5 mm square of a thousand faces.
  c.faces.assign(1000, 0);
  c.area_m2 = 0.005 * 0.005;
  c.form.extent_min = Eigen::Vector3d(-0.0025, -0.0025, 0);
  c.form.extent_max = Eigen::Vector3d(0.0025, 0.0025, 0);
  EXPECT_FALSE(cluster_can_hold_a_pad(c, g));
}

// 5 x 5 x 8 cm: across the 50 mm sides the box fits the 85 mm stroke; along the 80 mm
// height it fits too (the fingers stand open at the full 85 mm on the approach).
TEST(CandidatesByArea, TwelveTriangleBoxGetsThePlanePairGraspsOfASubdividedOne) {
  const Eigen::Vector3d size(0.05, 0.05, 0.08);
  auto coarse = plan_on(cad_box(size));
  auto fine = plan_on(make_box(size, 0.1));
  ASSERT_GT(fine->mesh.faces.size(), 12u);
  std::map<int, int> coarse_by_axis, fine_by_axis;
  for (auto* p : {coarse.get(), fine.get()}) {
    SCOPED_TRACE(p->mesh.faces.size());
    ASSERT_FALSE(p->result.grasps.empty()) << "candidates " << p->result.stats.candidates;
    for (const Grasp& g : p->result.grasps) {
      ASSERT_TRUE(g.source);
      EXPECT_EQ(g.source->type, GraspSourceType::plane_pair);
      const int a = closing_axis(g);
      ASSERT_GE(a, 0);
      EXPECT_NEAR(g.width_m, size[a], 0.001);
      ++(p == coarse.get() ? coarse_by_axis : fine_by_axis)[a];
    }
  }
  // Both closing directions across the 50 mm sides, on both meshes.
  EXPECT_GT(coarse_by_axis[0], 0);
  EXPECT_GT(coarse_by_axis[1], 0);
  EXPECT_EQ(coarse_by_axis.size(), fine_by_axis.size());
  for (const auto& [axis, n] : fine_by_axis) EXPECT_GT(coarse_by_axis[axis], 0) << "axis " << axis;
  // Flat pads on flat faces: the same uniform pressure, the same index.
  EXPECT_NEAR(coarse->result.grasps.front().stability_index,
              fine->result.grasps.front().stability_index,
              0.02 * fine->result.grasps.front().stability_index);
}

// A box wider than the stroke on every side gets nothing, for the right reason.
TEST(CandidatesByArea, TwelveTriangleBoxTooWideForTheStrokeGetsNothing) {
  auto p = plan_on(cad_box({0.09, 0.10, 0.12}));
  EXPECT_TRUE(p->result.grasps.empty());
}

// Debian's assimp test models: unit cubes (1 x 1 x 1 in the file's unit). Read in
// inches they are 25.4 mm cubes; in centimetres, a 10 mm face is smaller than a
// 22 mm pad's quarter-square rule, so nothing.
TEST(CandidatesByArea, AssimpCubesGetGraspsAcrossTheirSides) {
  const std::string dir = "/usr/share/assimp/models/";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no " << dir;
  int files = 0;
  for (const char* name :
       {"OBJ/cube_usemtl.obj", "OFF/Cube.off", "PLY/cube.ply", "PLY/cube_binary.ply",
        "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"}) {
    const std::string path = dir + name;
    if (!std::filesystem::exists(path)) continue;
    SCOPED_TRACE(name);
    ++files;
    ImportOptions o;
    o.format = *mesh_format_from_filename(path);
    o.unit = LengthUnit::in;
    ImportedMesh m = import_mesh(testing::read_file(path), o);
    const Eigen::Vector3d size = m.info.bbox_max - m.info.bbox_min;
    auto p = plan_on(std::move(m.mesh));
    ASSERT_FALSE(p->result.grasps.empty()) << "candidates " << p->result.stats.candidates;
    for (const Grasp& g : p->result.grasps) {
      const int a = closing_axis(g);
      ASSERT_GE(a, 0);
      EXPECT_NEAR(g.width_m, size[a], 0.001);
    }
  }
  if (files == 0) GTEST_SKIP() << "no cube among the assimp models";
}

}  // namespace
}  // namespace quadgrasp
