// Faces on the corners of another (mesh_canonical.h): a face written twice is kept once;
// a double-sided mesh (every face also there reversed, as exporters write them) is the
// one-sided mesh, with its id and its grasps; two solids that share a face keep both.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/import/mesh_canonical.h"
#include "core/planning/planner.h"
#include "core/shapes/mesh_generators.h"
#include "tests/support/test_meshes.h"

namespace quadgrasp {
namespace {

ImportedMesh canonicalised(const Mesh& m) {
  return canonical_mesh(m.vertices, m.faces, LengthUnit::m, ImportLimits{});
}

// Every face also written the other way round, the copies after the originals.
Mesh double_sided(Mesh m) {
  const size_t n = m.faces.size();
  for (size_t f = 0; f < n; ++f) m.faces.push_back({m.faces[f][0], m.faces[f][2], m.faces[f][1]});
  return m;
}

TEST(MeshRepeats, AFaceWrittenTwiceIsKeptOnce) {
  const Mesh box = make_box({0.04, 0.05, 0.06});
  Mesh twice = box;
  twice.faces.push_back(box.faces[3]);
  const Face& f = box.faces[5];
  twice.faces.push_back({f[1], f[2], f[0]});  // the same face from another corner
  const ImportedMesh a = canonicalised(box), b = canonicalised(twice);
  EXPECT_EQ(a.info.duplicate_faces_dropped, 0u);
  EXPECT_EQ(b.info.duplicate_faces_dropped, 2u);
  EXPECT_EQ(b.info.faces_reoriented, 0u);
  EXPECT_EQ(b.info.mesh_id, a.info.mesh_id);
  EXPECT_EQ(b.mesh.faces, a.mesh.faces);
}

TEST(MeshRepeats, ADoubleSidedMeshIsTheOneSidedOneInAnyFaceOrder) {
  const Mesh bottle = make_pet_bottle();
  const ImportedMesh one = canonicalised(bottle);
  Mesh both = double_sided(bottle);
  const ImportedMesh two = canonicalised(both);
  EXPECT_EQ(two.info.duplicate_faces_dropped, bottle.faces.size());
  EXPECT_EQ(two.info.mesh_id, one.info.mesh_id);
  EXPECT_EQ(two.mesh.faces, one.mesh.faces);
  std::mt19937 rng(20261224);
  std::shuffle(both.faces.begin(), both.faces.end(), rng);
  EXPECT_EQ(canonicalised(both).info.mesh_id, one.info.mesh_id);
}

// Side by side, two boxes share a face: each writes it, wound its own way. Two faces of
// 24 are not a double-sided mesh; both are kept, as before.
TEST(MeshRepeats, TwoBoxesThatShareAFaceKeepBothOfIt) {
  Mesh boxes;
  boxes.vertices = {{0, 0, 0},    {0.03, 0, 0},    {0.03, 0.03, 0},    {0, 0.03, 0},
                    {0, 0, 0.03}, {0.03, 0, 0.03}, {0.03, 0.03, 0.03}, {0, 0.03, 0.03},
                    {0.06, 0, 0}, {0.06, 0.03, 0}, {0.06, 0, 0.03},    {0.06, 0.03, 0.03}};
  auto box = [&](int32_t x0a, int32_t x0b, int32_t x0c, int32_t x0d, int32_t x1a, int32_t x1b,
                 int32_t x1c, int32_t x1d) {
    // Corners: x0 face (y0z0, y1z0, y1z1, y0z1), x1 face likewise; outward windings.
    const int32_t a = x0a, b = x0b, c = x0c, d = x0d, e = x1a, f = x1b, g = x1c, h = x1d;
    for (const Face& t : std::vector<Face>{{a, d, c},
                                           {a, c, b},
                                           {e, f, g},
                                           {e, g, h},
                                           {a, e, h},
                                           {a, h, d},
                                           {b, c, g},
                                           {b, g, f},
                                           {a, b, f},
                                           {a, f, e},
                                           {d, h, g},
                                           {d, g, c}})
      boxes.faces.push_back(t);
  };
  box(0, 3, 7, 4, 1, 2, 6, 5);    // x ∈ [0, 30 mm]
  box(1, 2, 6, 5, 8, 9, 11, 10);  // x ∈ [30, 60 mm]: its x0 face is the first's x1 face
  const ImportedMesh m = canonicalised(boxes);
  EXPECT_EQ(m.info.duplicate_faces_dropped, 0u);
  EXPECT_EQ(m.mesh.faces.size(), 24u);
}

TEST(MeshRepeats, ADoubleSidedBottleGetsTheGraspsOfTheOneSidedOne) {
  const ImportedMesh one = canonicalised(make_pet_bottle()),
                     two = canonicalised(double_sided(make_pet_bottle()));
  const Segmentation s1 = segment(one.mesh, SegmentationOptions{}),
                     s2 = segment(two.mesh, SegmentationOptions{});
  const PlanResult a = plan(make_planning_context(one.mesh, s1), PlanOptions{}),
                   b = plan(make_planning_context(two.mesh, s2), PlanOptions{});
  ASSERT_FALSE(a.grasps.empty());
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_TRUE(a.grasps[i].X_OG.isApprox(b.grasps[i].X_OG, 0)) << i;
    EXPECT_EQ(a.grasps[i].stability_index, b.grasps[i].stability_index) << i;
  }
}

}  // namespace
}  // namespace quadgrasp
