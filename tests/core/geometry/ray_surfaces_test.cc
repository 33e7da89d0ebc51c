// Rays onto quadric pieces and meshes: the entry root, boxes, half-spaces, frames.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "core/geometry/ray_surfaces.h"
#include "core/shapes/mesh_generators.h"

namespace quadgrasp {
namespace {

QuadricCoefficients sphere(double R, const Eigen::Vector3d& c = Eigen::Vector3d::Zero()) {
  // |x − c|² − R², scaled by 1/R².
  QuadricCoefficients f = QuadricCoefficients::Zero();
  f[0] = f[1] = f[2] = 1;
  f[6] = -2 * c.x(), f[7] = -2 * c.y(), f[8] = -2 * c.z();
  f[9] = c.squaredNorm() - R * R;
  return f / (R * R);
}

TEST(RaySurfaces, QuadraticEntryIsTheFallingRoot) {
  // (t − 1)(t − 3): falls through 0 at t = 1.
  EXPECT_DOUBLE_EQ(quadratic_entry(1, -4, 3), 1);
  // −(t − 1)(t − 3): rises at 1, falls at 3 (a ray leaving a hyperboloid's neck).
  EXPECT_DOUBLE_EQ(quadratic_entry(-1, 4, -3), 3);
  // Linear, falling: 2 − t.
  EXPECT_DOUBLE_EQ(quadratic_entry(0, -1, 2), 2);
  // Nearly linear: A tiny, no blow-up, the root near −C/B.
  EXPECT_NEAR(quadratic_entry(1e-18, -1, 2), 2, 1e-12);
  // Linear, rising: never enters.
  EXPECT_EQ(quadratic_entry(0, 1, 2), kNoHit);
  // No real root, and a tangent graze.
  EXPECT_EQ(quadratic_entry(1, 0, 1), kNoHit);
  EXPECT_EQ(quadratic_entry(1, -2, 1), kNoHit);
  // Both roots behind: the entry is negative, callers drop it.
  EXPECT_LT(quadratic_entry(1, 4, 3), 0);
}

TEST(RaySurfaces, SphereEntryMatchesGeometry) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Vector3d c(0.01, -0.02, 0.03);
  const double R = 0.04;
  QuadricRaySurface s;
  s.pieces.push_back({sphere(R, c), {}, {}});
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d p = c + 0.2 * Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Eigen::Vector3d d =
        ((c + 0.03 * Eigen::Vector3d(u(rng), u(rng), u(rng))) - p).normalized();
    // Reference: |p + t d − c|² = R², nearest root.
    const Eigen::Vector3d m = p - c;
    const double b = m.dot(d), disc = b * b - (m.squaredNorm() - R * R);
    const double expected = disc > 0 && -b - std::sqrt(disc) >= 0 ? -b - std::sqrt(disc) : kNoHit;
    const double t = ray_entry(s, p, d);
    if (expected == kNoHit) {
      EXPECT_EQ(t, kNoHit);
    } else {
      EXPECT_NEAR(t, expected, 1e-12);
      EXPECT_NEAR((p + t * d - c).norm(), R, 1e-12);
    }
  }
  // From inside: 0.
  EXPECT_EQ(ray_entry(s, c, Eigen::Vector3d::UnitX()), 0);
}

