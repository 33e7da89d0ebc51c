#include "core/geometry/outline_rectangle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace quadgrasp {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

// The rectangle along the angle a, by projecting every point (the reference).
double area_at(const std::vector<Eigen::Vector2d>& p, double a) {
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (const Eigen::Vector2d& q : p) {
    const double s[2] = {std::cos(a) * q.x() + std::sin(a) * q.y(),
                         -std::sin(a) * q.x() + std::cos(a) * q.y()};
    for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], s[k]), hi[k] = std::max(hi[k], s[k]);
  }
  return (hi[0] - lo[0]) * (hi[1] - lo[1]);
}

std::vector<Eigen::Vector2d> rectangle(double w, double h, double angle, int per_side) {
  std::vector<Eigen::Vector2d> out;
  const Eigen::Rotation2Dd R(angle);
  for (int i = 0; i <= per_side; ++i)
    for (int j = 0; j <= per_side; ++j)  // the whole grid: interior points too
      out.push_back(
          R * Eigen::Vector2d(w * (double(i) / per_side - 0.5), h * (double(j) / per_side - 0.5)));
  return out;
}

TEST(OutlineRectangle, ARotatedSquareOrRectangleGivesItsSides) {
  for (const double degrees : {0.0, 10.0, 30.0, 45.0, -20.0, 80.0, 135.0})
    for (const auto& [w, h] : {std::pair{0.05, 0.05}, std::pair{0.19, 0.07}}) {
      const auto r = outline_rectangle(rectangle(w, h, degrees * kDegree, 4));
      ASSERT_TRUE(r) << degrees;
      // The angle modulo 90°, folded into (−45°, 45°].
      double expected = std::remainder(degrees, 90.0);
      if (expected <= -45) expected += 90;
      EXPECT_NEAR(r->angle / kDegree, expected, 1e-9) << degrees << " " << w << " x " << h;
      EXPECT_NEAR(r->area, w * h, 1e-12);
      EXPECT_NEAR(r->axis_area, area_at(rectangle(w, h, degrees * kDegree, 4), 0), 1e-15);
    }
}

// Against the reference swept every 0.01°: never larger than it (the hull's edges hold
// the exact minimum), and not smaller by more than the sweep's step can miss.
TEST(OutlineRectangle, IsTheSmallestRectangleOfRandomPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Eigen::Vector2d> p(3 + trial % 40);
    for (auto& q : p) q = Eigen::Vector2d(2 * u(rng), 0.5 * u(rng)) + Eigen::Vector2d(3, -1);
    const auto r = outline_rectangle(p);
    ASSERT_TRUE(r);
    double swept = 1e300;
    for (int k = 0; k < 9000; ++k) swept = std::min(swept, area_at(p, k * 0.01 * kDegree));
    EXPECT_LE(r->area, swept + 1e-12) << trial;
    EXPECT_GT(r->area, swept * (1 - 1e-3)) << trial;
    EXPECT_NEAR(r->area, area_at(p, r->angle), 1e-12);
    EXPECT_GT(r->angle, -std::numbers::pi / 4);
    EXPECT_LE(r->angle, std::numbers::pi / 4);
  }
}

TEST(OutlineRectangle, NoneForPointsOnALineOrACircleOfManyCorners) {
  EXPECT_FALSE(outline_rectangle({{0, 0}, {1, 1}, {2, 2}, {3, 3}}));
  EXPECT_FALSE(outline_rectangle({{0, 0}, {1, 0}}));
  std::vector<Eigen::Vector2d> circle;
  for (int k = 0; k < 300; ++k)
    circle.emplace_back(std::cos(2 * std::numbers::pi * k / 300),
                        std::sin(2 * std::numbers::pi * k / 300));
  EXPECT_FALSE(outline_rectangle(circle));
  EXPECT_TRUE(outline_rectangle(circle, 300));
}

}  // namespace
}  // namespace quadgrasp
