// The common cutting plane and the constriction check (core/constriction.h, DESIGN
// §1.4, the paper's §IV-D) on quadrics with closed-form answers, each in its own frame
// and after a rigid motion (the check must not depend on where the object stands).
#include <gtest/gtest.h>
#include <numbers>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "core/geometry/quadric_fit.h"
#include "core/grasp/constriction.h"

namespace quadgrasp {
namespace {

// f_O(x) = f_L(X_OL⁻¹ x) for f_L = xᵀ A x + bᵀ x + c given in a local frame L.
QuadricCoefficients posed_quadric(const Eigen::Matrix3d& A_L, const Eigen::Vector3d& b_L,
                                  double c_L, const Eigen::Isometry3d& X_OL) {
  const Eigen::Matrix3d R = X_OL.linear();
  const Eigen::Vector3d t = X_OL.translation();
  const Eigen::Matrix3d A = R * A_L * R.transpose();
  const Eigen::Vector3d b = R * b_L - 2 * A * t;
  const double c = t.dot(A * t) - b_L.dot(R.transpose() * t) + c_L;
  QuadricCoefficients f;
  f << A(0, 0), A(1, 1), A(2, 2), 2 * A(0, 1), 2 * A(1, 2), 2 * A(0, 2), b.x(), b.y(), b.z(), c;
  return f / f.norm();
}

// |x - centre|² = r², centre on the local z axis.
QuadricCoefficients sphere(double r, double center_z, const Eigen::Isometry3d& X_OL) {
  const Eigen::Vector3d c(0, 0, center_z);
  return posed_quadric(Eigen::Matrix3d::Identity(), -2 * c, c.squaredNorm() - r * r, X_OL);
}
// x² + y² = r², axis the local z axis.
QuadricCoefficients cylinder(double r, const Eigen::Isometry3d& X_OL) {
  return posed_quadric(Eigen::Vector3d(1, 1, 0).asDiagonal(), Eigen::Vector3d::Zero(), -r * r,
                       X_OL);
}
// x² + y² = (r0 + k z)²: radius r0 at z = 0, growing by k per metre of z.
QuadricCoefficients cone(double r0, double k, const Eigen::Isometry3d& X_OL) {
  return posed_quadric(Eigen::Vector3d(1, 1, -k * k).asDiagonal(),
                       Eigen::Vector3d(0, 0, -2 * r0 * k), -r0 * r0, X_OL);
}
// x²/a² + y²/a² - z²/c² = 1.
QuadricCoefficients hyperboloid(double a, double c, const Eigen::Isometry3d& X_OL) {
  return posed_quadric(Eigen::Vector3d(1 / (a * a), 1 / (a * a), -1 / (c * c)).asDiagonal(),
                       Eigen::Vector3d::Zero(), -1, X_OL);
}

// The plane z_L = z in O, normal +z_L.
Plane local_plane(double z, const Eigen::Isometry3d& X_OL) {
  return {X_OL * Eigen::Vector3d(0, 0, z), X_OL.linear() * Eigen::Vector3d::UnitZ()};
}

std::vector<std::pair<std::string, Eigen::Isometry3d>> constriction_poses() {
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.linear() =
      Eigen::AngleAxisd(1.3, Eigen::Vector3d(0.3, -0.8, 0.5).normalized()).toRotationMatrix();
  moved.translation() = Eigen::Vector3d(0.21, -0.37, 0.45);
  return {{"identity", Eigen::Isometry3d::Identity()}, {"moved", moved}};
}

class Constriction : public ::testing::TestWithParam<int> {
 protected:
  Eigen::Isometry3d X_OL() const { return constriction_poses()[GetParam()].second; }
};
INSTANTIATE_TEST_SUITE_P(Poses, Constriction, ::testing::Values(0, 1),
                         [](const auto& info) { return constriction_poses()[info.param].first; });

constexpr double kPadHalfWidth = 0.011;  // the default 22 mm pad

TEST_P(Constriction, CcpOfACircleOfPointsIsItsPlaneThroughItsCentre) {
  const Eigen::Isometry3d X = X_OL();
  std::vector<Eigen::Vector3d> circle;
  for (int i = 0; i < 24; ++i) {
    const double t = 2 * std::numbers::pi * i / 24;
    circle.push_back(X * Eigen::Vector3d(0.017 * std::cos(t), 0.017 * std::sin(t), 0.03));
  }
  const auto ccp = fit_common_cutting_plane(circle);
  ASSERT_TRUE(ccp);
  EXPECT_LT((ccp->point - X * Eigen::Vector3d(0, 0, 0.03)).norm(), 1e-12);
  EXPECT_NEAR(std::abs(ccp->normal.dot(X.linear() * Eigen::Vector3d::UnitZ())), 1.0, 1e-12);
  EXPECT_NEAR(ccp->normal.norm(), 1.0, 1e-12);
}

TEST(Constriction, CcpNeedsThreePointsThatAreNotCollinear) {
  EXPECT_FALSE(fit_common_cutting_plane({}));
  EXPECT_FALSE(fit_common_cutting_plane({{0, 0, 0}, {1, 0, 0}}));
  EXPECT_FALSE(
      fit_common_cutting_plane({{0, 0, 0}, {0.01, 0.01, 0}, {0.02, 0.02, 0}, {0.05, 0.05, 0}}));
  EXPECT_TRUE(fit_common_cutting_plane({{0, 0, 0}, {0.01, 0, 0}, {0, 0.01, 0}}));
}

TEST_P(Constriction, EllipsoidCutThroughItsCentreGivesItsTwoRadiiAlongItsAxes) {
  const Eigen::Isometry3d X = X_OL();
  const QuadricCoefficients f = posed_quadric(
      Eigen::Vector3d(1 / (0.05 * 0.05), 1 / (0.03 * 0.03), 1 / (0.02 * 0.02)).asDiagonal(),
      Eigen::Vector3d::Zero(), -1, X);
  const PlaneSection s = plane_section(f, local_plane(0, X));
  ASSERT_TRUE(s.ellipse);
  EXPECT_NEAR(s.radius_major, 0.05, 1e-9);
  EXPECT_NEAR(s.radius_minor, 0.03, 1e-9);
  EXPECT_NEAR(s.area, std::numbers::pi * 0.05 * 0.03, 1e-12);
  EXPECT_LT((s.center - X.translation()).norm(), 1e-9);
  EXPECT_NEAR(std::abs(s.axis_major.dot(X.linear().col(0))), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(s.axis_minor.dot(X.linear().col(1))), 1.0, 1e-9);
  // Off-centre: z = 0.01 leaves sqrt(1 - 1/4) of each radius.
  const PlaneSection up = plane_section(f, local_plane(0.01, X));
  ASSERT_TRUE(up.ellipse);
  EXPECT_NEAR(up.radius_major, 0.05 * std::sqrt(0.75), 1e-9);
  EXPECT_NEAR(up.radius_minor, 0.03 * std::sqrt(0.75), 1e-9);
}

// Two spheres, r₁ at the origin and r₂ at height d (|r₁ − r₂| < d < r₁ + r₂), meet in
// the circle at z₀ = (d² + r₁² − r₂²) / 2d of radius ρ = sqrt(r₁² − z₀²). When each
// centre lies on its own side of that plane (0 < z₀ < d), moving the plane towards
// either sphere's centre widens its section: a constriction.
TEST_P(Constriction, FusedSpheresCreaseIsAConstrictionAtTheClosedFormPlane) {
  const Eigen::Isometry3d X = X_OL();
  const double r1 = 0.035, r2 = 0.026, d = 0.05;  // make_snowman's proportions
  const double z0 = (d * d + r1 * r1 - r2 * r2) / (2 * d), rho = std::sqrt(r1 * r1 - z0 * z0);
  ASSERT_GT(z0, 0);
  ASSERT_LT(z0, d);
  // The crease circle's points, as the boundary between the two clusters gives them.
  std::vector<Eigen::Vector3d> crease;
  for (int i = 0; i < 32; ++i) {
    const double t = 2 * std::numbers::pi * (i + 0.3) / 32;
    crease.push_back(X * Eigen::Vector3d(rho * std::cos(t), rho * std::sin(t), z0));
  }
  const auto ccp = fit_common_cutting_plane(crease);
  ASSERT_TRUE(ccp);
  EXPECT_LT((ccp->point - X * Eigen::Vector3d(0, 0, z0)).norm(), 1e-12) << "z0 = " << z0;
  const Eigen::Vector3d up_O = X.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::abs(ccp->normal.dot(up_O)), 1.0, 1e-12);

