// The BVH's first front-face hits against brute force over every face.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <thread>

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
