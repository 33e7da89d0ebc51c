// Least-squares fits of a plane and of a general quadric to a patch's moments.
//
// Quadric: Taubin's method, minimise ∫ f² / ∫ |∇f|² over f = a·p (DESIGN §1.2), a
// generalised eigenproblem M a = λ N a. The constant term has zero gradient, so it is
// eliminated first (Schur complement of M): a 9×9 problem. The smallest eigenvalue λ
// approximates the mean squared distance of the patch to the surface (first-order
// distance f/|∇f|), so sqrt(λ) is the patch's rms error.
//
// Plane: the patch's area-weighted covariance; the smallest eigenvalue is the exact
// mean squared distance to the best plane.
//
// Both work in the moments' normalized coordinates; the errors returned are in those
// units too (multiply by NormalizedFrame::scale for metres). Pure functions.
#pragma once

#include <Eigen/Core>

#include "core/geometry/quadric_moments.h"

namespace quadgrasp {

using QuadricCoefficients =
    Eigen::Matrix<double, 10, 1>;  // over p = [x², y², z², xy, yz, zx, x, y, z, 1]

struct QuadricFit {
  QuadricCoefficients coefficients = QuadricCoefficients::Zero();  // unit norm
  double mean_sq_distance = 0;
};

// The plane's principal frame F: origin at the centroid, axes by decreasing spread,
// z_F the normal. In the moments' normalized frame N, which is O shifted and scaled
// (never turned), so R_NF is also R_OF.
struct PlaneFit {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();   // p_NFo
  Eigen::Matrix3d R_NF = Eigen::Matrix3d::Identity();   // columns: F's axes; col 2 = normal
  Eigen::Vector3d variances = Eigen::Vector3d::Zero();  // along each axis
  double mean_sq_distance = 0;                          // = variances[2]
};

QuadricFit fit_quadric(const QuadricMoments& moments);
// The same λ as fit_quadric without the eigenvectors: the merge cost's hot path.
double quadric_fit_error_sq(const QuadricMoments& moments);

PlaneFit fit_plane(const QuadricMoments& moments);
double plane_fit_error_sq(const QuadricMoments& moments);

// Mean squared (first-order) distance of a part of a patch to a surface fitted to the
// whole: how badly the whole's fit serves that part.
double residual_sq(const QuadricFit& fit, const QuadricMoments& part);
double residual_sq(const PlaneFit& fit, const QuadricMoments& part);

// Coefficients of the same surface in object coordinates: f_O(x) = f_N((x - c) / s).
QuadricCoefficients to_object_frame(const QuadricCoefficients& f_N, const NormalizedFrame& frame);

// f = xᵀA x + bᵀx + c: the symmetric A of the quadratic terms.
Eigen::Matrix3d quadratic_part(const QuadricCoefficients& f);

double evaluate(const QuadricCoefficients& f, const Eigen::Vector3d& p);
Eigen::Vector3d gradient(const QuadricCoefficients& f, const Eigen::Vector3d& p);

}  // namespace quadgrasp
