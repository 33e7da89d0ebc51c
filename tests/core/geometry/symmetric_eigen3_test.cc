// symmetric_eigen3 against Eigen's SelfAdjointEigenSolver<Matrix3d>: every bit of
// every eigenvalue and eigenvector, on the kinds of matrix the plane fits meet.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "core/geometry/symmetric_eigen3.h"

namespace quadgrasp {
namespace {

bool same_bits(const Eigen::Matrix3d& A) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A);
  const SymmetricEigen3 ours = symmetric_eigen3(A);
  return std::memcmp(es.eigenvalues().data(), ours.values.data(), sizeof(double) * 3) == 0 &&
         std::memcmp(es.eigenvectors().data(), ours.vectors.data(), sizeof(double) * 9) == 0;
}

// The covariance of n points spread by `spread` along random axes (a zero spread makes
// the patch flat or a line, as most plane fits' patches nearly are).
Eigen::Matrix3d covariance(std::mt19937_64& rng, const Eigen::Vector3d& spread, int n) {
  const Eigen::Matrix3d R = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
  std::normal_distribution<double> normal;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p =
        R * Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).cwiseProduct(spread) +
        Eigen::Vector3d(0.3, -0.2, 0.1);
    mean += p / n;
    second += p * p.transpose() / n;
  }
  return second - mean * mean.transpose();
}

TEST(SymmetricEigen3, SameBitsAsEigenOnRandomSymmetricMatrices) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1, 1);
  int differing = 0;
  for (int i = 0; i < 100000; ++i) {
    Eigen::Matrix3d A;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c <= r; ++c) A(r, c) = A(c, r) = u(rng) * std::pow(10.0, (i % 13) - 8);
    differing += !same_bits(A);
  }
  EXPECT_EQ(differing, 0);
}

TEST(SymmetricEigen3, SameBitsAsEigenOnFlatThinAndRoundPatches) {
  std::srand(7);  // Quaterniond::UnitRandom draws from rand()
  std::mt19937_64 rng(7);
  const Eigen::Vector3d spreads[] = {{1, 1, 0},    {1, 0.5, 1e-6},  {1, 1e-9, 0}, {1, 1, 1},
                                     {1, 1, 1e-3}, {0.01, 0.01, 1}, {1, 0, 0}};
  int differing = 0;
  for (int i = 0; i < 20000; ++i)
    differing += !same_bits(covariance(rng, spreads[i % 7], 3 + i % 20));
  EXPECT_EQ(differing, 0);
}

TEST(SymmetricEigen3, SameBitsAsEigenOnDiagonalRepeatedAndTinyMatrices) {
  const double tiny = std::numeric_limits<double>::denorm_min();
  const Eigen::Matrix3d cases[] = {
      Eigen::Matrix3d::Zero(),
      Eigen::Matrix3d::Identity(),
      Eigen::Vector3d(3, 1, 2).asDiagonal(),
      Eigen::Vector3d(-1, 0, -0.0).asDiagonal(),
      (Eigen::Matrix3d() << 2, 1, 0, 1, 2, 0, 0, 0, 2).finished(),
      (Eigen::Matrix3d() << 1, 0, tiny, 0, 1, 0, tiny, 0, 1).finished(),
      (Eigen::Matrix3d() << 1, 1e-300, 1e-160, 1e-300, 1, 0, 1e-160, 0, 1).finished(),
      (Eigen::Matrix3d() << 1e-310, 1e-311, 0, 1e-311, 1e-310, 1e-312, 0, 1e-312, 0).finished(),
      (Eigen::Matrix3d() << 1, 1, 1, 1, 1, 1, 1, 1, 1).finished(),
  };
  for (const auto& A : cases) EXPECT_TRUE(same_bits(A)) << A;
}

}  // namespace
}  // namespace quadgrasp
