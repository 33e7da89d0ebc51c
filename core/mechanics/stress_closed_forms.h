// Closed forms of the eccentricity e_n = ∫∫ r s / ∫∫ s (metres, r from the centre of
// pressure) for the Winkler pressure distributions that have one (DESIGN §1.5, the
// paper's §V-C). Each is checked against numerical integration in
// tests/stress_closed_forms_test.cc; where the paper's printed form is wrong, both the
// printed and the correct one are here, so the tests can pin the difference.
//
// All lengths in metres; every function is homogeneous of degree 1 in its lengths
// (except the misprinted eq. 12). Pure functions; arguments must be positive.
#pragma once

namespace quadgrasp {

// Paraboloid of revolution s = p(1 − (x/a)² − (y/b)²) over its ellipse (the paper's
// eq. 9). Exact: e_n = 16 a E(m) / (15 π), m = 1 − b²/a² with a ≥ b (the arguments
// may come in either order), E the complete elliptic integral of the second kind.
double en_paraboloid(double a_m, double b_m);
// The paper's eq. (10): (8/(15π)) sqrt(4(a − b)² + π² a b), an ellipse-perimeter
// approximation of the exact form. Exact at a = b, 1.28 % high at a/b = 8.
double en_paraboloid_eq10(double a_m, double b_m);
// Ciocarlie et al.'s (8/15) sqrt(a b): exact only for a circle.
double en_paraboloid_ciocarlie(double a_m, double b_m);

// Parabolic cylinder s = p(1 − (x/a)²) over |x| ≤ a, |y| ≤ b (a = the pressed
// half-width across the cylinder's generatrix, b = the half-length along it). The
// paper's eq. (12) with its misprint corrected (middle term 8a⁵ log((b + r)/a),
// r = sqrt(a² + b²)):
//   e_n = [a b (22a² − 3b²) r + 8a⁵ ln((b + r)/a) + b³ (20a² + 3b²) ln((a + r)/b)] / (80 a³ b)
double en_parabolic_cylinder(double a_m, double b_m);
// Eq. (12) exactly as printed (8a² in the middle term): not even dimensionally
// consistent. Kept only so the tests can show it is wrong.
double en_parabolic_cylinder_eq12_as_printed(double a_m, double b_m);

// Uniform pressure on the rectangle |x| ≤ a, |y| ≤ b (a flat face pressed fully):
// the mean distance from the centre, (2ab·d + a³ ln((b + d)/a) + b³ ln((a + d)/b)) / (6ab),
// d = sqrt(a² + b²).
double en_uniform_rectangle(double a_m, double b_m);

}  // namespace quadgrasp
