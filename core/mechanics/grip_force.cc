// The smallest grip force with which two soft contacts hold a load.
//
// Model. The gripper squeezes with grip force N. The pads' normal forces are
// N_1 = N + Δ and N_2 = N − Δ with |Δ| ≤ N and Δ free: a rigid parallel gripper lets
// one pad press harder to carry the load's component along the closing axis, so N is
// the mean normal force, what the gripper squeezes with. Contact i (point p_i, unit
// inward push n_i, torsional eccentricity e_i) also carries a tangential force f_i ⊥ n_i
// and a torsional moment τ_i about n_i, limited by the soft-finger ellipsoid
//     (|f_i| / (μ N_i))² + (τ_i / (μ N_i e_i))² ≤ 1
// (the paper's eq. 5; the elliptic limit surface of Howe and Cutkosky, "Practical
// force-motion models for sliding manipulation", IJRR 15(6), 1996). The object is in
// equilibrium under the contacts and the load F through p_cm:
//     Σ_i (N_i n_i + f_i) + F = 0,
//     Σ_i (p_i × (N_i n_i + f_i) + τ_i n_i) + p_cm × F = 0.
// required_grip_force() is the smallest N for which some (Δ, f_1, f_2, τ_1, τ_2)
// satisfies all of this: a grasping-force optimisation in the sense of Buss, Hashimoto
// and Moore ("Dextrous hand grasping force optimization", IEEE TRA 12(3), 1996), posed
// as a second-order cone program as in Lobo, Vandenberghe, Boyd and Lebret
// ("Applications of second-order cone programming", Linear Algebra Appl. 284, 1998) and
// Boyd and Wegbreit ("Fast computation of optimal contact forces", IEEE TRO 23(6),
// 2007), with the squeeze of a two-pad gripper as the objective.
//
// What is solved. Divide every force by N: δ = Δ/N, u_i = f_i/N, t_i = τ_i/(N e_i) and
// s = |F|/N. The ellipsoid becomes ‖(u_i, t_i)‖ ≤ μ (1 ± δ), a second-order cone, and
// equilibrium becomes A z = −c − s ŵ, linear in z = (δ, u_1, u_2, t_1, t_2) ∈ R⁷ and s
// (c: the squeeze's own wrench, ŵ: the load's wrench per newton; moments are taken about
// the contacts' midpoint and divided by their half distance, so every column of A is of
// order one). The feasible set of (z, s) is convex, and the answer is N = |F| / s_max.
// A is 6 × 7 of rank 6 for any two contacts that make a grasp (6 × 6 or 6 × 5 of full
// column rank without the t_i of point contacts), so z = z_c + s z_w + y v (particular
// solutions from a rank-revealing QR; v spans A's null space, for antipodal pads the
// split of the torque about the axis between them, and is 0 when A has none): the
// problem is two-dimensional, maximise s over (y, s). For a fixed s each cone is an interval of y,
// exactly from one quadratic (cone_interval below), so feasibility of s is whether two
// intervals meet. Feasible s form an interval [0, s_max] (the set is convex and
// contains s = 0, see below), so s_max is found by bisection: halving from the bound
// s ≤ 2 √(1 + μ²) (what the two cones can push at all) down to the first feasible s,
// then bisection on log s until the bracket is within a factor 1 + 1e-9. The N returned
// is the feasible end of the bracket: at most 1e-9 (relative) above the exact minimum,
// never below it. About 35 feasibility tests of a few dozen flops each, after one
// pivoted QR of the 7 × 6 Aᵀ: 2-3 µs a call (tests/bench/stability_bench, on a busy
// 2-core machine).
//
// What counts as not holding (+infinity):
// - the squeeze alone cannot be balanced (s = 0 infeasible: the pads' normals are
//   further apart than the friction allows). Such a pair may still hold the load in a
//   window of forces (the load pressing the object into the pads), but squeezing harder
//   would lose it; that is not a grasp a robot can be told "at least N" for;
// - the load has a component the contacts cannot produce at all (outside the range of
//   A, e.g. a torque about the axis with e_1 = e_2 = 0);
// - s_max below 1e-30 of the bound (an astronomically large force);
// - degenerate geometry where the free family is more than one-dimensional (coincident
//   contact points and the like): not a grasp.
// An eccentricity below 1e-9 of the contacts' half distance is a point contact (its
// torsion variable is dropped, so τ_i = 0).
#include "core/mechanics/grip_force.h"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace quadgrasp {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Interval {
  double lo = -kInfinity, hi = kInfinity;
};

