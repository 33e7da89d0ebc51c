#include "core/geometry/quadric_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/geometry/symmetric_eigen3.h"

namespace quadgrasp {
namespace {

using Mat9 = Eigen::Matrix<double, 9, 9>;

// Reduce M a = λ N a (constant eliminated) to a standard symmetric problem
// L⁻¹ S L⁻ᵀ b = λ b with N = L Lᵀ; returns false when the patch is too small.
struct ReducedProblem {
  Mat9 C;
  Eigen::LLT<Mat9> llt;
  Eigen::Matrix<double, 9, 1> m_c;  // coupling of the constant term
  double area = 0;
};

bool reduce(const QuadricMoments& moments, ReducedProblem& out) {
  out.area = moments.area();
  if (!(out.area > 0)) return false;
  const Eigen::Matrix<double, 10, 10> M = moment_matrix(moments);
  Mat9 N = gradient_matrix(moments);
  out.m_c = M.block<9, 1>(0, 9);
  Mat9 S = M.topLeftCorner<9, 9>() - out.m_c * out.m_c.transpose() / out.area;
  // N is singular for a flat patch (the squared plane has zero gradient on it); a
  // tiny ridge keeps the Cholesky factor finite, and flat patches are judged by
  // their plane fit anyway.
  N.diagonal().array() += 1e-10 * N.trace() / 9.0;
  out.llt.compute(N);
  if (out.llt.info() != Eigen::Success) return false;
  Mat9 X = out.llt.matrixL().solve(S);
  out.C = out.llt.matrixL().solve(X.transpose());
  return true;
}

// The patch's mean position and mean of x xᵀ (area-normalised), from its moments.
void mean_moments(const QuadricMoments& moments, Eigen::Vector3d& mean, Eigen::Matrix3d& second) {
  const double area = moments.area();
  auto m = [&](int a, int b, int c) { return moments.m[monomial_index(a, b, c)] / area; };
  mean = {m(1, 0, 0), m(0, 1, 0), m(0, 0, 1)};
  second << m(2, 0, 0), m(1, 1, 0), m(1, 0, 1),  //
      m(1, 1, 0), m(0, 2, 0), m(0, 1, 1),        //
      m(1, 0, 1), m(0, 1, 1), m(0, 0, 2);
}

}  // namespace

double quadric_fit_error_sq(const QuadricMoments& moments) {
  ReducedProblem r;
  if (!reduce(moments, r)) return 0;
  Eigen::SelfAdjointEigenSolver<Mat9> es(r.C, Eigen::EigenvaluesOnly);
  return std::max(0.0, es.eigenvalues()[0]);
}

QuadricFit fit_quadric(const QuadricMoments& moments) {
  QuadricFit fit;
  ReducedProblem r;
  if (!reduce(moments, r)) return fit;
  Eigen::SelfAdjointEigenSolver<Mat9> es(r.C);
  fit.mean_sq_distance = std::max(0.0, es.eigenvalues()[0]);
  Eigen::Matrix<double, 9, 1> a = r.llt.matrixU().solve(es.eigenvectors().col(0));
  fit.coefficients.head<9>() = a;
  fit.coefficients[9] = -r.m_c.dot(a) / r.area;
  fit.coefficients.normalize();
  return fit;
}

PlaneFit fit_plane(const QuadricMoments& moments) {
  PlaneFit fit;
  const double area = moments.area();
  if (!(area > 0)) return fit;
  Eigen::Matrix3d cov;
  mean_moments(moments, fit.centroid, cov);
  cov -= fit.centroid * fit.centroid.transpose();
  // Eigen's iterative solver to the bit (computeDirect would change the plans).
  const SymmetricEigen3 es = symmetric_eigen3(cov);
  // Ascending; report by decreasing spread, normal last.
  for (int k = 0; k < 3; ++k) {
    fit.R_NF.col(k) = es.vectors.col(2 - k);
    fit.variances[k] = std::max(0.0, es.values[2 - k]);
  }
  if (fit.R_NF.determinant() < 0) fit.R_NF.col(1) = -fit.R_NF.col(1);
  fit.mean_sq_distance = fit.variances[2];
  return fit;
}

double plane_fit_error_sq(const QuadricMoments& moments) {
  const double area = moments.area();
  if (!(area > 0)) return 0;
  Eigen::Vector3d mu;
  Eigen::Matrix3d cov;
  mean_moments(moments, mu, cov);
  cov -= mu * mu.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov, Eigen::EigenvaluesOnly);
  return std::max(0.0, es.eigenvalues()[0]);
}

double residual_sq(const QuadricFit& fit, const QuadricMoments& part) {
  const auto& a = fit.coefficients;
  const double num = a.dot(moment_matrix(part) * a);
  const double den = a.head<9>().dot(gradient_matrix(part) * a.head<9>());
  return den > 0 ? std::max(0.0, num / den) : 0.0;
}

double residual_sq(const PlaneFit& fit, const QuadricMoments& part) {
  const double area = part.area();
  if (!(area > 0)) return 0;
  const Eigen::Vector3d n = fit.R_NF.col(2);
  Eigen::Vector3d mu;
  Eigen::Matrix3d second;
  mean_moments(part, mu, second);
  // E[(n·(x - c))²] = nᵀE[xxᵀ]n - 2 (n·c)(n·μ) + (n·c)²
  const double nc = n.dot(fit.centroid);
  return std::max(0.0, n.dot(second * n) - 2 * nc * n.dot(mu) + nc * nc);
}

QuadricCoefficients to_object_frame(const QuadricCoefficients& f_N, const NormalizedFrame& frame) {
  // f_N(y) = yᵀA y + bᵀy + c with y = (x - x_c)/s.
  const Eigen::Matrix3d A = quadratic_part(f_N);
  const Eigen::Vector3d b = f_N.segment<3>(6);
  const double s = frame.scale;
  const Eigen::Vector3d& xc = frame.center;
  const Eigen::Matrix3d A_O = A / (s * s);
  const Eigen::Vector3d b_O = -2.0 * A_O * xc + b / s;
  const double c_O = xc.dot(A_O * xc) - b.dot(xc) / s + f_N[9];
  QuadricCoefficients f;
  f << A_O(0, 0), A_O(1, 1), A_O(2, 2), 2 * A_O(0, 1), 2 * A_O(1, 2), 2 * A_O(0, 2), b_O, c_O;
  return f / f.norm();
}

Eigen::Matrix3d quadratic_part(const QuadricCoefficients& f) {
  Eigen::Matrix3d A;
  A << f[0], f[3] / 2, f[5] / 2,  //
      f[3] / 2, f[1], f[4] / 2,   //
      f[5] / 2, f[4] / 2, f[2];
  return A;
}

double evaluate(const QuadricCoefficients& f, const Eigen::Vector3d& p) {
  const double x = p.x(), y = p.y(), z = p.z();
  return f[0] * x * x + f[1] * y * y + f[2] * z * z + f[3] * x * y + f[4] * y * z + f[5] * z * x +
         f[6] * x + f[7] * y + f[8] * z + f[9];
}

Eigen::Vector3d gradient(const QuadricCoefficients& f, const Eigen::Vector3d& p) {
  const double x = p.x(), y = p.y(), z = p.z();
  return {2 * f[0] * x + f[3] * y + f[5] * z + f[6], 2 * f[1] * y + f[3] * x + f[4] * z + f[7],
          2 * f[2] * z + f[4] * y + f[5] * x + f[8]};
}

}  // namespace quadgrasp
