#include "core/geometry/symmetric_eigen3.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace quadgrasp {
namespace {

// Eigen/src/Core/MathFunctionsImpl.h, positive_real_hypot (inputs finite here).
double eigen_hypot(double x, double y) {
  x = std::abs(x), y = std::abs(y);
  const double p = std::max(x, y);
  if (p == 0) return 0;
  const double qp = std::min(y, x) / p;
  return p * std::sqrt(1 + qp * qp);
}

// Eigen/src/Jacobi/Jacobi.h, JacobiRotation::makeGivens for a real scalar, without r.
void make_givens(double p, double q, double& c, double& s) {
  if (q == 0) {
    c = p < 0 ? -1 : 1;
    s = 0;
  } else if (p == 0) {
    c = 0;
    s = q < 0 ? 1 : -1;
  } else if (std::abs(p) > std::abs(q)) {
    const double t = q / p;
    double u = std::sqrt(1 + t * t);
    if (p < 0) u = -u;
    c = 1 / u;
    s = -t * c;
  } else {
    const double t = p / q;
    double u = std::sqrt(1 + t * t);
    if (q < 0) u = -u;
    s = -1 / u;
    c = -t * s;
  }
}

// Eigen/src/Eigenvalues/SelfAdjointEigenSolver.h, tridiagonal_qr_step; Q column-major.
void tridiagonal_qr_step(double* diag, double* subdiag, int start, int end, double* Q) {
  const double td = (diag[end - 1] - diag[end]) * 0.5;
  const double e = subdiag[end - 1];
  double mu = diag[end];
  if (td == 0) {
    mu -= std::abs(e);
  } else if (e != 0) {
    const double e2 = e * e;
    const double h = eigen_hypot(td, e);
    if (e2 == 0)
      mu -= e / ((td + (td > 0 ? h : -h)) / e);
    else
      mu -= e2 / (td + (td > 0 ? h : -h));
  }
  double x = diag[start] - mu;
  double z = subdiag[start];
  for (int k = start; k < end && z != 0; ++k) {
    double c, s;
    make_givens(x, z, c, s);
    const double sdk = s * diag[k] + c * subdiag[k];
    const double dkp1 = s * subdiag[k] + c * diag[k + 1];
    diag[k] = c * (c * diag[k] - s * subdiag[k]) - s * (c * subdiag[k] - s * diag[k + 1]);
    diag[k + 1] = s * sdk + c * dkp1;
    subdiag[k] = c * sdk - s * dkp1;
    if (k > start) subdiag[k - 1] = c * subdiag[k - 1] - s * z;
    x = subdiag[k];
    if (k < end - 1) {
      z = -s * subdiag[k + 1];
      subdiag[k + 1] = c * subdiag[k + 1];
    }
    // Q = Q G (MatrixBase::applyOnTheRight with the rotation's transpose, which
    // leaves Q alone for the identity: it would turn a -0 into +0).
    if (c == 1 && s == 0) continue;
    double* qk = Q + 3 * k;
    double* qk1 = qk + 3;
    for (int i = 0; i < 3; ++i) {
      const double xi = qk[i], yi = qk1[i];
      qk[i] = c * xi - s * yi;
      qk1[i] = s * xi + c * yi;
    }
  }
}

}  // namespace

SymmetricEigen3 symmetric_eigen3(const Eigen::Matrix3d& A) {
  SymmetricEigen3 out;
  if (!A.allFinite()) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A);
    out.values = es.eigenvalues();
    out.vectors = es.eigenvectors();
    return out;
  }
  // Scale the lower triangle into [-1, 1] (SelfAdjointEigenSolver::compute).
  double scale = 0;
  for (int j = 0; j < 3; ++j)
    for (int i = j; i < 3; ++i) scale = std::max(scale, std::abs(A(i, j)));
  if (scale == 0) scale = 1;
  const double m00 = A(0, 0) / scale, m10 = A(1, 0) / scale, m20 = A(2, 0) / scale,
               m11 = A(1, 1) / scale, m21 = A(2, 1) / scale, m22 = A(2, 2) / scale;

  // tridiagonalization_inplace_selector<MatrixType, 3, false>, Q extracted.
  double diag[3], subdiag[2];
  Eigen::Matrix3d& Q = out.vectors;
  diag[0] = m00;
  const double v1norm2 = m20 * m20;
  if (v1norm2 <= std::numeric_limits<double>::min()) {
    diag[1] = m11, diag[2] = m22;
    subdiag[0] = m10, subdiag[1] = m21;
    Q.setIdentity();
  } else {
    const double beta = std::sqrt(m10 * m10 + v1norm2);
    const double inv_beta = 1 / beta;
    const double m01 = m10 * inv_beta, m02 = m20 * inv_beta;
    const double q = 2 * m01 * m21 + m02 * (m22 - m11);
    diag[1] = m11 + m02 * q;
    diag[2] = m22 - m02 * q;
    subdiag[0] = beta;
    subdiag[1] = m21 - m01 * q;
    Q << 1, 0, 0, 0, m01, m02, 0, m02, -m01;
  }

  // computeFromTridiagonal_impl, n = 3, maxIterations = 30.
  const double consider_as_zero = std::numeric_limits<double>::min();
  const double precision_inv = 1 / std::numeric_limits<double>::epsilon();
  int end = 2, start = 0, iter = 0;
  while (end > 0) {
    for (int i = start; i < end; ++i) {
      if (std::abs(subdiag[i]) < consider_as_zero) {
        subdiag[i] = 0;
      } else {
        const double scaled_subdiag = precision_inv * subdiag[i];
        if (scaled_subdiag * scaled_subdiag <= (std::abs(diag[i]) + std::abs(diag[i + 1])))
          subdiag[i] = 0;
      }
    }
    while (end > 0 && subdiag[end - 1] == 0) end--;
    if (end <= 0) break;
    iter++;
    if (iter > 30 * 3) break;
    start = end - 1;
    while (start > 0 && subdiag[start - 1] != 0) start--;
    tridiagonal_qr_step(diag, subdiag, start, end, Q.data());
  }
  if (iter <= 30 * 3) {
    // Selection sort by the first smallest (DenseBase::minCoeff's index).
    for (int i = 0; i < 2; ++i) {
      int k = i;
      for (int j = i + 1; j < 3; ++j)
        if (diag[j] < diag[k]) k = j;
      if (k > i) {
        std::swap(diag[i], diag[k]);
        Q.col(i).swap(Q.col(k));
      }
    }
  }
  for (int i = 0; i < 3; ++i) out.values[i] = diag[i] * scale;
  return out;
}

}  // namespace quadgrasp
