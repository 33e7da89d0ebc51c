// FaceMoments (core/grasp/local_surface.h): the refit's per-face figures, computed as a
// plan asks for them, must be the very numbers of each face's own triangle, however
// many threads ask and in whatever order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <random>
#include <thread>
#include <vector>

#include "core/geometry/triangle_bvh.h"
#include "core/grasp/local_surface.h"
#include "core/shapes/mesh_generators.h"

namespace quadgrasp {
namespace {

// Face f's figures as a whole-mesh pass computes them: its triangle's moments in the
// refit frame, its centroid and unit normal.
FaceMoments::Figures expected_figures(const Mesh& mesh, const RefitFrame& refit, int32_t f) {
  const Eigen::Vector3d &a = mesh.vertices[mesh.faces[f][0]], &b = mesh.vertices[mesh.faces[f][1]],
                        &c = mesh.vertices[mesh.faces[f][2]];
  const Eigen::Vector3d centroid = (a + b + c) / 3, normal = (b - a).cross(c - a).normalized();
  return {triangle_moments(refit.frame.to_normalized(a), refit.frame.to_normalized(b),
                           refit.frame.to_normalized(c)),
          {centroid.x(), centroid.y(), centroid.z()},
          {normal.x(), normal.y(), normal.z()}};
}

bool same_bits(const FaceMoments::Figures& x, const FaceMoments::Figures& y) {
  return std::memcmp(x.moments.m.data(), y.moments.m.data(), sizeof(x.moments.m)) == 0 &&
         std::memcmp(x.p_OC.data(), y.p_OC.data(), sizeof(x.p_OC)) == 0 &&
         std::memcmp(x.n_O.data(), y.n_O.data(), sizeof(x.n_O)) == 0;
}

// The box query against testing every face in leaf order (its walk's order): the same
// list, whether leaves are inside the box (their faces taken untested), cut by it or
// outside, for a bottle at the origin and one 10 km away (where the untested leaves'
// centroids are still well within the margin).
TEST(LeavesWithCentroidInBox, TheSameListAsTestingEveryFace) {
  std::mt19937 random(7);
  for (const double away : {0.0, 1e4}) {
    Mesh mesh = make_pet_bottle();
    for (Eigen::Vector3d& v : mesh.vertices) v.x() += away;
    const TriangleBvh bvh = build_triangle_bvh(mesh);
    std::uniform_real_distribution<double> x(away - 0.05, away + 0.02), y(-0.05, 0.02),
        z(-0.02, 0.2), size(0.002, 0.06);
    size_t listed = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Vector3d lo(x(random), y(random), z(random));
      const Eigen::Vector3d hi = lo + Eigen::Vector3d(size(random), size(random), size(random));
      std::vector<int32_t> got, expected;
      leaves_with_centroid_in_box(bvh, lo, hi, got);
      for (size_t k = 0; k < bvh.faces.size(); ++k) {
        const TriangleBvh::Triangle t = bvh.triangle(int32_t(k));
        const Eigen::Vector3d c = t.v0 + (t.e1 + t.e2) / 3;
        if ((c.array() >= lo.array() - 1e-9).all() && (c.array() <= hi.array() + 1e-9).all())
          expected.push_back(int32_t(k));
      }
      ASSERT_EQ(got, expected) << "box " << trial << ", " << away << " m away";
      listed += got.size();
    }
    EXPECT_GT(listed, 20'000u);  // boxes that hold many leaves whole, not only empty ones
  }
}

// Kept in face order, or in a BVH's leaf order (as the planner keeps them): the faces
// a block holds differ, their figures do not.
class FaceMomentsIn : public ::testing::TestWithParam<bool> {
 protected:
  const Mesh mesh = make_pet_bottle(0.5);
  const RefitFrame refit = refit_frame(mesh);
  const TriangleBvh bvh = build_triangle_bvh(mesh);
  const std::shared_ptr<const FaceOrder> leaf_order = FaceOrder::of(bvh, mesh.faces.size());
  std::shared_ptr<const FaceOrder> order() const { return GetParam() ? leaf_order : nullptr; }
  // The block of 32 face f is kept in, and that block's size.
  size_t block_size_of(int32_t f) const {
    size_t slot = size_t(f);
    if (GetParam())
      for (size_t k = 0; k < bvh.faces.size(); ++k)
        if (bvh.faces[k].face == f) slot = k;
    const size_t first = slot / 32 * 32;
    return std::min<size_t>(32, mesh.faces.size() - first);
  }
};

TEST_P(FaceMomentsIn, EachFacesFiguresAreThoseOfItsTriangleWhateverTheOrder) {
  ASSERT_GT(refit.frame.scale, 0);
  ASSERT_GT(refit.half_face_size_m, 0);
  const FaceMoments moments(mesh, refit, order());
  EXPECT_EQ(moments.kept(), 0u) << "nothing is computed before it is asked for";
  const int32_t n = int32_t(mesh.faces.size());
  ASSERT_GT(n, 200);
  FaceMoments::Figures scratch;
  // The last face first: in face order, a short last block.
  EXPECT_TRUE(same_bits(moments.face(n - 1, scratch), expected_figures(mesh, refit, n - 1)));
  EXPECT_EQ(moments.kept(), block_size_of(n - 1)) << "a block of 32 faces at a time";
  if (!GetParam()) {
    EXPECT_LT(moments.kept(), 32u);
  }
  std::vector<int32_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(7));
  for (int32_t f : order)
    ASSERT_TRUE(same_bits(moments.face(f, scratch), expected_figures(mesh, refit, f)))
        << "face " << f;
  EXPECT_EQ(moments.kept(), size_t(n));
  // Asked again: the kept figures, still the same.
  for (int32_t f = 0; f < n; f += 17)
    EXPECT_TRUE(same_bits(moments.face(f, scratch), expected_figures(mesh, refit, f)));
}

// In leaf order the faces of one leaf share a block: a pad's faces are few blocks.
TEST(FaceMoments, InLeafOrderALeafsFacesShareABlock) {
  const Mesh mesh = make_pet_bottle(0.5);
  const RefitFrame refit = refit_frame(mesh);
  const TriangleBvh bvh = build_triangle_bvh(mesh);
  const FaceMoments moments(mesh, refit, FaceOrder::of(bvh, mesh.faces.size()));
  FaceMoments::Figures scratch;
  int32_t first = -1, count = 0;  // a leaf of two faces or more within one block
  for (const TriangleBvh::Node& node : bvh.nodes)
    for (int k = 0; k < 4; ++k)
      if (node.count[k] >= 2 && node.ref[k] % 32 + node.count[k] <= 32)
        first = node.ref[k], count = node.count[k];
  ASSERT_GE(first, 0);
  moments.face(bvh.faces[first].face, scratch);
  const size_t kept = moments.kept();
  for (int32_t k = first; k < first + count; ++k) moments.face(bvh.faces[k].face, scratch);
  EXPECT_EQ(moments.kept(), kept) << "the leaf's other faces were kept with its first";
}

// A BVH that does not list every face once (one of another mesh of as many faces, here
// one face twice) gives no order: the faces are kept in face order, their own figures.
TEST(FaceOrder, ABvhThatMissesAFaceGivesNone) {
  const Mesh mesh = make_pet_bottle(0.5);
  const RefitFrame refit = refit_frame(mesh);
  TriangleBvh other = build_triangle_bvh(mesh);
  ASSERT_NE(FaceOrder::of(other, mesh.faces.size()), nullptr);
  EXPECT_EQ(FaceOrder::of(other, mesh.faces.size() + 1), nullptr);
  other.faces[1].face = other.faces[0].face;
  const std::shared_ptr<const FaceOrder> order = FaceOrder::of(other, mesh.faces.size());
  EXPECT_EQ(order, nullptr);
  const FaceMoments moments(mesh, refit, order);
  FaceMoments::Figures scratch;
  for (int32_t f = 0; f < int32_t(mesh.faces.size()); ++f)
    ASSERT_TRUE(same_bits(moments.face(f, scratch), expected_figures(mesh, refit, f))) << f;
}

TEST_P(FaceMomentsIn, ThreadsAskingAtOnceGetTheSameFigures) {
  // Four threads over the same faces in different orders (blocks being filled by one
  // while another asks: the scratch path), under ThreadSanitizer in CI.
  const int32_t n = int32_t(mesh.faces.size());
  for (int round = 0; round < 3; ++round) {
    const FaceMoments moments(mesh, refit, order());
    std::vector<int> mismatches(4, 0);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
      threads.emplace_back([&, t] {
        std::vector<int32_t> order(n);
        std::iota(order.begin(), order.end(), 0);
        if (t % 2) std::reverse(order.begin(), order.end());
        if (t >= 2) std::shuffle(order.begin(), order.end(), std::mt19937(round * 4 + t));
        FaceMoments::Figures scratch;
        for (int32_t f : order)
          mismatches[t] += !same_bits(moments.face(f, scratch), expected_figures(mesh, refit, f));
      });
    for (auto& thread : threads) thread.join();
    for (int t = 0; t < 4; ++t) EXPECT_EQ(mismatches[t], 0) << "thread " << t << " round " << round;
    EXPECT_EQ(moments.kept(), size_t(n));
  }
}

INSTANTIATE_TEST_SUITE_P(Orders, FaceMomentsIn, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "LeafOrder" : "FaceOrder"; });

TEST(FaceMoments, AnEmptyMeshHasNoFaces) {
  const Mesh mesh;
  const RefitFrame refit = refit_frame(mesh);
  const FaceMoments moments(mesh, refit);
  EXPECT_EQ(moments.kept(), 0u);
  EXPECT_EQ(refit.half_face_size_m, 0);
}

}  // namespace
}  // namespace quadgrasp