  const QuadricCoefficients lower = sphere(r1, 0, X), upper = sphere(r2, d, X);
  const int upper_side = ccp->normal.dot(up_O) > 0 ? 1 : -1;  // the upper sphere's side of the CCP
  const ConstrictionCheck check = check_constriction(upper, lower, *ccp, upper_side, kPadHalfWidth);
  ASSERT_TRUE(check.section_a.ellipse);
  ASSERT_TRUE(check.section_b.ellipse);
  for (const PlaneSection* s : {&check.section_a, &check.section_b}) {
    EXPECT_NEAR(s->radius_major, rho, 1e-9);  // both sections are the crease circle
    EXPECT_NEAR(s->radius_minor, rho, 1e-9);
    EXPECT_NEAR(s->area, std::numbers::pi * rho * rho, 1e-12);
    EXPECT_LT((s->center - X * Eigen::Vector3d(0, 0, z0)).norm(), 1e-9);
    EXPECT_NEAR(s->axis_major.dot(ccp->normal), 0, 1e-12);
    EXPECT_NEAR(s->axis_minor.dot(ccp->normal), 0, 1e-12);
    EXPECT_NEAR(s->axis_major.dot(s->axis_minor), 0, 1e-12);
  }
  EXPECT_TRUE(check.constriction);
  // s′ on each side, closed form: the shifted planes cut the spheres in wider circles.
  const PlaneSection a2 = plane_section(upper, local_plane(z0 + kPadHalfWidth, X));
  const PlaneSection b2 = plane_section(lower, local_plane(z0 - kPadHalfWidth, X));
  EXPECT_NEAR(a2.area, std::numbers::pi * (r2 * r2 - std::pow(d - z0 - kPadHalfWidth, 2)), 1e-12);
  EXPECT_NEAR(b2.area, std::numbers::pi * (r1 * r1 - std::pow(z0 - kPadHalfWidth, 2)), 1e-12);
  EXPECT_GT(a2.area, std::numbers::pi * rho * rho);
  EXPECT_GT(b2.area, std::numbers::pi * rho * rho);

