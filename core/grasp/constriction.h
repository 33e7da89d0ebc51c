// Constrictions between two adjacent quadric clusters (the paper's §IV-D, made exact;
// DESIGN §1.4).
//
// 1. The common cutting plane (CCP): the plane through the shared boundary points'
//    centroid, normal along their covariance's least eigenvector.
// 2. Each quadric cut by the CCP is a conic in that plane; both must be ellipses.
// 3. Shifting the plane by half the pad width towards each quadric's own side, each
//    section grows (s₁ < s₁′ and s₂ < s₂′) exactly when the boundary is a constriction.
// 4. The ellipse axes of each section give the approach and closing directions.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "core/geometry/quadric_fit.h"

namespace quadgrasp {

struct Plane {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // a point of the plane, in O, metres
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, in O
};

// Least-squares plane through points (nullopt for fewer than 3 or collinear points).
std::optional<Plane> fit_common_cutting_plane(const std::vector<Eigen::Vector3d>& points);

// The section of the quadric f = 0 by a plane.
struct PlaneSection {
  bool ellipse = false;                              // a real, non-degenerate ellipse
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // the ellipse's, in O, metres
  Eigen::Vector3d axis_major = Eigen::Vector3d::UnitX(),
                  axis_minor = Eigen::Vector3d::UnitY();  // unit, in the plane
  double radius_major = 0, radius_minor = 0;              // metres
  double area = 0;                                        // m², π r₁ r₂
};
PlaneSection plane_section(const QuadricCoefficients& f_O, const Plane& plane);

// Steps 2 and 3 for quadrics a and b on either side of the CCP (`a_side` = +1 when a
// lies on the side the CCP normal points to). shift_m = half the pad width.
struct ConstrictionCheck {
  bool constriction = false;
  PlaneSection section_a, section_b;
};
ConstrictionCheck check_constriction(const QuadricCoefficients& f_a, const QuadricCoefficients& f_b,
                                     const Plane& ccp, int a_side, double shift_m);

}  // namespace quadgrasp
