#include "core/grasp/constriction.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace quadgrasp {

std::optional<Plane> fit_common_cutting_plane(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 3) return std::nullopt;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= double(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  // Collinear points (two non-zero eigenvalues missing) span no plane.
  if (!(es.eigenvalues()[1] > 1e-12 * es.eigenvalues()[2])) return std::nullopt;
  return Plane{mean, es.eigenvectors().col(0)};
}

PlaneSection plane_section(const QuadricCoefficients& f, const Plane& plane) {
  PlaneSection out;
  const Eigen::Vector3d e1 = plane.normal.unitOrthogonal(), e2 = plane.normal.cross(e1);
  const Eigen::Matrix3d A = quadratic_part(f);
  const Eigen::Vector3d b = f.segment<3>(6);
  Eigen::Matrix<double, 3, 2> E;
  E << e1, e2;
  // f(u + E s) = sᵀ Q s + gᵀ s + f(u)
  const Eigen::Matrix2d Q = E.transpose() * A * E;
  const Eigen::Vector2d g = E.transpose() * (2 * A * plane.point + b);
  const double f_u = evaluate(f, plane.point);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(Q);
  const Eigen::Vector2d lambda = es.eigenvalues();
  const double scale = lambda.cwiseAbs().maxCoeff();
  if (!(scale > 0) || lambda[0] * lambda[1] <= 1e-9 * scale * scale) return out;  // not definite
  const Eigen::Vector2d s0 = -0.5 * Q.ldlt().solve(g);
  const double f_c = f_u + 0.5 * g.dot(s0);  // f at the conic's centre
  // Real ellipse: -f_c has the sign of the (common) eigenvalue sign.
  if (!(-f_c * lambda[0] > 0)) return out;
  const double r0 = std::sqrt(-f_c / lambda[0]), r1 = std::sqrt(-f_c / lambda[1]);
  out.ellipse = true;
  out.center = plane.point + E * s0;
  const Eigen::Vector3d a0 = E * es.eigenvectors().col(0), a1 = E * es.eigenvectors().col(1);
  if (r0 >= r1) {
    out.axis_major = a0.normalized(), out.axis_minor = a1.normalized(), out.radius_major = r0,
    out.radius_minor = r1;
  } else {
    out.axis_major = a1.normalized(), out.axis_minor = a0.normalized(), out.radius_major = r1,
    out.radius_minor = r0;
  }
  out.area = std::numbers::pi * r0 * r1;
  return out;
}

ConstrictionCheck check_constriction(const QuadricCoefficients& f_a, const QuadricCoefficients& f_b,
                                     const Plane& ccp, int a_side, double shift_m) {
  ConstrictionCheck out;
  out.section_a = plane_section(f_a, ccp);
  out.section_b = plane_section(f_b, ccp);
  if (!out.section_a.ellipse || !out.section_b.ellipse) return out;
  const Plane towards_a{ccp.point + a_side * shift_m * ccp.normal, ccp.normal};
  const Plane towards_b{ccp.point - a_side * shift_m * ccp.normal, ccp.normal};
  const PlaneSection a2 = plane_section(f_a, towards_a), b2 = plane_section(f_b, towards_b);
  // "Grows" means by more than round-off: a cylinder's sections are equal at every shift,
  // and a strict < on two equal areas computed in a tilted frame said yes about a third
  // of the time (tests/constriction_test.cc, CylinderMeetingAConeIsNotAConstriction...).
  constexpr double kRoundOff = 1e-9;  // relative
  auto grows = [](double s, double s_shifted) { return s_shifted > s * (1 + kRoundOff); };
  out.constriction = a2.ellipse && b2.ellipse && grows(out.section_a.area, a2.area) &&
                     grows(out.section_b.area, b2.area);
  return out;
}

}  // namespace quadgrasp