TEST(RaySurfaces, AlongXInThePadFrameMatchesTheObjectFrame) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  // An ellipsoid-ish general quadric, f > 0 far away.
  QuadricCoefficients f;
  f << 2, 3, 1.5, 0.4, -0.2, 0.3, 0.01, -0.02, 0.005, -0.002;
  QuadricRaySurface s_O;
  s_O.pieces.push_back({f, {}, {}});
  for (int k = 0; k < 20; ++k) {
    Eigen::Isometry3d X_OP = Eigen::Isometry3d::Identity();
    X_OP.linear() =
        Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    X_OP.translation() =
        -0.2 * X_OP.linear().col(0) + 0.01 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const QuadricCoefficients f_P = expressed_in(f, X_OP);
    const QuadricRaySurface s_P = expressed_in(s_O, X_OP);
    const Eigen::Vector3d p_P(u(rng), u(rng), u(rng));
    EXPECT_NEAR(evaluate(f_P, p_P), evaluate(f, X_OP * p_P), 1e-12);
    double row[9];
    ray_entries_along_x(s_P, -0.02, 0.005, 9, 0.003, row);
    for (int i = 0; i < 9; ++i) {
      const double y = -0.02 + 0.005 * i, z = 0.003;
      const double t_O = ray_entry(s_O, X_OP * Eigen::Vector3d(0, y, z), X_OP.linear().col(0));
      const double t_P = ray_entry_along_x(s_P, y, z);
      if (t_O == kNoHit) {
        EXPECT_EQ(t_P, kNoHit);
        EXPECT_EQ(row[i], kNoHit);
      } else {
        EXPECT_NEAR(t_P, t_O, 1e-10);
        EXPECT_NEAR(row[i], t_O, 1e-10);
      }
    }
  }
}

TEST(RaySurfaces, BoxIgnoresHitsOutsideTheCluster) {
  // A sphere cap: only the part with u_x ≤ −0.03 (canonical x) is the cluster.
  CanonicalForm form;
  form.center = Eigen::Vector3d::Zero();
  form.extent_min = Eigen::Vector3d(-0.04, -0.02, -0.02);
  form.extent_max = Eigen::Vector3d(-0.03, 0.02, 0.02);
  QuadricRaySurface s;
  s.pieces.push_back({sphere(0.04), canonical_box(form, 0.001), {}});
  const Eigen::Vector3d d = Eigen::Vector3d::UnitX();
  EXPECT_NEAR(ray_entry(s, {-0.1, 0, 0}, d), 0.06, 1e-12);  // on the cap
  // Hits the sphere at x = −sqrt(0.04² − 0.03²) = −0.0265, outside the box.
  EXPECT_EQ(ray_entry(s, {-0.1, 0.03, 0}, d), kNoHit);
  // Along x in a pad frame and in a row, the same.
  Eigen::Isometry3d X_OP = Eigen::Isometry3d::Identity();
  X_OP.translation() = Eigen::Vector3d(-0.1, 0, 0);
  const QuadricRaySurface s_P = expressed_in(s, X_OP);
  EXPECT_NEAR(ray_entry_along_x(s_P, 0, 0), 0.06, 1e-12);
  EXPECT_EQ(ray_entry_along_x(s_P, 0.03, 0), kNoHit);
  double row[2];
  ray_entries_along_x(s_P, 0, 0.03, 2, 0, row);
  EXPECT_NEAR(row[0], 0.06, 1e-12);
  EXPECT_EQ(row[1], kNoHit);
}

TEST(RaySurfaces, HalfSpacesSplitAConstriction) {
  // Two unit-ish spheres r1 = 35 mm at z = 0 and r2 = 26 mm at z = 50 mm (the shared
  // snowman): the crease plane z = z_c splits them; each ray uses its own side's.
  const double r1 = 0.035, r2 = 0.026, D = 0.05, z_c = (D * D + r1 * r1 - r2 * r2) / (2 * D);
  QuadricRaySurface s;
  s.pieces.push_back({sphere(r1), {}, HalfSpace{-Eigen::Vector3d::UnitZ(), -z_c}});  // z ≤ z_c
  s.pieces.push_back(
      {sphere(r2, {0, 0, D}), {}, HalfSpace{Eigen::Vector3d::UnitZ(), z_c}});  // z ≥ z_c
  const Eigen::Vector3d d = Eigen::Vector3d::UnitX();
  for (double z : {0.0, 0.02, z_c - 0.001, z_c + 0.001, 0.06}) {
    const double r = z <= z_c ? std::sqrt(r1 * r1 - z * z) : std::sqrt(r2 * r2 - (z - D) * (z - D));
    EXPECT_NEAR(ray_entry(s, {-0.1, 0, z}, d), 0.1 - r, 1e-12) << z;
  }
  // Without the half-spaces the lower sphere would cover the upper one's lower part:
  // at z_c + 1 mm sphere 1 is hit first, wider than sphere 2 there.
  QuadricRaySurface unsplit;
  unsplit.pieces.push_back({sphere(r1), {}, {}});
  unsplit.pieces.push_back({sphere(r2, {0, 0, D}), {}, {}});
  EXPECT_LT(ray_entry(unsplit, {-0.1, 0, z_c - 0.004}, d),
            ray_entry(s, {-0.1, 0, z_c - 0.004}, d) + 1e-12);
}

