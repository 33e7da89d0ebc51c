// Eigen decomposition of a symmetric 3×3 matrix, bit for bit what Eigen 3.4's
// SelfAdjointEigenSolver<Matrix3d>::compute() returns (the iterative path, not
// computeDirect): scaling by the largest entry, Eigen's closed-form 3×3
// tridiagonalisation, Francis implicit QR steps with the Wilkinson shift, the same
// deflation test and the same selection sort, each with the same floating-point
// operations in the same order. Segmentation's plans depend on every bit of the plane
// fits, and a closed-form solver (computeDirect) changes them; this one is the same
// algorithm written for three fixed rows (Eigen's runs its rotations through
// dynamically sized maps), about a third of the time per plane fit.
//
// Matrices with a non-finite entry go to Eigen itself. symmetric_eigen3_test pins the
// equality on random, rank-deficient, diagonal and repeated-eigenvalue matrices; a
// change of Eigen version must pass it (or this falls back to Eigen). Pure function.
#pragma once

#include <Eigen/Core>

namespace quadgrasp {

struct SymmetricEigen3 {
  Eigen::Vector3d values = Eigen::Vector3d::Zero();       // ascending
  Eigen::Matrix3d vectors = Eigen::Matrix3d::Identity();  // column k belongs to values[k]
};

// Reads only the lower triangle of A, as Eigen does.
SymmetricEigen3 symmetric_eigen3(const Eigen::Matrix3d& A);

}  // namespace quadgrasp