// {y : ‖a + y g‖ ≤ p + y r}: convex, so an interval (possibly empty, lo > hi, or
// unbounded). It is the part of {q(y) = ‖a + y g‖² − (p + y r)² ≤ 0} on the half line
// p + y r ≥ 0; q's other part (‖a + y g‖ ≤ −(p + y r)) lies on the other side.
Interval cone_interval(const Eigen::Vector3d& a, const Eigen::Vector3d& g, double p, double r) {
  Interval out;
  if (r > 0)
    out.lo = -p / r;
  else if (r < 0)
    out.hi = -p / r;
  else if (p < 0)
    return {kInfinity, -kInfinity};
  const double qa = g.squaredNorm() - r * r, qb = a.dot(g) - p * r, qc = a.squaredNorm() - p * p;
  const double disc = qb * qb - qa * qc;
  if (qa != 0 && disc > 0) {
    // Roots without cancellation: qq / qa and qc / qq.
    const double qq = -(qb + std::copysign(std::sqrt(disc), qb));
    const double y1 = qq / qa, y2 = qc / qq;
    const double lo = std::min(y1, y2), hi = std::max(y1, y2);
    if (qa > 0) {  // q ≤ 0 between the roots
      out.lo = std::max(out.lo, lo);
      out.hi = std::min(out.hi, hi);
    } else if (r > 0) {  // q ≤ 0 outside them; the cone is the ray towards +∞
      out.lo = std::max(out.lo, hi);
    } else {
      out.hi = std::min(out.hi, lo);
    }
  } else if (qa > 0) {  // q ≥ 0 everywhere: at most a touching point
    if (disc < 0) return {kInfinity, -kInfinity};
    const double y = -qb / qa;
    out.lo = std::max(out.lo, y);
    out.hi = std::min(out.hi, y);
  } else if (qa == 0) {  // q linear: 2 qb y + qc ≤ 0
    if (qb > 0)
      out.hi = std::min(out.hi, -qc / (2 * qb));
    else if (qb < 0)
      out.lo = std::max(out.lo, -qc / (2 * qb));
    else if (qc > 0)
      return {kInfinity, -kInfinity};
  }
  // qa < 0 with disc ≤ 0: q ≤ 0 everywhere, the cone is the whole half line.
  return out;
}

// One contact's cone along the family z = z_c + s z_w + y v: ‖α + s β + y γ‖ ≤
// p0 + s p1 + y r.
struct ConeAlongFamily {
  Eigen::Vector3d alpha = Eigen::Vector3d::Zero(), beta = Eigen::Vector3d::Zero(),
                  gamma = Eigen::Vector3d::Zero();
  double p0 = 0, p1 = 0, r = 0;
  Interval at(double s) const { return cone_interval(alpha + s * beta, gamma, p0 + s * p1, r); }
};

// Two unit vectors completing n to an orthonormal frame.
void tangent_basis(const Eigen::Vector3d& n, Eigen::Vector3d& t1, Eigen::Vector3d& t2) {
  t1 = n.unitOrthogonal();
  t2 = n.cross(t1);
}

}  // namespace