TEST(RaySurfaces, OriginInsideButOutsideTheValidRegionLooksFurther) {
  // Starts inside a hyperboloid's solid (f < 0 on its axis) but outside the box: the
  // next entry along the ray counts, not 0.
  QuadricCoefficients f = QuadricCoefficients::Zero();
  f[0] = f[1] = 1 / (0.02 * 0.02);
  f[2] = -1 / (0.03 * 0.03);
  f[9] = -1;
  CanonicalForm form;
  form.extent_min = Eigen::Vector3d(-0.05, -0.05, -0.05);
  form.extent_max = Eigen::Vector3d(0.05, 0.05, 0.05);
  QuadricRaySurface s;
  s.pieces.push_back({f, canonical_box(form, 0), {}});
  // From z = −0.1 on the axis going up: inside f < 0 all the way; never enters at a
  // surface point in the box.
  EXPECT_EQ(ray_entry(s, {0, 0, -0.1}, Eigen::Vector3d::UnitZ()), kNoHit);
  // From outside the box, inside f < 0, aiming sideways at the waist from far: hits.
  EXPECT_NEAR(ray_entry(s, {-0.1, 0, 0}, Eigen::Vector3d::UnitX()), 0.08, 1e-12);
}

TEST(RaySurfaces, OrientOutwardFlipsAnInwardFit) {
  const Mesh mesh = make_sphere(0.04, 0.3);
  std::vector<int32_t> faces;
  for (int32_t k = 0; k < static_cast<int32_t>(mesh.faces.size()); k += 3) faces.push_back(k);
  const QuadricCoefficients f = sphere(0.04);
  EXPECT_TRUE(orient_outward(f, mesh, faces).isApprox(f));
  EXPECT_TRUE(orient_outward(-f, mesh, faces).isApprox(f));
  // A part of the surface suffices (a cap).
  EXPECT_TRUE(orient_outward(-f, mesh, {faces.front()}).isApprox(f));
}

TEST(RaySurfaces, MeshCountsFrontFacesOnly) {
  const double R = 0.04;
  const MeshRaySurface s = make_mesh_ray_surface(make_sphere(R));
  const Eigen::Vector3d d = Eigen::Vector3d::UnitX();
  // From outside: the near side, within the tessellation's sagitta (the mesh's
  // vertices are on the sphere, its faces inside it).
  const double exact = 0.1 - std::sqrt(R * R - 0.003 * 0.003 - 0.002 * 0.002);
  EXPECT_NEAR(ray_entry(s, {-0.1, 0.003, 0.002}, d), exact, 0.1e-3);
  EXPECT_GE(ray_entry(s, {-0.1, 0.003, 0.002}, d), exact);
  // From the centre: only back faces ahead, so no entry (not 0, unlike a quadric).
  EXPECT_EQ(ray_entry(s, Eigen::Vector3d::Zero(), d), kNoHit);
  // t_max cuts the search short.
  EXPECT_EQ(ray_entry(s, {-0.1, 0.003, 0.002}, d, 0.05), kNoHit);
  // Two spheres in a row: a ray starting between them enters the second.
  Mesh two = make_sphere(0.01, 0.3);
  const Mesh other = transformed(two, Eigen::Isometry3d(Eigen::Translation3d(0.05, 0, 0)));
  const int32_t offset = static_cast<int32_t>(two.vertices.size());
  two.vertices.insert(two.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (Face f : other.faces) two.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  const MeshRaySurface pair = make_mesh_ray_surface(two);
  EXPECT_NEAR(ray_entry(pair, {0, 0.0005, 0.0003}, d), 0.04, 0.2e-3);
}

}  // namespace
}  // namespace quadgrasp
