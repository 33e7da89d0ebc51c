// Scores: the stability index and the soft-contact Ferrari-Canny epsilon.
#include <gtest/gtest.h>

#include "core/mechanics/stability.h"
#include "core/shapes/mesh_generators.h"

namespace quadgrasp {
namespace {

std::vector<SoftContact> antipodal_pinch(double radius, double e_n) {
  return {{{radius, 0, 0}, {-1, 0, 0}, e_n}, {{-radius, 0, 0}, {1, 0, 0}, e_n}};
}

TEST(Stability, IndexIsFrictionTimesTheSumOfEccentricities) {
  EXPECT_DOUBLE_EQ(stability_index(0.5, 0.004, 0.006), 0.005);
}

TEST(Stability, SoftPinchThroughTheCentreIsForceClosure) {
  const double mu = 0.5, e_n = 0.005, r = 0.04;
  const double eps = ferrari_canny_epsilon(antipodal_pinch(r, e_n), mu, Eigen::Vector3d::Zero(), r);
  EXPECT_GT(eps, 0.0);
  // Its weakest direction is the twist about the grasp axis: no sampled wrench has a
  // torque about x beyond μ e_n per unit normal force (|d_z| ≤ 1 on the limit surface),
  // so the ball inside the wrench space is at most μ e_n / r (scaled torque) in radius.
  EXPECT_LE(eps, mu * e_n / r);
  std::printf("epsilon %.5f; twist bound %.5f\n", eps, mu * e_n / r);
}

TEST(Stability, EpsilonIsDimensionlessScalingTheGraspLeavesItUnchanged) {
  // Twice the size everywhere (contact offsets, e_n, torque scale): the same wrenches.
  const double small =
      ferrari_canny_epsilon(antipodal_pinch(0.04, 0.005), 0.5, Eigen::Vector3d::Zero(), 0.04);
  const double large =
      ferrari_canny_epsilon(antipodal_pinch(0.08, 0.010), 0.5, Eigen::Vector3d::Zero(), 0.08);
  EXPECT_NEAR(large, small, 1e-12);
  // Torques not divided by the scale would make a larger object score differently.
  EXPECT_LT(ferrari_canny_epsilon(antipodal_pinch(0.04, 0.005), 0.5, Eigen::Vector3d::Zero(), 0.08),
            small);
}

TEST(Stability, PointContactsCannotResistTwistAboutTheGraspAxis) {
  EXPECT_EQ(ferrari_canny_epsilon(antipodal_pinch(0.04, 0.0), 0.5, Eigen::Vector3d::Zero(), 0.04),
            0.0);
}

TEST(Stability, LargerTorsionalEccentricityNeverLowersEpsilon) {
  double previous = 0;
  for (double e_n : {0.001, 0.003, 0.006, 0.012}) {
    const double eps =
        ferrari_canny_epsilon(antipodal_pinch(0.04, e_n), 0.5, Eigen::Vector3d::Zero(), 0.04);
    EXPECT_GE(eps, previous - 1e-12);
    EXPECT_LE(eps, 0.5 * e_n / 0.04) << "above the twist the pads can resist, e_n " << e_n;
    previous = eps;
  }
}

TEST(Stability, OneContactOrTwoPushingTheSameWayIsNotForceClosure) {
  auto contacts = antipodal_pinch(0.04, 0.005);
  EXPECT_EQ(ferrari_canny_epsilon({contacts[0]}, 0.5, Eigen::Vector3d::Zero(), 0.04), 0.0);
  contacts[1].push_direction_O =
      contacts[0].push_direction_O;  // both pads push towards -x: nothing holds it back
  EXPECT_EQ(ferrari_canny_epsilon(contacts, 0.5, Eigen::Vector3d::Zero(), 0.04), 0.0);
}

TEST(Stability, MassPropertiesOfASphereAndAnOffsetBox) {
  const auto sphere = mass_properties(make_sphere(0.04));
  EXPECT_LT(sphere.p_OOcm.norm(), 1e-6);
  EXPECT_NEAR(sphere.max_radius_m, 0.04, 1e-6);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  const auto box = mass_properties(transformed(make_box({0.06, 0.04, 0.1}), X));
  EXPECT_LT((box.p_OOcm - X.translation()).norm(), 1e-9);
  EXPECT_NEAR(box.max_radius_m, 0.5 * std::sqrt(0.06 * 0.06 + 0.04 * 0.04 + 0.1 * 0.1), 1e-9);
}

// The centroid is found about the mesh's own box, not the origin: 1 km away, signed
// tetrahedra about the origin are ~1e9 m³ each and cancel to the bottle's ~1e-3 m³.
TEST(Stability, MassPropertiesDoNotDependOnWhereTheMeshSits) {
  const Mesh bottle = make_pet_bottle(2.0);
  const auto here = mass_properties(bottle);
  for (const double d : {100.0, 1000.0, -1e4}) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(d, d, d);
    const auto there = mass_properties(transformed(bottle, X));
    EXPECT_LT((there.p_OOcm - X.translation() - here.p_OOcm).norm(), 1e-9) << d;
    EXPECT_NEAR(there.max_radius_m, here.max_radius_m, 1e-9) << d;
  }
}

}  // namespace
}  // namespace quadgrasp
