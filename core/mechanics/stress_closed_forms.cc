#include "core/mechanics/stress_closed_forms.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace quadgrasp {

double en_paraboloid(double a_m, double b_m) {
  const double a = std::max(a_m, b_m), b = std::min(a_m, b_m);
  // std::comp_ellint_2 takes the modulus k, not the parameter m = k².
  const double k = std::sqrt(std::max(0.0, 1 - (b * b) / (a * a)));
  return 16 * a * std::comp_ellint_2(k) / (15 * std::numbers::pi);
}

double en_paraboloid_eq10(double a_m, double b_m) {
  const double pi = std::numbers::pi;
  return 8 / (15 * pi) * std::sqrt(4 * (a_m - b_m) * (a_m - b_m) + pi * pi * a_m * b_m);
}

double en_paraboloid_ciocarlie(double a_m, double b_m) {
  return 8.0 / 15.0 * std::sqrt(a_m * b_m);
}

double en_parabolic_cylinder(double a_m, double b_m) {
  const double a = a_m, b = b_m, r = std::sqrt(a * a + b * b);
  return (a * b * (22 * a * a - 3 * b * b) * r + 8 * std::pow(a, 5) * std::log((b + r) / a) +
          b * b * b * (20 * a * a + 3 * b * b) * std::log((a + r) / b)) /
         (80 * a * a * a * b);
}

double en_parabolic_cylinder_eq12_as_printed(double a_m, double b_m) {
  const double a = a_m, b = b_m, r = std::sqrt(a * a + b * b);
  return (a * b * (22 * a * a - 3 * b * b) * r + 8 * a * a * std::log((b + r) / a) +
          b * b * b * (20 * a * a + 3 * b * b) * std::log((a + r) / b)) /
         (80 * a * a * a * b);
}

double en_uniform_rectangle(double a_m, double b_m) {
  const double a = a_m, b = b_m, d = std::sqrt(a * a + b * b);
  return (2 * a * b * d + a * a * a * std::log((b + d) / a) + b * b * b * std::log((a + d) / b)) /
         (6 * a * b);
}

}  // namespace quadgrasp
