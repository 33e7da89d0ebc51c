// Canonical form and type of quadrics with known parameters, in arbitrary poses.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "core/geometry/canonical_form.h"

namespace quadgrasp {
namespace {

// f(x) = Σ qᵢ uᵢ² - 1 with u = Rᵀ(x - c): coefficients in the object frame.
QuadricCoefficients quadric(const Eigen::Vector3d& q, const Eigen::Matrix3d& R,
                            const Eigen::Vector3d& c) {
  const Eigen::Matrix3d A = R * q.asDiagonal() * R.transpose();
  const Eigen::Vector3d b = -2 * A * c;
  const double k = c.dot(A * c) - 1;
  QuadricCoefficients f;
  f << A(0, 0), A(1, 1), A(2, 2), 2 * A(0, 1), 2 * A(1, 2), 2 * A(0, 2), b, k;
  return f / f.norm() * (q.sum() > 0 ? -1.0 : 1.0);  // the sign of f must not matter
}

// Points u ∈ [-1, 1]³ mapped onto the surface along the first two axes' directions.
std::vector<Eigen::Vector3d> samples(const Eigen::Vector3d& q, const Eigen::Matrix3d& R,
                                     const Eigen::Vector3d& c, double axial_half_length) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i <= 12; ++i)
    for (int j = 0; j < 24; ++j) {
      const double u3 = axial_half_length * (2.0 * i / 12 - 1), phi = 2 * std::numbers::pi * j / 24;
      const double s = 1 - q[2] * u3 * u3;  // q₁u₁² + q₂u₂² = s
      if (s <= 0) continue;
      const Eigen::Vector3d u(std::sqrt(s / q[0]) * std::cos(phi),
                              std::sqrt(s / q[1]) * std::sin(phi), u3);
      points.push_back(c + R * u);
    }
  return points;
}

Eigen::Matrix3d some_rotation() {
  return Eigen::AngleAxisd(0.9, Eigen::Vector3d(0.3, -1, 0.5).normalized()).toRotationMatrix();
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 /
         std::numbers::pi;
}

TEST(CanonicalForm, EllipsoidRadiiByDecreasingSizeAndCentre) {
  const Eigen::Matrix3d R = some_rotation();
  const Eigen::Vector3d c(0.02, -0.01, 0.3);
  const Eigen::Vector3d q(1 / (0.03 * 0.03), 1 / (0.05 * 0.05), 1 / (0.02 * 0.02));
  const auto form = canonical_form(quadric(q, R, c), samples(q, R, c, 0.015), 1e-6);
  ASSERT_EQ(form.type, QuadricType::ellipsoid);
  EXPECT_NEAR(form.radii[0], 0.05, 1e-9);
  EXPECT_NEAR(form.radii[1], 0.03, 1e-9);
  EXPECT_NEAR(form.radii[2], 0.02, 1e-9);
  EXPECT_LT((form.center - c).norm(), 1e-9);
  EXPECT_LT(angle_deg(form.R_CO.row(0).transpose(), R.col(1)), 1e-6);
  EXPECT_NEAR(form.R_CO.determinant(), 1.0, 1e-12);
}

TEST(CanonicalForm, CylinderAxisLastCentreNearestTheCentroid) {
  const Eigen::Matrix3d R = some_rotation();
  const Eigen::Vector3d c(0.1, 0.2, -0.1);
  const Eigen::Vector3d q(1 / (0.03 * 0.03), 1 / (0.025 * 0.025), 0);
  // Samples from u₃ ∈ [-0.05, 0.05] shifted by 0.02 along the axis.
  auto points = samples(q, R, c, 0.05);
  for (auto& p : points) p += 0.02 * R.col(2);
  const auto form = canonical_form(quadric(q, R, c), points, 1e-6);
  ASSERT_EQ(form.type, QuadricType::elliptic_cylinder);
  EXPECT_LT(angle_deg(form.R_CO.row(2).transpose(), R.col(2)), 1e-6);
  EXPECT_NEAR(form.radii[0], 0.03, 1e-9);
  EXPECT_NEAR(form.radii[1], 0.025, 1e-9);
  EXPECT_TRUE(std::isnan(form.radii[2]));
  EXPECT_EQ(form.q[2], 0.0);
  EXPECT_LT((form.center - (c + 0.02 * R.col(2))).norm(), 1e-6);
  EXPECT_NEAR(form.extent_max[2] - form.extent_min[2], 0.1, 1e-9);
}

TEST(CanonicalForm, HyperboloidAxisLastWaistAtItsCentre) {
  const Eigen::Matrix3d R = some_rotation();
  const Eigen::Vector3d c(0, 0.05, 0.1);
  const Eigen::Vector3d q(1 / (0.02 * 0.02), 1 / (0.02 * 0.02), -1 / (0.03 * 0.03));
  const auto form = canonical_form(quadric(q, R, c), samples(q, R, c, 0.05), 1e-6);
  ASSERT_EQ(form.type, QuadricType::one_sheet_hyperboloid);
  EXPECT_LT(angle_deg(form.R_CO.row(2).transpose(), R.col(2)), 1e-6);
  EXPECT_NEAR(form.radii[0], 0.02, 1e-9);
  EXPECT_NEAR(form.radii[2], 0.03, 1e-9);
  EXPECT_LT(form.q[2], 0);
  EXPECT_LT((form.center - c).norm(), 1e-9);
  EXPECT_LT(form.extent_min[2], 0);
  EXPECT_GT(form.extent_max[2], 0);
}

TEST(CanonicalForm, MildWaistDeeperThanTheNoiseStaysAHyperboloid) {
  // Waist r = 28 mm widening to ~30 mm at ±20 mm: a 2 mm deep grip, fit error 0.05 mm.
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d c(0, 0, 0.085);
  const double a = 0.028, cz = 0.055;
  const Eigen::Vector3d q(1 / (a * a), 1 / (a * a), -1 / (cz * cz));
  const auto form = canonical_form(quadric(q, R, c), samples(q, R, c, 0.02), 5e-5);
  EXPECT_EQ(form.type, QuadricType::one_sheet_hyperboloid);
}

TEST(CanonicalForm, ShallowWaistWithinTheNoiseIsACylinder) {
  // The same waist over only ±2 mm departs from a cylinder by ~0.04 µm.
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d c(0, 0, 0);
  const Eigen::Vector3d q(1 / (0.028 * 0.028), 1 / (0.028 * 0.028), -1 / (0.5 * 0.5));
  const auto form = canonical_form(quadric(q, R, c), samples(q, R, c, 0.002), 5e-5);
  EXPECT_EQ(form.type, QuadricType::elliptic_cylinder);
  EXPECT_NEAR(form.radii[0], 0.028, 1e-6);
}

TEST(CanonicalForm, TwoSheetHyperboloidIsOther) {
  QuadricCoefficients f;
  f << -1, -1, 1, 0, 0, 0, 0, 0, 0, -0.0001;  // z² - x² - y² = 1e-4
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 20; ++i) {
    const double x = 0.001 * i, y = 0.0005 * i;
    points.push_back({x, y, std::sqrt(1e-4 + x * x + y * y)});
  }
  EXPECT_EQ(canonical_form(f, points, 1e-6).type, QuadricType::other);
}

}  // namespace
}  // namespace quadgrasp
