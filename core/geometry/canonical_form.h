// Canonical form of a fitted quadric: type, centre, principal axes, q, radii, extent.
//
// With f = xᵀAx + bᵀx + c and A = R Λ Rᵀ, the surface in canonical coordinates
// u = R_CO·(x - center) reads q₁u₁² + q₂u₂² + q₃u₃² = 1 (DESIGN §1.3, the paper's
// eq. 2). The types and the order of the axes in the output:
//   ellipsoid              + + +   by decreasing radius
//   elliptic_cylinder      + + 0   z_C = cylinder axis
//   one_sheet_hyperboloid  + + −   z_C = hyperboloid axis, waist at u₃ = 0
//   plane                  (from the plane fit) z_C = normal
//   other                  two-sheet, cone, paraboloid, hyperbolic cylinder, ...
//
// "q ≈ 0" is decided by geometry, not by a bare eigenvalue ratio: along the flattest
// axis the surface is a cylinder when, over the patch's own extent, it departs from
// the cylinder by less than the fit's rms error (or 0.1 % of the radius). A mild
// waist that is clearly deeper than the fit's noise stays a hyperboloid. For a
// cylinder the centre is put on the axis nearest the patch's centroid.
//
// The canonical frame C: origin at the centre, axes x_C, y_C, z_C in that order,
// right-handed. R_CO holds them as rows (the answer's `axes`, rows: DESIGN §3), so
// u = R_CO (p_OQ − p_OC) are a point's canonical coordinates. The extent is the min and max of the
// patch's vertices in canonical coordinates (metres). Pure function.
#pragma once

#include <Eigen/Core>
#include <string_view>
#include <vector>

#include "core/geometry/quadric_fit.h"

namespace quadgrasp {

enum class QuadricType { ellipsoid, elliptic_cylinder, one_sheet_hyperboloid, plane, other };
std::string_view to_string(QuadricType type);

struct CanonicalForm {
  QuadricType type = QuadricType::other;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();    // p_OC: C's origin in O, metres
  Eigen::Matrix3d R_CO = Eigen::Matrix3d::Identity();  // rows: x_C, y_C, z_C in O
  Eigen::Vector3d q = Eigen::Vector3d::Zero();         // 1/m²; 0 where flat
  Eigen::Vector3d radii =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());  // m; NaN where q ≈ 0
  Eigen::Vector3d extent_min = Eigen::Vector3d::Zero();  // canonical coordinates, m
  Eigen::Vector3d extent_max = Eigen::Vector3d::Zero();

  Eigen::Vector3d to_canonical(const Eigen::Vector3d& p_OQ) const { return R_CO * (p_OQ - center); }
};

// f in object coordinates (metres); points = the patch's vertices (metres);
// rms_error_m = the fit's rms error, the noise floor for the cylinder test.
CanonicalForm canonical_form(const QuadricCoefficients& f_O,
                             const std::vector<Eigen::Vector3d>& points, double rms_error_m);

// The canonical form of a plane fit: its centroid and its frame F (R_OF: columns x_F,
// y_F, z_F = the normal) in object coordinates.
CanonicalForm plane_canonical_form(const Eigen::Vector3d& centroid_O, const Eigen::Matrix3d& R_OF,
                                   const std::vector<Eigen::Vector3d>& points);

}  // namespace quadgrasp
