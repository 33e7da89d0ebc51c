// Moments, Taubin and plane fits against independent references.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "core/geometry/quadric_fit.h"
#include "core/geometry/quadric_moments.h"

namespace quadgrasp {
namespace {

// Reference integral of x^a y^b z^c over a triangle: midpoint rule on a 4^k subdivision.
double subdivided_integral(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                           const Eigen::Vector3d& r, int a, int b, int c, int depth) {
  if (depth == 0) {
    const Eigen::Vector3d m = (p + q + r) / 3;
    const double area = 0.5 * (q - p).cross(r - p).norm();
    return area * std::pow(m.x(), a) * std::pow(m.y(), b) * std::pow(m.z(), c);
  }
  const Eigen::Vector3d pq = (p + q) / 2, qr = (q + r) / 2, rp = (r + p) / 2;
  return subdivided_integral(p, pq, rp, a, b, c, depth - 1) +
         subdivided_integral(pq, q, qr, a, b, c, depth - 1) +
         subdivided_integral(rp, qr, r, a, b, c, depth - 1) +
         subdivided_integral(pq, qr, rp, a, b, c, depth - 1);
}

TEST(QuadricMoments, TriangleMomentsMatchSubdividedIntegration) {
  const Eigen::Vector3d p(0.1, -0.3, 0.2), q(0.7, 0.1, -0.4), r(-0.2, 0.5, 0.6);
  const QuadricMoments m = triangle_moments(p, q, r);
  for (int a = 0; a <= 4; ++a)
    for (int b = 0; a + b <= 4; ++b)
      for (int c = 0; a + b + c <= 4; ++c) {
        const double ref = subdivided_integral(p, q, r, a, b, c, 7);
        EXPECT_NEAR(m.m[monomial_index(a, b, c)], ref, 2e-5 * std::max(1.0, std::abs(ref)))
            << "x^" << a << " y^" << b << " z^" << c;
      }
}

// A triangulated latitude-longitude patch of an ellipsoid, rotated and moved.
QuadricMoments ellipsoid_patch(const Eigen::Vector3d& radii, const Eigen::Isometry3d& X,
                               double theta_max, std::vector<Eigen::Vector3d>* points = nullptr) {
  const int nu = 40, nv = 80;
  auto point = [&](int i, int j) {
    const double theta = theta_max * i / nu, phi = 2 * std::numbers::pi * j / nv;
    return X * Eigen::Vector3d(radii.x() * std::sin(theta) * std::cos(phi),
                               radii.y() * std::sin(theta) * std::sin(phi),
                               radii.z() * std::cos(theta));
  };
  QuadricMoments m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const auto a = point(i, j), b = point(i + 1, j), c = point(i + 1, j + 1), d = point(i, j + 1);
      m += triangle_moments(a, b, c);
      if (i > 0) m += triangle_moments(a, c, d);
      if (points) points->push_back(a);
    }
  return m;
}

TEST(QuadricFit, TaubinRecoversARotatedEllipsoid) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  X.translation() = Eigen::Vector3d(0.1, -0.2, 0.05);
  const Eigen::Vector3d radii(0.5, 0.3, 0.2);
  std::vector<Eigen::Vector3d> points;
  const QuadricMoments m = ellipsoid_patch(radii, X, std::numbers::pi * 0.8, &points);
  const QuadricFit fit = fit_quadric(m);
  // The facets are chords, so a tiny residual remains: far below the patch size.
  EXPECT_LT(std::sqrt(fit.mean_sq_distance), 2e-3);
  for (const auto& p : points) {
    const double distance = evaluate(fit.coefficients, p) / gradient(fit.coefficients, p).norm();
    EXPECT_LT(std::abs(distance), 2e-3);
  }
}

TEST(QuadricFit, FlatPatchHasZeroPlaneErrorAndItsNormal) {
  QuadricMoments m;
  const Eigen::Vector3d n = Eigen::Vector3d(1, -1, 2).normalized();
  const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) {
      const Eigen::Vector3d o = 0.3 * n + 0.05 * (i * u + j * v);
      m += triangle_moments(o, o + 0.05 * u, o + 0.05 * (u + v));
      m += triangle_moments(o, o + 0.05 * (u + v), o + 0.05 * v);
    }
  const PlaneFit plane = fit_plane(m);
  EXPECT_LT(plane.mean_sq_distance, 1e-14);  // round-off of a 0.5-unit patch
  EXPECT_NEAR(std::abs(plane.R_NF.col(2).dot(n)), 1.0, 1e-12);
  EXPECT_NEAR(plane.centroid.dot(n), 0.3, 1e-12);
  EXPECT_NEAR(plane_fit_error_sq(m), 0.0, 1e-14);
}

TEST(QuadricFit, PlaneErrorIsTheRmsDistanceOfTwoParallelSheets) {
  // Two unit squares at z = ±h: the best plane is z = 0 at distance h from all points.
  const double h = 0.01;
  QuadricMoments m;
  for (double z : {-h, h}) {
    m += triangle_moments({0, 0, z}, {1, 0, z}, {1, 1, z});
    m += triangle_moments({0, 0, z}, {1, 1, z}, {0, 1, z});
  }
  EXPECT_NEAR(std::sqrt(plane_fit_error_sq(m)), h, 1e-12);
}

TEST(QuadricFit, ResidualOfAPartMeasuresHowTheWholeFitServesIt) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const QuadricMoments sphere = ellipsoid_patch({0.4, 0.4, 0.4}, X, std::numbers::pi * 0.6);
  QuadricFit fit = fit_quadric(sphere);
  EXPECT_LT(residual_sq(fit, sphere), 1e-5);
  // A patch of a sphere twice as large lies ~0.2-0.4 away from the first sphere.
  const QuadricMoments other = ellipsoid_patch({0.8, 0.8, 0.8}, X, std::numbers::pi * 0.3);
  EXPECT_GT(std::sqrt(residual_sq(fit, other)), 0.1);
}

TEST(QuadricFit, ObjectFrameCoefficientsDescribeTheSameSurface) {
  NormalizedFrame frame;
  frame.center = {0.3, -0.1, 0.8};
  frame.scale = 0.05;
  // Sphere of radius 0.5 (normalized) at the origin of the normalized frame.
  QuadricCoefficients f_N;
  f_N << 1, 1, 1, 0, 0, 0, 0, 0, 0, -0.25;
  const QuadricCoefficients f_O = to_object_frame(f_N, frame);
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0.6, 0.8),
                                   Eigen::Vector3d(-0.36, 0.48, 0.8)}) {
    const Eigen::Vector3d on = frame.center + 0.5 * frame.scale * d;
    EXPECT_NEAR(evaluate(f_O, on) / gradient(f_O, on).norm(), 0.0, 1e-12);
    const Eigen::Vector3d off = frame.center + 0.6 * frame.scale * d;
    // First-order distance of a point at radius ρ from a sphere of radius r: (ρ² - r²) / 2ρ.
    EXPECT_NEAR(std::abs(evaluate(f_O, off) / gradient(f_O, off).norm()),
                (0.36 - 0.25) / 1.2 * frame.scale, 1e-12);
  }
}

}  // namespace
}  // namespace quadgrasp