  // Told the wrong sides, each shift moves into the other sphere: its section shrinks.
  EXPECT_FALSE(check_constriction(upper, lower, *ccp, -upper_side, kPadHalfWidth).constriction);
}

TEST_P(Constriction, HyperboloidWaistIsAConstrictionOfItself) {
  const Eigen::Isometry3d X = X_OL();
  const QuadricCoefficients f = hyperboloid(0.02, 0.03, X);
  const ConstrictionCheck check = check_constriction(f, f, local_plane(0, X), 1, kPadHalfWidth);
  ASSERT_TRUE(check.section_a.ellipse);
  EXPECT_NEAR(check.section_a.radius_major, 0.02, 1e-9);
  EXPECT_TRUE(check.constriction);
  // Away from the waist, one shift narrows the section: no constriction there.
  EXPECT_FALSE(check_constriction(f, f, local_plane(0.02, X), 1, kPadHalfWidth).constriction);
}

// A cylinder (radius R, z < 0) meeting a cone that widens above it (radius R + k z):
// at the CCP z = 0 both sections are the circle of radius R. Shifted by s into the cone
// its section grows to π (R + k s)², but the cylinder's stays π R² whatever the shift:
// s₂ < s₂′ fails, so it is not a constriction (a funnel on a pipe narrows nowhere).
// With a cone narrowing above (a bottle's shoulder) its section shrinks as well.
TEST_P(Constriction, CylinderMeetingAConeIsNotAConstriction) {
  const Eigen::Isometry3d X = X_OL();
  const double R = 0.03, k = std::tan(30 * std::numbers::pi / 180);
  const QuadricCoefficients pipe = cylinder(R, X);
  for (double slope : {k, -k}) {
    const QuadricCoefficients funnel = cone(R, slope, X);
    const ConstrictionCheck check =
        check_constriction(funnel, pipe, local_plane(0, X), 1, kPadHalfWidth);
    ASSERT_TRUE(check.section_a.ellipse) << "slope " << slope;
    ASSERT_TRUE(check.section_b.ellipse) << "slope " << slope;
    EXPECT_NEAR(check.section_a.radius_major, R, 1e-9);
    EXPECT_NEAR(check.section_b.radius_major, R, 1e-9);
    const PlaneSection in_cone = plane_section(funnel, local_plane(kPadHalfWidth, X));
    const PlaneSection in_pipe = plane_section(pipe, local_plane(-kPadHalfWidth, X));
    EXPECT_NEAR(in_cone.area, std::numbers::pi * std::pow(R + slope * kPadHalfWidth, 2), 1e-12)
        << "slope " << slope;
    EXPECT_NEAR(in_pipe.area, std::numbers::pi * R * R, 1e-12);
    EXPECT_FALSE(check.constriction) << "slope " << slope;
  }
}

TEST_P(Constriction, CylinderMeetingAWiderCylinderIsNotAConstriction) {
  // A step: neither section changes with the shift.
  const Eigen::Isometry3d X = X_OL();
  const ConstrictionCheck check =
      check_constriction(cylinder(0.04, X), cylinder(0.02, X), local_plane(0, X), 1, kPadHalfWidth);
  EXPECT_FALSE(check.constriction);
}

// A small sphere whose centre lies below the crease plane (z₀ > d) is a knob on the
// big one: moving the plane up, towards the knob's side, shrinks the knob's section.
TEST_P(Constriction, KnobOnASphereIsRefusedByTheGrowthTestNotTheEllipseTest) {
  const Eigen::Isometry3d X = X_OL();
  const double r1 = 0.04, r2 = 0.02, d = 0.03;
  const double z0 = (d * d + r1 * r1 - r2 * r2) / (2 * d), rho = std::sqrt(r1 * r1 - z0 * z0);
  ASSERT_GT(z0, d);
  const ConstrictionCheck check =
      check_constriction(sphere(r2, d, X), sphere(r1, 0, X), local_plane(z0, X), 1, kPadHalfWidth);
  ASSERT_TRUE(check.section_a.ellipse);
  ASSERT_TRUE(check.section_b.ellipse);
  EXPECT_NEAR(check.section_a.radius_major, rho, 1e-9);
  EXPECT_NEAR(check.section_b.radius_major, rho, 1e-9);
  EXPECT_FALSE(check.constriction);
}

TEST_P(Constriction, APlaneThatMissesAQuadricOrCutsAHyperbolaIsRefused) {
  const Eigen::Isometry3d X = X_OL();
  // The plane z = 0.05 misses a sphere of radius 0.03 at the origin.
  EXPECT_FALSE(plane_section(sphere(0.03, 0, X), local_plane(0.05, X)).ellipse);
  const ConstrictionCheck missing = check_constriction(sphere(0.03, 0, X), sphere(0.03, 0.1, X),
                                                       local_plane(0.05, X), -1, kPadHalfWidth);
  EXPECT_FALSE(missing.constriction);
  // A plane through a hyperboloid's axis cuts it in a hyperbola.
  const Plane along_axis{X.translation(), X.linear() * Eigen::Vector3d::UnitX()};
  EXPECT_FALSE(plane_section(hyperboloid(0.02, 0.03, X), along_axis).ellipse);
}

// The verdicts must not depend on where the object stands: equal sections (a cylinder's,
// at every shift) computed in a tilted frame differ by round-off, and that must not
// read as growth.
TEST(Constriction, CylinderVerdictsHoldInTwoHundredRandomPoses) {
  std::srand(20240611);
  int step = 0, funnel = 0, crease = 0;
  for (int i = 0; i < 200; ++i) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    X.translation() = 0.5 * Eigen::Vector3d::Random();
    step += check_constriction(cylinder(0.04, X), cylinder(0.02, X), local_plane(0, X), 1,
                               kPadHalfWidth)
                .constriction;
    funnel += check_constriction(cone(0.03, 0.5, X), cylinder(0.03, X), local_plane(0, X), 1,
                                 kPadHalfWidth)
                  .constriction;
    const double z0 = (0.05 * 0.05 + 0.035 * 0.035 - 0.026 * 0.026) / (2 * 0.05);
    crease += check_constriction(sphere(0.026, 0.05, X), sphere(0.035, 0, X), local_plane(z0, X), 1,
                                 kPadHalfWidth)
                  .constriction;
  }
  EXPECT_EQ(step, 0) << "of 200 poses, a step between two cylinders called a constriction";
  EXPECT_EQ(funnel, 0) << "of 200 poses, a cylinder meeting a widening cone called a constriction";
  EXPECT_EQ(crease, 200) << "of 200 poses, the fused spheres' crease found a constriction";
}

}  // namespace
}  // namespace quadgrasp
