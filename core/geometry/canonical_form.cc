#include "core/geometry/canonical_form.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace quadgrasp {

std::string_view to_string(QuadricType type) {
  switch (type) {
    case QuadricType::ellipsoid:
      return "ellipsoid";
    case QuadricType::elliptic_cylinder:
      return "elliptic_cylinder";
    case QuadricType::one_sheet_hyperboloid:
      return "one_sheet_hyperboloid";
    case QuadricType::plane:
      return "plane";
    case QuadricType::other:
      return "other";
  }
  return "other";
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void set_extent(CanonicalForm& form, const std::vector<Eigen::Vector3d>& points) {
  form.extent_min.setConstant(std::numeric_limits<double>::infinity());
  form.extent_max.setConstant(-std::numeric_limits<double>::infinity());
  for (const auto& p : points) {
    const Eigen::Vector3d u = form.to_canonical(p);
    form.extent_min = form.extent_min.cwiseMin(u);
    form.extent_max = form.extent_max.cwiseMax(u);
  }
  if (points.empty()) form.extent_min.setZero(), form.extent_max.setZero();
}

// Rows of R_CO (and q) from the columns of R_cols in `order`, makes the frame right-handed, sets
// radii.
void arrange(CanonicalForm& form, const Eigen::Matrix3d& R_cols, const Eigen::Vector3d& q,
             const std::array<int, 3>& order, int flat_axis) {
  for (int r = 0; r < 3; ++r) {
    form.R_CO.row(r) = R_cols.col(order[r]).transpose();
    form.q[r] = order[r] == flat_axis ? 0.0 : q[order[r]];
    form.radii[r] = order[r] == flat_axis ? kNaN : 1.0 / std::sqrt(std::abs(q[order[r]]));
  }
  form.R_CO.row(2) = form.R_CO.row(0).cross(form.R_CO.row(1));
}

}  // namespace

CanonicalForm canonical_form(const QuadricCoefficients& f,
                             const std::vector<Eigen::Vector3d>& points, double rms_error_m) {
  CanonicalForm form;
  const Eigen::Matrix3d A = quadratic_part(f);
  const Eigen::Vector3d b = f.segment<3>(6);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A);
  const Eigen::Vector3d lambda = es.eigenvalues();
  const Eigen::Matrix3d R = es.eigenvectors();  // columns

  Eigen::Vector3d mu = Eigen::Vector3d::Zero();
  for (const auto& p : points) mu += p;
  if (!points.empty()) mu /= double(points.size());
  // f(mu + R u) = Σ λᵢuᵢ² + βᵢuᵢ + f(mu)
  const Eigen::Vector3d beta = R.transpose() * (2.0 * A * mu + b);
  const double f_mu = evaluate(f, mu);
  Eigen::Vector3d half_extent = Eigen::Vector3d::Zero(), size = Eigen::Vector3d::Zero();
  {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (const auto& p : points) {
      const Eigen::Vector3d u = R.transpose() * (p - mu);
      lo = lo.cwiseMin(u), hi = hi.cwiseMax(u);
    }
    if (!points.empty()) half_extent = (hi - lo) / 2, size = hi.cwiseMax(-lo);
  }
  const double lambda_max = lambda.cwiseAbs().maxCoeff();
  if (!(lambda_max > 0)) {
    form.center = mu;
    set_extent(form, points);
    return form;
  }

  // The flattest axis, and f's constant once the other two squares are completed.
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(lambda[i]) < std::abs(lambda[k])) k = i;
  Eigen::Vector3d u0 = Eigen::Vector3d::Zero();
  double f0_k = f_mu;
  for (int i = 0; i < 3; ++i)
    if (i != k) {
      u0[i] = -beta[i] / (2 * lambda[i]);
      f0_k -= beta[i] * beta[i] / (4 * lambda[i]);
    }

  // Cylinder test: over the patch (from u0_k = 0, its centroid), the k terms move f by
  // δf = |λ_k|e² + |β_k|e, i.e. the section's radius by about ρ δf / (2|f0|).
  const double e = size[k];
  double rho_min = 1e300;
  for (int i = 0; i < 3; ++i)
    if (i != k && lambda[i] * f0_k < 0) rho_min = std::min(rho_min, std::sqrt(-f0_k / lambda[i]));
  if (rho_min < 1e299 && std::abs(f0_k) > 0) {
    const double drift =
        rho_min * (std::abs(lambda[k]) * e * e + std::abs(beta[k]) * e) / (2 * std::abs(f0_k));
    if (drift <= std::max(rms_error_m, 1e-3 * rho_min)) {
      Eigen::Vector3d q = -lambda / f0_k;
      form.center = mu + R * u0;
      const int i0 = (k + 1) % 3, i1 = (k + 2) % 3;
      const bool both_positive = q[i0] > 0 && q[i1] > 0;
      form.type = both_positive ? QuadricType::elliptic_cylinder : QuadricType::other;
      // Decreasing radius = increasing q.
      std::array<int, 3> order =
          q[i0] <= q[i1] ? std::array<int, 3>{i0, i1, k} : std::array<int, 3>{i1, i0, k};
      arrange(form, R, q, order, k);
      set_extent(form, points);
      return form;
    }
  }

  // A proper centre: all three squares completed.
  u0[k] = -beta[k] / (2 * lambda[k]);
  const double f0 = f0_k - beta[k] * beta[k] / (4 * lambda[k]);
  form.center = mu + R * u0;
  const double patch_size = std::max(size.maxCoeff(), 1e-12);
  if (!std::isfinite(f0) || std::abs(f0) < 1e-6 * lambda_max * patch_size * patch_size) {
    // A cone or a pair of planes: no radii.
    form.type = QuadricType::other;
    arrange(form, R, Eigen::Vector3d::Zero(), {2, 1, 0}, -1);
    form.radii.setConstant(kNaN);
    set_extent(form, points);
    return form;
  }
  const Eigen::Vector3d q = -lambda / f0;
  const int positives = (q.array() > 0).count();
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int a, int c) { return q[a] < q[c]; });
  if (positives == 3) {
    form.type = QuadricType::ellipsoid;  // increasing q = decreasing radius
  } else if (positives == 2) {
    form.type = QuadricType::one_sheet_hyperboloid;
    // order[0] is the negative one: move it last, the positive two by decreasing radius.
    order = {order[1], order[2], order[0]};
    std::sort(order.begin(), order.begin() + 2, [&](int a, int c) { return q[a] < q[c]; });
  } else {
    form.type = QuadricType::other;
  }
  arrange(form, R, q, order, -1);
  set_extent(form, points);
  return form;
}

CanonicalForm plane_canonical_form(const Eigen::Vector3d& centroid_O, const Eigen::Matrix3d& R_OF,
                                   const std::vector<Eigen::Vector3d>& points) {
  CanonicalForm form;
  form.type = QuadricType::plane;
  form.center = centroid_O;
  form.R_CO = R_OF.transpose();
  form.R_CO.row(2) = form.R_CO.row(0).cross(form.R_CO.row(1));
  form.q.setZero();
  form.radii.setConstant(kNaN);
  set_extent(form, points);
  return form;
}

}  // namespace quadgrasp
