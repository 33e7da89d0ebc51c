// The BVH's first front-face hits against brute force over every face.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>
#include <thread>
#include <utility>
#include <vector>

#include "core/geometry/triangle_bvh.h"
#include "core/shapes/mesh_generators.h"

namespace quadgrasp {
namespace {

// Möller–Trumbore over all faces, front faces only, no slack.
RayHit brute_force(const Mesh& mesh, const Eigen::Vector3d& p, const Eigen::Vector3d& d) {
  RayHit best;
  for (int32_t f = 0; f < static_cast<int32_t>(mesh.faces.size()); ++f) {
    const Eigen::Vector3d& a = mesh.vertices[mesh.faces[f][0]];
    const Eigen::Vector3d e1 = mesh.vertices[mesh.faces[f][1]] - a,
                          e2 = mesh.vertices[mesh.faces[f][2]] - a;
    const Eigen::Vector3d n = e1.cross(e2);
    if (!(n.dot(d) < 0)) continue;
    const double t = n.dot(a - p) / n.dot(d);
    if (t < 0 || t >= best.t) continue;
    const Eigen::Vector3d q = p + t * d - a;
    // Barycentric coordinates of q in (e1, e2).
    const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2), q1 = q.dot(e1),
                 q2 = q.dot(e2);
    const double den = d11 * d22 - d12 * d12, u = (d22 * q1 - d12 * q2) / den,
                 v = (d11 * q2 - d12 * q1) / den;
    if (u >= 0 && v >= 0 && u + v <= 1) best = {t, f};
  }
  return best;
}

TEST(TriangleBvh, FirstFrontHitMatchesBruteForce) {
  const Mesh mesh = make_pet_bottle(0.5);
  const TriangleBvh bvh = build_triangle_bvh(mesh);
  ASSERT_EQ(bvh.faces.size(), mesh.faces.size());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int hits = 0;
  for (int k = 0; k < 400; ++k) {
    const Eigen::Vector3d target(0.03 * u(rng), 0.03 * u(rng), 0.115 + 0.11 * u(rng));
    const Eigen::Vector3d p = target + 0.3 * Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Eigen::Vector3d d = (target - p).normalized();
    const RayHit expected = brute_force(mesh, p, d), got = first_front_hit(bvh, p, d);
    if (expected.face < 0) {
      EXPECT_EQ(got.face, -1) << k;
      continue;
    }
    EXPECT_NEAR(got.t, expected.t, 1e-9) << k;
    {
      ++hits;
      // A ray through an edge may report either face; the hit point is the same.
      if (got.face != expected.face) {
        EXPECT_NEAR(got.t, expected.t, 1e-12);
      }
    }
  }
  EXPECT_GT(hits, 300);
}

// Every triangle tested in leaf order with the walk's own arithmetic: the nearest entry
// is what the walk must give to the bit, whatever it skips (a face of a tie may differ).
RayHit every_triangle(const TriangleBvh& bvh, const Eigen::Vector3d& p, const Eigen::Vector3d& d,
                      double t_max) {
  RayHit hit;
  double best = t_max;
  for (int32_t k = 0; k < int32_t(bvh.faces.size()); ++k) {
    const double t = front_face_entry(bvh.triangle(k), p, d);
    if (t >= 0 && t < best) best = t, hit = {t, bvh.faces[k].face};
  }
  return hit;
}

TEST(TriangleBvh, TheWalkIsTheNearestOfEveryTriangleToTheBit) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int hits = 0, shortened = 0, ties = 0;
  for (const Mesh& mesh : {make_pet_bottle(1.0), make_sphere(0.04), make_box({0.06, 0.04, 0.1})}) {
    const TriangleBvh bvh = build_triangle_bvh(mesh);
    std::vector<int32_t> leaf_of(mesh.faces.size());
    for (int32_t k = 0; k < int32_t(bvh.faces.size()); ++k) leaf_of[bvh.faces[k].face] = k;
    for (int k = 0; k < 2000; ++k) {
      const Eigen::Vector3d target(0.03 * u(rng), 0.03 * u(rng), 0.1 * u(rng) + 0.05);
      const Eigen::Vector3d p = target + 0.2 * Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      // Axis-aligned directions too (1/d's huge stand-ins for zero).
      Eigen::Vector3d d = (target - p).normalized();
      if (k % 10 == 0) d = Eigen::Vector3d::Unit(k % 3) * (k % 20 == 0 ? 1 : -1);
      const double t_max =
          k % 3 == 0 ? std::numeric_limits<double>::infinity() : 0.25 * (1 + u(rng));
      const RayHit expected = every_triangle(bvh, p, d, t_max),
                   got = first_front_hit(bvh, p, d, t_max);
      EXPECT_EQ(got.t, expected.t) << k;
      if (expected.face < 0) {
        EXPECT_EQ(got.face, -1) << k;
        continue;
      }
      ASSERT_GE(got.face, 0) << k;
      if (got.face != expected.face) {  // a tie: the face the walk gives enters there too
        EXPECT_EQ(front_face_entry(bvh.triangle(leaf_of[got.face]), p, d), expected.t) << k;
        ++ties;
      }
      ++hits;
      shortened += std::isfinite(t_max);
    }
  }
  EXPECT_GT(hits, 2500);
  EXPECT_GT(shortened, 1000);
  EXPECT_LT(ties, hits / 100);
}