double required_grip_force(const SoftContact& a, const SoftContact& b, double friction,
                           const GripLoad& load) {
  auto valid = [](const SoftContact& c) {
    return c.p_OC.allFinite() && c.push_direction_O.allFinite() && c.push_direction_O.norm() > 0 &&
           c.e_n_m >= 0 && std::isfinite(c.e_n_m);
  };
  if (!(friction >= 0) || !std::isfinite(friction) || !load.force_O.allFinite() ||
      !load.p_OOcm.allFinite() || !valid(a) || !valid(b))
    throw std::invalid_argument(
        "required_grip_force: a negative or non-finite input, or a zero push direction");
  const SoftContact* contact[2] = {&a, &b};
  const Eigen::Vector3d p_OP = (a.p_OC + b.p_OC) / 2;                   // the moment reference P
  const double length = std::max((b.p_OC - a.p_OC).norm() / 2, 1e-12);  // moments / length
  const double load_n = load.force_O.norm();

  // Columns: δ, u_1 (2), u_2 (2), then t_i for the contacts with torsion.
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 7> A(6, 7);
  Eigen::Matrix<double, 6, 1> c = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Vector3d n[2], r[2], t1[2], t2[2];
  int torsion_column[2] = {-1, -1};
  int cols = 5;
  for (int i = 0; i < 2; ++i) {
    n[i] = contact[i]->push_direction_O.normalized();
    r[i] = (contact[i]->p_OC - p_OP) / length;
    tangent_basis(n[i], t1[i], t2[i]);
    A.col(1 + 2 * i) << t1[i], r[i].cross(t1[i]);
    A.col(2 + 2 * i) << t2[i], r[i].cross(t2[i]);
    c.head<3>() += n[i];
    c.tail<3>() += r[i].cross(n[i]);
    if (contact[i]->e_n_m > 1e-9 * length) {
      torsion_column[i] = cols;
      A.col(cols) << Eigen::Vector3d::Zero(), (contact[i]->e_n_m / length) * n[i];
      ++cols;
    }
  }
  A.col(0) << n[0] - n[1], r[0].cross(n[0]) - r[1].cross(n[1]);
  A.conservativeResize(6, cols);
  Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();  // load per newton
  if (load_n > 0) {
    const Eigen::Vector3d f_hat = load.force_O / load_n;
    w << f_hat, ((load.p_OOcm - p_OP) / length).cross(f_hat);
  }

  // A rank-revealing QR of Aᵀ = Q R Pᵀ (column pivoting): A z = b reads Rᵀ (Qᵀ z) = Pᵀ b,
  // triangular in the first `rank` entries of Qᵀ z; the remaining rows of Pᵀ b must then
  // agree (b in A's range), and Q's last columns span A's null space. Five times faster
  // than an SVD of A here, and as reliable for the rank of a 6 × 7 matrix.
  using Vec7 = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 7, 1>;
  Eigen::ColPivHouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, 6, 0, 7, 6>> qr(A.transpose());
  qr.setThreshold(1e-10);
  const int rank = static_cast<int>(qr.rank());
  if (cols - rank > 1) return kInfinity;
  Eigen::Matrix<double, 6, 2> rhs;
  rhs << -c, -w;
  const Eigen::Matrix<double, 6, 2> b_perm = qr.colsPermutation().transpose() * rhs;
  const auto R = qr.matrixQR().topRows(rank);
  const Eigen::Matrix<double, Eigen::Dynamic, 2, 0, 6, 2> y =
      R.leftCols(rank).triangularView<Eigen::Upper>().transpose().solve(b_perm.topRows(rank));
  // A wrench outside A's range cannot be made by the contacts at any force.
  const Eigen::Matrix<double, Eigen::Dynamic, 2, 0, 6, 2> residual =
      R.rightCols(6 - rank).transpose() * y - b_perm.bottomRows(6 - rank);
  if (residual.col(0).norm() > 1e-9 * std::max(1.0, c.norm()) ||
      residual.col(1).norm() > 1e-9 * std::max(1.0, w.norm()))
    return kInfinity;
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 7, 7> Q = qr.householderQ();
  const Vec7 z_c = Q.leftCols(rank) * y.col(0), z_w = Q.leftCols(rank) * y.col(1);
  Vec7 v = Vec7::Zero(cols);
  if (cols > rank) v = Q.col(rank);

  ConeAlongFamily cone[2];
  for (int i = 0; i < 2; ++i) {
    const double sign = i == 0 ? 1 : -1;  // N_1 = N (1 + δ), N_2 = N (1 − δ)
    auto pick = [&](const auto& z) {
      Eigen::Vector3d out(z(1 + 2 * i), z(2 + 2 * i), 0);
      if (torsion_column[i] >= 0) out.z() = z(torsion_column[i]);
      return out;
    };
    cone[i].alpha = pick(z_c);
    cone[i].beta = pick(z_w);
    cone[i].gamma = pick(v);
    cone[i].p0 = friction * (1 + sign * z_c(0));
    cone[i].p1 = friction * sign * z_w(0);
    cone[i].r = friction * sign * v(0);
  }
  auto feasible = [&](double s) {
    const Interval i0 = cone[0].at(s), i1 = cone[1].at(s);
    return std::max(i0.lo, i1.lo) <= std::min(i0.hi, i1.hi);
  };

  if (!feasible(0)) return kInfinity;  // the squeeze alone slips
  if (load_n == 0) return 0;
  // s = |F| / N ≤ |Σ contact forces| / N ≤ (N_1 + N_2) √(1 + μ²) / N.
  double hi = 2 * std::sqrt(1 + friction * friction) * (1 + 1e-12);
  if (feasible(hi)) return load_n / hi;
  double lo = hi / 2;
  while (!feasible(lo)) {
    hi = lo;
    lo /= 2;
    if (lo < 1e-30) return kInfinity;
  }
  while (hi > lo * (1 + 1e-9)) {
    const double mid = std::sqrt(lo * hi);
    (feasible(mid) ? lo : hi) = mid;
  }
  return load_n / lo;
}

}  // namespace quadgrasp
