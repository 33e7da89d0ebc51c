// The merge tree (core/face_clustering.h, DESIGN §1.2) on two-patch meshes whose
// answer is known: a spherical cap on a flat disc (no one quadric fits both), and two
// planes meeting at a straight crease.
#include <gtest/gtest.h>
#include <numbers>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <vector>

#include "core/common/thread_pool.h"
#include "core/segmentation/face_clustering.h"
#include "core/shapes/mesh_generators.h"

namespace quadgrasp {
namespace {

// A flat disc of radius `disc_r` in z = 0 with a spherical cap (sphere radius R) rising
// from its circle of radius a; the rim's crease is asin(a / R). Open, normals up.
// cap_faces: how many of the first faces are the cap's.
struct CapOnDisc {
  Mesh mesh;
  int32_t cap_faces = 0;
  double crease_deg = 0;
};
CapOnDisc cap_on_disc(double R, double a, double disc_r, int cap_rings = 8, int disc_rings = 6,
                      int segments = 32) {
  CapOnDisc out;
  Mesh& m = out.mesh;
  const double z_rim = std::sqrt(R * R - a * a);
  std::vector<double> ring_r;
  for (int k = 1; k <= cap_rings; ++k)
    ring_r.push_back(R * std::sin(std::asin(a / R) * k / cap_rings));  // even in angle
  for (int k = 1; k <= disc_rings; ++k) ring_r.push_back(a + (disc_r - a) * k / disc_rings);
  auto height = [&](double r) {
    return r <= a + 1e-12 ? std::sqrt(std::max(0.0, R * R - r * r)) - z_rim : 0.0;
  };
  m.vertices.push_back({0, 0, height(0)});
  for (double r : ring_r)
    for (int s = 0; s < segments; ++s) {
      const double t = 2 * std::numbers::pi * s / segments;
      m.vertices.push_back({r * std::cos(t), r * std::sin(t), height(r)});
    }
  auto at = [&](int ring, int s) { return int32_t(1 + ring * segments + (s % segments)); };
  for (int s = 0; s < segments; ++s) m.faces.push_back({0, at(0, s), at(0, s + 1)});
  for (int ring = 0; ring + 1 < int(ring_r.size()); ++ring) {
    if (ring + 1 == cap_rings) out.cap_faces = int32_t(m.faces.size());
    for (int s = 0; s < segments; ++s) {
      m.faces.push_back({at(ring, s), at(ring + 1, s), at(ring + 1, s + 1)});
      m.faces.push_back({at(ring, s), at(ring + 1, s + 1), at(ring, s + 1)});
    }
  }
  out.crease_deg = std::asin(a / R) * 180 / std::numbers::pi;
  return out;
}

// Two rectangles sharing the edge x = 0: z = 0 for x < 0, and tilted up by `deg` for
// x > 0, so their normals meet at `deg`. The first half of the faces are the flat one's.
Mesh hinge(double deg, double side = 0.04, int n = 8) {
  Mesh m;
  const double t = deg * std::numbers::pi / 180;
  for (int i = -n; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double s = side * i / n, y = side * j / n;
      m.vertices.push_back(i <= 0 ? Eigen::Vector3d(s, y, 0)
                                  : Eigen::Vector3d(s * std::cos(t), y, s * std::sin(t)));
    }
  auto at = [&](int i, int j) { return int32_t((i + n) * (n + 1) + j); };
  for (int half : {0, 1})
    for (int i = half ? 0 : -n; i < (half ? n : 0); ++i)
      for (int j = 0; j < n; ++j) {
        m.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
        m.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  return m;
}

// The clusters (as sets of faces) after the first `merges` merges of the tree.
std::vector<std::set<int32_t>> clusters_after(const MergeTree& tree, size_t merges) {
  const int32_t n = tree.face_count;
  std::vector<int32_t> parent(size_t(n) + merges);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (size_t k = 0; k < merges; ++k) {
    parent[root(tree.merges[k].a)] = n + int32_t(k);
    parent[root(tree.merges[k].b)] = n + int32_t(k);
  }
  std::map<int32_t, std::set<int32_t>> by_root;
  for (int32_t f = 0; f < n; ++f) by_root[root(f)].insert(f);
  std::vector<std::set<int32_t>> out;
  for (auto& [r, faces] : by_root) out.push_back(std::move(faces));
  return out;
}

std::set<int32_t> range(int32_t from, int32_t to) {
  std::set<int32_t> s;
  for (int32_t f = from; f < to; ++f) s.insert(f);
  return s;
}

// Every cluster of `fine` lies inside one cluster of `coarse`.
bool nests(const std::vector<std::set<int32_t>>& fine,
           const std::vector<std::set<int32_t>>& coarse) {
  for (const auto& f : fine) {
    const auto owner = std::find_if(coarse.begin(), coarse.end(),
                                    [&](const auto& c) { return c.count(*f.begin()); });
    if (owner == coarse.end() || !std::includes(owner->begin(), owner->end(), f.begin(), f.end()))
      return false;
  }
  return true;
}

TEST(FaceClustering, CapOnADiscCutAtOneMillimetreIsExactlyTheCapAndTheDisc) {
  const CapOnDisc shape =
      cap_on_disc(0.03, 0.015, 0.05);  // a 30° rim: merging across it is allowed
  ASSERT_LT(shape.crease_deg, 60);
  ClusteringOptions options;
  options.max_error_m = 0.05;
  options.level_errors_m = {0.001};
  const MergeTree tree = build_merge_tree(shape.mesh, options);
  ASSERT_EQ(tree.cuts.size(), 1u);
  const auto clusters = clusters_after(tree, tree.cuts[0].merges);
  ASSERT_EQ(clusters.size(), 2u);
  const std::set<int32_t> cap = range(0, shape.cap_faces),
                          disc = range(shape.cap_faces, int32_t(shape.mesh.faces.size()));
  EXPECT_TRUE((clusters[0] == cap && clusters[1] == disc) ||
              (clusters[0] == disc && clusters[1] == cap));
  // The cut keeps the moments of exactly its live clusters.
  EXPECT_EQ(tree.cuts[0].moments.size(), 2u);
  // The merge that joins them costs more than the threshold: the cap is no plane.
  ASSERT_GT(tree.merges.size(), tree.cuts[0].merges);
  EXPECT_GT(tree.merges[tree.cuts[0].merges].error_m, 0.001);
  std::printf("cap + disc: %zu merges below 1 mm; the joining merge costs %.2f mm\n",
              tree.cuts[0].merges, 1e3 * tree.merges[tree.cuts[0].merges].error_m);
}

TEST(FaceClustering, TheMergeOrderDoesNotDependOnTheThresholds) {
  const CapOnDisc shape = cap_on_disc(0.03, 0.015, 0.05);
  ClusteringOptions two;
  two.max_error_m = 0.05;
  two.level_errors_m = {0.000005, 0.001};  // 5 µm splits the cap (its faceting), 1 mm does not
  ClusteringOptions one;
  one.max_error_m = 0.002;
  one.level_errors_m = {0.002};
  const MergeTree a = build_merge_tree(shape.mesh, two), b = build_merge_tree(shape.mesh, one);
  // The run that stops earlier made a prefix of the other's merges.
  ASSERT_LE(b.merges.size(), a.merges.size());
  ASSERT_GT(b.merges.size(), 0u);
  for (size_t k = 0; k < b.merges.size(); ++k) {
    ASSERT_EQ(a.merges[k].a, b.merges[k].a) << "merge " << k;
    ASSERT_EQ(a.merges[k].b, b.merges[k].b) << "merge " << k;
    ASSERT_EQ(a.merges[k].error_m, b.merges[k].error_m) << "merge " << k;
  }
  // Cutting the one tree at two thresholds nests the finer level in the coarser.
  ASSERT_EQ(a.cuts.size(), 2u);
  ASSERT_LT(a.cuts[0].merges, a.cuts[1].merges);
  const auto fine = clusters_after(a, a.cuts[0].merges),
             coarse = clusters_after(a, a.cuts[1].merges);
  EXPECT_GT(fine.size(), coarse.size());
  EXPECT_TRUE(nests(fine, coarse));
  for (size_t k = 0; k < a.cuts[0].merges; ++k)
    EXPECT_LE(a.merges[k].error_m, 0.000005) << "merge " << k;
  // And past the last merge below the cap's cost, the two patches become one.
  EXPECT_EQ(clusters_after(a, a.merges.size()).size(), 1u);
}

TEST(FaceClustering, ACreaseSharperThanSixtyDegreesIsNeverMerged) {
  // Two planes: any quadric fits a pair of planes exactly, so only the crease rule can
  // keep them apart, whatever the threshold.
  ClusteringOptions options;
  options.max_error_m = 1.0;  // a metre: merge anything mergeable
  for (double deg : {61.0, 90.0, 120.0}) {
    const Mesh m = hinge(deg);
    const MergeTree tree = build_merge_tree(m, options);
    const auto clusters = clusters_after(tree, tree.merges.size());
    const int32_t half = int32_t(m.faces.size() / 2);
    ASSERT_EQ(clusters.size(), 2u) << deg << "°";
    EXPECT_TRUE(clusters[0] == range(0, half) || clusters[0] == range(half, 2 * half))
        << deg << "°";
    EXPECT_EQ(tree.merges.size(), m.faces.size() - 2) << deg << "°";
  }
  // The control: below 60° the same two planes do merge (into their pair-of-planes fit).
  for (double deg : {30.0, 59.0}) {
    const MergeTree tree = build_merge_tree(hinge(deg), options);
    EXPECT_EQ(clusters_after(tree, tree.merges.size()).size(), 1u) << deg << "°";
  }
  // The barrier is the option's: at 45° it holds when the option says so.
  ClusteringOptions strict = options;
  strict.crease_angle_deg = 40;
  EXPECT_EQ(clusters_after(build_merge_tree(hinge(45), strict), 0).size(), hinge(45).faces.size());
  const MergeTree held = build_merge_tree(hinge(45), strict);
  EXPECT_EQ(clusters_after(held, held.merges.size()).size(), 2u);
}

TEST(FaceClustering, TheTreeRecordsEveryMergesNodeAndFaceCount) {
  const CapOnDisc shape = cap_on_disc(0.03, 0.015, 0.05);
  const MergeTree tree = build_merge_tree(shape.mesh, ClusteringOptions{});
  const int32_t n = int32_t(shape.mesh.faces.size());
  ASSERT_EQ(tree.face_count, n);
  ASSERT_EQ(tree.node_faces.size(), size_t(n) + tree.merges.size());
  std::vector<char> used(tree.node_faces.size(), 0);
  for (size_t k = 0; k < tree.merges.size(); ++k) {
    const Merge& m = tree.merges[k];
    ASSERT_LT(m.a, n + int32_t(k));  // merges only nodes that exist already...
    ASSERT_LT(m.b, n + int32_t(k));
    ASSERT_FALSE(used[m.a]);  // ...and each node once
    ASSERT_FALSE(used[m.b]);
    used[m.a] = used[m.b] = 1;
    EXPECT_EQ(tree.node_faces[n + k], tree.node_faces[m.a] + tree.node_faces[m.b]);
    EXPECT_LE(m.error_m, ClusteringOptions{}.max_error_m);
  }
}

// The pool takes the faces' moments and the first fits (in blocks of 1024: the bottle
// has a few blocks of faces and more of neighbour pairs); the merging is the same.
TEST(FaceClustering, ThePoolBuildsTheSameTreeBitForBit) {
  const Mesh bottle = make_pet_bottle(0.25);
  ASSERT_GT(bottle.faces.size(), 3000u);
  ClusteringOptions options;
  options.level_errors_m = {0.001, 0.004};
  ThreadPool pool(2);
  const MergeTree alone = build_merge_tree(bottle, options);
  const MergeTree pooled =
      run_in_pool(pool, [&] { return build_merge_tree(bottle, options, {}, &pool); });
  ASSERT_GT(alone.merges.size(), 1000u);
  ASSERT_EQ(pooled.merges.size(), alone.merges.size());
  for (size_t k = 0; k < alone.merges.size(); ++k) {
    ASSERT_EQ(pooled.merges[k].a, alone.merges[k].a) << "merge " << k;
    ASSERT_EQ(pooled.merges[k].b, alone.merges[k].b) << "merge " << k;
    ASSERT_EQ(pooled.merges[k].error_m, alone.merges[k].error_m) << "merge " << k;
  }
  EXPECT_EQ(pooled.fits, alone.fits);
  ASSERT_EQ(pooled.edges.size(), alone.edges.size());
  for (size_t e = 0; e < alone.edges.size(); ++e) {
    const MeshEdge &x = pooled.edges[e], &y = alone.edges[e];
    ASSERT_TRUE(x.v0 == y.v0 && x.v1 == y.v1 && x.f0 == y.f0 && x.f1 == y.f1) << "edge " << e;
  }
  EXPECT_EQ(pooled.node_faces, alone.node_faces);
  ASSERT_EQ(pooled.cuts.size(), alone.cuts.size());
  for (size_t c = 0; c < alone.cuts.size(); ++c) {
    EXPECT_EQ(pooled.cuts[c].merges, alone.cuts[c].merges);
    ASSERT_EQ(pooled.cuts[c].moments.size(), alone.cuts[c].moments.size());
    for (const auto& [node, m] : alone.cuts[c].moments)
      EXPECT_TRUE(pooled.cuts[c].moments.at(node).m == m.m) << "node " << node;
  }
}

}  // namespace
}  // namespace quadgrasp
