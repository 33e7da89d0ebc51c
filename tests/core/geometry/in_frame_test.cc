// in_frame() against the product it writes out: R_OP.transpose() * v to the bit, for
// random rotations and vectors from micrometres to kilometres (the refit's reach test
// relies on it for plans byte for byte the same as before it).
#include "core/geometry/in_frame.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <random>

namespace quadgrasp {
namespace {

// Eigen's product where the compiler cannot see through it.
[[gnu::noinline]] Eigen::Vector3d eigen_product(const Eigen::Matrix3d& R_PO,
                                                const Eigen::Vector3d& v) {
  return R_PO * v;
}

TEST(InFrame, IsEigensProductToTheBit) {
  std::mt19937 random(3);
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> exponent(-6, 3);
  int differ = 0;
  constexpr int kTrials = 200'000;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Matrix3d R_OP =
        Eigen::Quaterniond(n01(random), n01(random), n01(random), n01(random))
            .normalized()
            .toRotationMatrix();
    const Eigen::Vector3d v =
        std::pow(10.0, exponent(random)) * Eigen::Vector3d(n01(random), n01(random), n01(random));
    const Eigen::Matrix3d R_PO = R_OP.transpose();
    const Eigen::Vector3d ours = in_frame(R_OP, v), eigens = eigen_product(R_PO, v);
    differ += std::memcmp(ours.data(), eigens.data(), sizeof(double) * 3) != 0;
  }
  EXPECT_EQ(differ, 0) << "of " << kTrials;
}

// Not vacuous: summing z like x and y differs from Eigen's in about a third of cases.
TEST(InFrame, AnotherGroupingOfTheSumsWouldShow) {
  std::mt19937 random(4);
  std::normal_distribution<double> n01;
  int differ = 0;
  for (int trial = 0; trial < 10'000; ++trial) {
    const Eigen::Matrix3d R_OP =
        Eigen::Quaterniond(n01(random), n01(random), n01(random), n01(random))
            .normalized()
            .toRotationMatrix();
    const Eigen::Vector3d v(n01(random), n01(random), n01(random));
    const Eigen::Vector3d z = R_OP.col(2);
    const double left = z.x() * v.x() + z.y() * v.y() + z.z() * v.z();
    differ += left != in_frame(R_OP, v).z();
  }
  EXPECT_GT(differ, 1'000);
}

}  // namespace
}  // namespace quadgrasp
