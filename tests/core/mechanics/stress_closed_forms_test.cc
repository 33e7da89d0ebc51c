// The closed forms of e_n (DESIGN §1.5) against numerical integration of their
// pressure distributions, and the paper's printed forms against the correct ones.
#include <gtest/gtest.h>

#include <cmath>

#include "core/mechanics/pad_pressure.h"
#include "core/mechanics/stress_closed_forms.h"

namespace quadgrasp {
namespace {

// e_n of s = max(0, g) integrated on an n × n grid over [−a, a] × [−b, b].
double integrated_en(const std::function<double(double, double)>& g, double a, double b,
                     int n = 1500) {
  return integrate_pressure(sample_indentation(g, -a, a, -b, b, n, n)).e_n;
}

TEST(StressClosedForms, ParaboloidOfRevolutionMatchesIntegration) {
  const double b = 0.004;  // metres: a contact ellipse of a few millimetres
  for (double ratio : {1.0, 2.0, 4.0, 8.0}) {
    const double a = ratio * b;
    const auto g = [&](double x, double y) { return 1 - (x / a) * (x / a) - (y / b) * (y / b); };
    const double numeric = integrated_en(g, a, b);
    EXPECT_NEAR(en_paraboloid(a, b) / numeric, 1, 1e-3) << "a/b = " << ratio;
    EXPECT_DOUBLE_EQ(en_paraboloid(a, b), en_paraboloid(b, a));  // either order
  }
}

TEST(StressClosedForms, Eq10IsExactForACircleAnd1_28PercentHighAtAspect8) {
  EXPECT_NEAR(en_paraboloid_eq10(0.005, 0.005) / en_paraboloid(0.005, 0.005), 1, 1e-12);
  EXPECT_NEAR(en_paraboloid(0.005, 0.005), 8.0 / 15.0 * 0.005, 1e-15);  // circle: (8/15) a
  // a/b = 8: exact 2.779478 b, eq. (10) 2.815018 b, i.e. +1.2786 %.
  const double excess = en_paraboloid_eq10(0.008, 0.001) / en_paraboloid(0.008, 0.001) - 1;
  EXPECT_NEAR(excess, 0.012786, 1e-5);
  EXPECT_NEAR(en_paraboloid(0.008, 0.001), 2.7794782e-3, 1e-9);
}

TEST(StressClosedForms, CiocarlieIsExactOnlyForACircle) {
  EXPECT_NEAR(en_paraboloid_ciocarlie(0.004, 0.004) / en_paraboloid(0.004, 0.004), 1, 1e-12);
  // A line-like ellipse: sqrt(ab) misses the length (the paper's Fig. 9b).
  EXPECT_NEAR(en_paraboloid_ciocarlie(0.008, 0.001) / en_paraboloid(0.008, 0.001), 0.54273, 1e-4);
}

TEST(StressClosedForms, ParabolicCylinderMatchesIntegration) {
  // s = p(1 − (x/a)²) over |x| ≤ a, |y| ≤ b: a across the generatrix, b along it.
  for (const auto& [a, b] :
       {std::pair{0.01, 0.005}, {0.003, 0.011}, {0.006, 0.006}, {0.0077, 0.019}}) {
    const auto g = [a = a](double x, double) { return 1 - (x / a) * (x / a); };
    EXPECT_NEAR(en_parabolic_cylinder(a, b) / integrated_en(g, a, b), 1, 1e-3) << a << " x " << b;
  }
}

TEST(StressClosedForms, Eq12AsPrintedIsWrong) {
  const double a = 0.0077, b = 0.019, k = 10;
  // e_n is a length: scaling the contact by k scales it by k. The corrected form is
  // homogeneous of degree 1; the printed one (8a² instead of 8a⁵) is not.
  EXPECT_NEAR(en_parabolic_cylinder(k * a, k * b) / en_parabolic_cylinder(a, b), k, 1e-9 * k);
  EXPECT_GT(std::abs(en_parabolic_cylinder_eq12_as_printed(k * a, k * b) /
                         en_parabolic_cylinder_eq12_as_printed(a, b) -
                     k),
            1.0);
  // And at pad sizes it is off the integral by orders of magnitude.
  const auto g = [&](double x, double) { return 1 - (x / a) * (x / a); };
  const double numeric = integrated_en(g, a, b);
  EXPECT_NEAR(en_parabolic_cylinder(a, b) / numeric, 1, 1e-3);
  EXPECT_GT(en_parabolic_cylinder_eq12_as_printed(a, b) / numeric, 100);
  // The two agree only where a⁵ = a², at a = 1.
  EXPECT_NEAR(en_parabolic_cylinder_eq12_as_printed(1, 2), en_parabolic_cylinder(1, 2), 1e-12);
}

TEST(StressClosedForms, UniformRectangleMatchesIntegration) {
  for (const auto& [a, b] : {std::pair{0.011, 0.019}, {0.005, 0.005}, {0.002, 0.02}}) {
    const auto g = [](double, double) { return 1.0; };
    EXPECT_NEAR(en_uniform_rectangle(a, b) / integrated_en(g, a, b), 1, 1e-3) << a << " x " << b;
  }
  // A square's mean distance from its centre: (√2 + ln(1 + √2))/3 of the half side.
  EXPECT_NEAR(en_uniform_rectangle(1, 1), (std::sqrt(2.0) + std::log(1 + std::sqrt(2.0))) / 3,
              1e-12);
}

}  // namespace
}  // namespace quadgrasp