// Meshes of a few faces: a root that is a leaf (one node, with it as its only child), a
// root whose children are leaves (one node with two children), and one level further.
TEST(TriangleBvh, SmallMeshesMatchBruteForce) {
  // A 60 × 40 × 100 mm box of 12 faces, outward and counter-clockwise.
  Mesh box;
  for (int i = 0; i < 8; ++i)
    box.vertices.emplace_back((i & 1 ? 0.03 : -0.03), (i & 2 ? 0.02 : -0.02),
                              (i & 4 ? 0.05 : -0.05));
  box.faces = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
               {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (size_t faces : {1, 3, 4, 5, 8, 9, 12}) {
    Mesh mesh = box;
    mesh.faces.resize(faces);
    const TriangleBvh bvh = build_triangle_bvh(mesh);
    ASSERT_FALSE(bvh.nodes.empty()) << faces;
    int hits = 0;
    for (int k = 0; k < 500; ++k) {
      const Eigen::Vector3d target(0.03 * u(rng), 0.02 * u(rng), 0.05 * u(rng));
      const Eigen::Vector3d p = target + 0.3 * Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      const Eigen::Vector3d d = (target - p).normalized();
      const RayHit expected = brute_force(mesh, p, d), got = first_front_hit(bvh, p, d);
      if (expected.face < 0) {
        EXPECT_EQ(got.face, -1) << faces << " faces, ray " << k;
        continue;
      }
      EXPECT_NEAR(got.t, expected.t, 1e-12) << faces << " faces, ray " << k;
      ++hits;
    }
    EXPECT_GT(hits, 0) << faces;
  }
}

TEST(TriangleBvh, RaysThroughSharedEdgesAndVerticesDoNotSlipThrough) {
  // A flat 10 × 10 grid of unit squares in z = 0, facing +z; rays down through every
  // vertex and every edge midpoint.
  Mesh mesh;
  const int n = 10;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) mesh.vertices.emplace_back(0.001 * i, 0.001 * j, 0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      mesh.faces.push_back({a, a + 1, a + n + 2});
      mesh.faces.push_back({a, a + n + 2, a + n + 1});
    }
  const TriangleBvh bvh = build_triangle_bvh(mesh);
  for (int j = 2; j <= 2 * n - 2; ++j)
    for (int i = 2; i <= 2 * n - 2; ++i) {
      const RayHit hit =
          first_front_hit(bvh, {0.0005 * i, 0.0005 * j, 0.01}, -Eigen::Vector3d::UnitZ());
      EXPECT_NEAR(hit.t, 0.01, 1e-15) << i << ", " << j;
    }
  // From below, every face is a back face.
  EXPECT_EQ(first_front_hit(bvh, {0.005, 0.005, -0.01}, Eigen::Vector3d::UnitZ()).face, -1);
}

TEST(TriangleBvh, EmptyMeshMissesEverything) {
  const TriangleBvh bvh = build_triangle_bvh(Mesh{});
  EXPECT_TRUE(bvh.nodes.empty());
  EXPECT_EQ(first_front_hit(bvh, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()).face, -1);
}

TEST(TriangleBvh, ConcurrentQueriesAgree) {
  const Mesh mesh = make_sphere(0.04);
  const TriangleBvh bvh = build_triangle_bvh(mesh);
  const auto sweep = [&](std::vector<double>* out) {
    for (int k = 0; k < 2000; ++k) {
      const double a = 0.001 * k;
      out->push_back(first_front_hit(bvh, {-0.1, 0.03 * std::sin(a), 0.03 * std::cos(3 * a)},
                                     Eigen::Vector3d::UnitX())
                         .t);
    }
  };
  std::vector<double> one, two, three;
  std::thread a(sweep, &one), b(sweep, &two);
  sweep(&three);
  a.join();
  b.join();
  EXPECT_EQ(one, three);
  EXPECT_EQ(two, three);
}

}  // namespace
}  // namespace quadgrasp
