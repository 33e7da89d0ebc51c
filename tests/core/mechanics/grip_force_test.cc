// The grip force a load needs: closed forms of the soft-contact model, and the solver
// against a brute-force search over the load's split between the two contacts.
#include "core/mechanics/grip_force.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <random>

namespace quadgrasp {
namespace {

constexpr double kG = 9.81;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Pads on the x axis at ±half_width: contact a at −x pushes +x, b at +x pushes −x.
std::pair<SoftContact, SoftContact> pinch_on_x(double half_width, double e_a, double e_b) {
  return {{{-half_width, 0, 0}, {1, 0, 0}, e_a}, {{half_width, 0, 0}, {-1, 0, 0}, e_b}};
}

GripLoad weight(double mass_kg, const Eigen::Vector3d& p_OOcm) {
  return {Eigen::Vector3d(0, 0, -mass_kg * kG), p_OOcm};
}

// The same grasp seen from another frame: every point and direction moved by X.
double required_in_frame(const Eigen::Isometry3d& X, SoftContact a, SoftContact b, double mu,
                         GripLoad load) {
  for (SoftContact* c : {&a, &b}) {
    c->p_OC = X * c->p_OC;
    c->push_direction_O = X.linear() * c->push_direction_O;
  }
  load.force_O = X.linear() * load.force_O;
  load.p_OOcm = X * load.p_OOcm;
  return required_grip_force(a, b, mu, load);
}

TEST(GripForce, WeightOnTheVerticalThroughTheAxisMidpointNeedsMgOver2Mu) {
  const auto [a, b] = pinch_on_x(0.03, 0.004, 0.006);
  const double m = 0.35, mu = 0.5;
  // The centre of mass anywhere on the vertical through the pads' midpoint.
  for (const double h : {0.0, 0.05, -0.12}) {
    EXPECT_NEAR(required_grip_force(a, b, mu, weight(m, {0, 0, h})), m * kG / (2 * mu),
                1e-6 * m * kG / (2 * mu))
        << h;
  }
  // The same in a tilted object frame, far from its origin (gravity then has three
  // components in O).
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(500, -300, 1000);
  EXPECT_NEAR(required_in_frame(X, a, b, mu, weight(m, {0, 0, 0.05})), m * kG / (2 * mu),
              1e-6 * m * kG / (2 * mu));
}

// Off the midpoint along the axis, the weight's moment about the horizontal normal to
// the axis must come from the two tangential forces: the nearer pad carries
// m g (1/2 + x0/w) (statics of two supports w = 2·half_width apart), and Δ cannot help
// (nothing pulls along the axis). Torsion is about the axis, so it cannot help either.
TEST(GripForce, WeightOffTheMidpointLoadsTheNearerPadMore) {
  const double half_width = 0.04, m = 0.2, mu = 0.6;
  const auto [a, b] = pinch_on_x(half_width, 0.005, 0.005);
  for (const double x0 : {0.01, -0.025}) {
    const double expected = m * kG * (0.5 + std::abs(x0) / (2 * half_width)) / mu;
    EXPECT_NEAR(required_grip_force(a, b, mu, weight(m, {x0, 0, 0.02})), expected, 1e-6 * expected)
        << x0;
  }
}

// A horizontal axis passing d from the centre of mass: the tangential forces must be
// m g / 2 upward at each pad (two supports, equal split) and the torsions must sum to
// m g d, shared best in proportion to the eccentricities. Each ellipsoid then binds:
// (m g / 2)² + (m g d / (e_1 + e_2))² = (μ N)², so
//     N = (m g / μ) √(1/4 + (d / (e_1 + e_2))²) ≥ m g d / (μ (e_1 + e_2)).
TEST(GripForce, WeightBesideTheAxisNeedsForceAndTorqueThroughBothEllipsoids) {
  const double m = 0.35, mu = 0.5, e1 = 0.004, e2 = 0.007;
  const auto [a, b] = pinch_on_x(0.025, e1, e2);
  for (const double d : {0.002, 0.02, -0.08}) {
    const double lower_bound = m * kG * std::abs(d) / (mu * (e1 + e2));
    const double expected = m * kG / mu * std::sqrt(0.25 + std::pow(d / (e1 + e2), 2));
    const double n = required_grip_force(a, b, mu, weight(m, {0, d, 0.03}));
    EXPECT_NEAR(n, expected, 1e-6 * expected) << d;
    EXPECT_GE(n, lower_bound) << d;
  }
  // Far from the axis the torque dominates: the bound becomes the answer.
  const double d = 0.5;
  EXPECT_NEAR(required_grip_force(a, b, mu, weight(m, {0, d, 0})), m * kG * d / (mu * (e1 + e2)),
              0.01 * m * kG * d / (mu * (e1 + e2)));
}

// A load along the closing axis is carried by Δ: the pad it presses towards pushes
// N + |F|/2 and the other N − |F|/2 ≥ 0, so N = |F|/2 when the load's line is the axis
// (one pad carries it all, the other just touches). Through a point h off the axis it
// also has a moment h|F| the tangential forces must make, f = h|F|/w on each pad, the
// lighter pad binding: μ (N − |F|/2) = h|F|/w.
TEST(GripForce, LoadAlongTheAxisIsCarriedByTheDifferenceOfTheNormalForces) {
  const double half_width = 0.03, mu = 0.4;
  const auto [a, b] = pinch_on_x(half_width, 0.005, 0.003);
  for (const double fx : {2.0, -7.0}) {
    EXPECT_NEAR(required_grip_force(a, b, mu, {{fx, 0, 0}, {0.01, 0, 0}}), std::abs(fx) / 2,
                1e-6 * std::abs(fx));
    const double h = 0.02;
    const double expected = std::abs(fx) / 2 + h * std::abs(fx) / (mu * 2 * half_width);
    EXPECT_NEAR(required_grip_force(a, b, mu, {{fx, 0, 0}, {0, 0, h}}), expected, 1e-6 * expected);
  }
}

TEST(GripForce, ZeroLoadNeedsNoForce) {
  const auto [a, b] = pinch_on_x(0.03, 0.005, 0.005);
  EXPECT_EQ(required_grip_force(a, b, 0.5, {}), 0.0);
  // Normals tilted 0.3 rad up, within the friction cone (atan 0.5 = 0.46 rad).
  SoftContact ta = a, tb = b;
  ta.push_direction_O = Eigen::Vector3d(std::cos(0.3), 0, std::sin(0.3));
  tb.push_direction_O = Eigen::Vector3d(-std::cos(0.3), 0, std::sin(0.3));
  EXPECT_EQ(required_grip_force(ta, tb, 0.5, {}), 0.0);
}

// Normals tilted further apart than the friction angle: squeezing pops the object out.
TEST(GripForce, ContactsThatCannotHoldTheirOwnSqueezeNeverHold) {
  auto [a, b] = pinch_on_x(0.03, 0.005, 0.005);
  a.push_direction_O = Eigen::Vector3d(std::cos(0.6), 0, std::sin(0.6));
  b.push_direction_O = Eigen::Vector3d(-std::cos(0.6), 0, std::sin(0.6));
  EXPECT_EQ(required_grip_force(a, b, 0.5, {}), kInfinity);
  EXPECT_EQ(required_grip_force(a, b, 0.5, weight(0.1, {0, 0, 0})), kInfinity);
}

// Point contacts (e_n = 0) resist no torque about the axis: a weight beside it cannot be
// held at any force; through it, it needs the same m g / (2 μ) as soft pads.
TEST(GripForce, PointContactsCannotHoldATorqueAboutTheAxis) {
  const double m = 0.1, mu = 0.5;
  const auto [a, b] = pinch_on_x(0.03, 0.0, 0.0);
  EXPECT_EQ(required_grip_force(a, b, mu, weight(m, {0, 0.01, 0})), kInfinity);
  EXPECT_EQ(required_grip_force(a, b, mu, weight(m, {0, 1e-6, 0})), kInfinity);
  EXPECT_NEAR(required_grip_force(a, b, mu, weight(m, {0, 0, 0.04})), m * kG / (2 * mu),
              1e-6 * m * kG / (2 * mu));
  // One soft pad carries the whole torque: the formula above with e_1 = 0.
  const auto [p, s] = pinch_on_x(0.03, 0.0, 0.006);
  const double d = 0.01;
  const double expected = m * kG / mu * std::sqrt(0.25 + std::pow(d / 0.006, 2));
  EXPECT_NEAR(required_grip_force(p, s, mu, weight(m, {0, d, 0})), expected, 1e-6 * expected);
}

TEST(GripForce, TwiceTheLoadNeedsTwiceTheForce) {
  SoftContact a{{-0.031, 0.002, -0.001}, Eigen::Vector3d(1, 0.05, -0.08).normalized(), 0.004};
  SoftContact b{{0.029, -0.001, 0.003}, Eigen::Vector3d(-1, 0.03, 0.02).normalized(), 0.006};
  const GripLoad load{{0.3, -0.4, -2.9}, {0.004, 0.011, 0.02}};
  const double n = required_grip_force(a, b, 0.45, load);
  ASSERT_TRUE(std::isfinite(n));
  EXPECT_GT(n, 0);
  GripLoad twice = load;
  twice.force_O *= 2;
  EXPECT_NEAR(required_grip_force(a, b, 0.45, twice), 2 * n, 1e-6 * n);
  // More friction never needs more force.
  EXPECT_LT(required_grip_force(a, b, 0.6, load), n);
}

// Forces do not change when every length is scaled (the torques and the eccentricities
// that resist them scale together), nor when the grasp moves 1 km.
TEST(GripForce, TheAnswerDependsOnNeitherTheLengthScaleNorWhereTheGraspIs) {
  const SoftContact a{{-0.031, 0.002, -0.001}, Eigen::Vector3d(1, 0.05, -0.08).normalized(), 0.004};
  const SoftContact b{{0.029, -0.001, 0.003}, Eigen::Vector3d(-1, 0.03, 0.02).normalized(), 0.006};
  const GripLoad load{{0.3, -0.4, -2.9}, {0.004, 0.011, 0.02}};
  const double n = required_grip_force(a, b, 0.45, load);
  ASSERT_TRUE(std::isfinite(n));
  for (const double k : {1e-3, 30.0}) {
    SoftContact ka = a, kb = b;
    ka.p_OC *= k, kb.p_OC *= k, ka.e_n_m *= k, kb.e_n_m *= k;
    EXPECT_NEAR(required_grip_force(ka, kb, 0.45, {load.force_O, k * load.p_OOcm}), n, 1e-6 * n)
        << k;
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(700, -700, 300);
  EXPECT_NEAR(required_in_frame(X, a, b, 0.45, load), n, 1e-6 * n);
}

// Without friction only the normal forces act: they can carry a load along the axis
// (N = |F|/2) and nothing else.
TEST(GripForce, WithoutFrictionOnlyALoadAlongTheAxisIsHeld) {
  const auto [a, b] = pinch_on_x(0.03, 0.005, 0.005);
  EXPECT_NEAR(required_grip_force(a, b, 0.0, {{-3, 0, 0}, {0, 0, 0}}), 1.5, 1e-6);
  EXPECT_EQ(required_grip_force(a, b, 0.0, weight(0.1, {0, 0, 0})), kInfinity);
}

// ---- Brute force -------------------------------------------------------------------
// Independent of the solver's scaling and elimination: unknowns in newtons and N·m,
// moments about O's origin, the torsion of contact a swept on a grid (zoomed twice
// around the best point) with the other six unknowns (Δ, f_a, f_b, τ_b) from a 6 × 6
// solve, and N by bisection (feasibility is monotone in N: any larger force holds too).
struct BruteForce {
  SoftContact c[2];
  double mu;
  GripLoad load;
  Eigen::Vector3d t1[2], t2[2];
  Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>> lu;

  BruteForce(const SoftContact& a, const SoftContact& b, double mu_, const GripLoad& l)
      : c{a, b}, mu(mu_), load(l) {
    Eigen::Matrix<double, 6, 6> M;
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector3d& n = c[i].push_direction_O;
      // Gram-Schmidt against whichever axis is least aligned with n.
      Eigen::Vector3d axis = Eigen::Vector3d::Zero();
      int k;
      n.cwiseAbs().minCoeff(&k);
      axis(k) = 1;
      t1[i] = (axis - axis.dot(n) * n).normalized();
      t2[i] = n.cross(t1[i]);
      M.col(1 + 2 * i) << t1[i], c[i].p_OC.cross(t1[i]);
      M.col(2 + 2 * i) << t2[i], c[i].p_OC.cross(t2[i]);
    }
    const Eigen::Vector3d &n1 = c[0].push_direction_O, &n2 = c[1].push_direction_O;
    M.col(0) << n1 - n2, c[0].p_OC.cross(n1) - c[1].p_OC.cross(n2);
    M.col(5) << Eigen::Vector3d::Zero(), n2;
    lu.compute(M);
  }

  // The worst of the two ellipsoids' (f/(μN_i))² + (τ/(μN_i e_i))² at grip N with
  // contact a's torsion tau_a; above 1 means a slip.
  double worst(double N, double tau_a) const {
    const Eigen::Vector3d &n1 = c[0].push_direction_O, &n2 = c[1].push_direction_O;
    Eigen::Matrix<double, 6, 1> rhs;
    rhs << -(N * (n1 + n2) + load.force_O), -(N * (c[0].p_OC.cross(n1) + c[1].p_OC.cross(n2)) +
                                              tau_a * n1 + load.p_OOcm.cross(load.force_O));
    const Eigen::Matrix<double, 6, 1> x = lu.solve(rhs);
    const double Ni[2] = {N + x(0), N - x(0)};
    const double f2[2] = {x(1) * x(1) + x(2) * x(2), x(3) * x(3) + x(4) * x(4)};
    const double tau[2] = {tau_a, x(5)};
    double out = 0;
    for (int i = 0; i < 2; ++i) {
      if (Ni[i] <= 0) return kInfinity;
      const double lim = mu * Ni[i];
      out = std::max(out,
                     f2[i] / (lim * lim) + tau[i] * tau[i] / (lim * lim * c[i].e_n_m * c[i].e_n_m));
    }
    return out;
  }

  bool holds(double N) const {
    double lo = -2 * mu * N * c[0].e_n_m, hi = -lo, best = 0, best_v = kInfinity;
    for (int level = 0; level < 3; ++level) {
      const int steps = 400;
      for (int j = 0; j <= steps; ++j) {
        const double tau = lo + (hi - lo) * j / steps, v = worst(N, tau);
        if (v < best_v) best_v = v, best = tau;
      }
      const double cell = (hi - lo) / steps;
      lo = best - 2 * cell, hi = best + 2 * cell;
    }
    return best_v <= 1;
  }

  double required() const {
    double hi = load.force_O.norm();
    while (!holds(hi)) {
      hi *= 2;
      if (hi > 1e6 * load.force_O.norm()) return kInfinity;
    }
    double lo = 0;
    while (hi - lo > 1e-5 * hi) {
      const double mid = (lo + hi) / 2;
      (holds(mid) ? hi : lo) = mid;
    }
    return hi;
  }
};

TEST(GripForce, AgreesWithABruteForceSearchOverLoadSplits) {
  std::mt19937 rng(20261216);
  std::uniform_real_distribution<double> uni(-1, 1), unit(0, 1);
  auto random_unit = [&] {
    Eigen::Vector3d v;
    do v = Eigen::Vector3d(uni(rng), uni(rng), uni(rng));
    while (v.norm() < 0.1 || v.norm() > 1);
    return v.normalized();
  };
  int compared = 0, torque_dominated = 0;
  double worst_rel = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double half_width = 0.01 + 0.04 * unit(rng), mu = 0.3 + 0.7 * unit(rng);
    // Nearly antipodal: each normal within 0.25 rad of the axis, points off it by up to
    // 3 mm; μ ≥ 0.3 (atan 0.3 = 0.29 rad), so every pair holds its own squeeze and both
    // answers are finite (asserted below).
    auto tilted = [&](const Eigen::Vector3d& axis) {
      const Eigen::Vector3d v = random_unit();
      return (axis + std::tan(0.25 * unit(rng)) * (v - v.dot(axis) * axis).normalized())
          .normalized();
    };
    SoftContact a{Eigen::Vector3d(-half_width, 0, 0) + 0.003 * uni(rng) * random_unit(),
                  tilted(Eigen::Vector3d::UnitX()), 0.001 + 0.009 * unit(rng)};
    SoftContact b{Eigen::Vector3d(half_width, 0, 0) + 0.003 * uni(rng) * random_unit(),
                  tilted(-Eigen::Vector3d::UnitX()), 0.001 + 0.009 * unit(rng)};
    GripLoad load{(0.5 + 20 * unit(rng)) * random_unit(),
                  0.06 * Eigen::Vector3d(uni(rng), uni(rng), uni(rng))};
    // Anywhere, in any orientation.
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(M_PI * unit(rng), random_unit()).toRotationMatrix();
    X.translation() = 0.2 * Eigen::Vector3d(uni(rng), uni(rng), uni(rng));
    for (SoftContact* c : {&a, &b}) {
      c->p_OC = X * c->p_OC;
      c->push_direction_O = X.linear() * c->push_direction_O;
    }
    load.force_O = X.linear() * load.force_O;
    load.p_OOcm = X * load.p_OOcm;

    const double solver = required_grip_force(a, b, mu, load);
    const double brute = BruteForce(a, b, mu, load).required();
    ASSERT_TRUE(std::isfinite(brute)) << trial;
    ASSERT_TRUE(std::isfinite(solver)) << trial;
    EXPECT_NEAR(solver, brute, 0.01 * brute) << trial;
    worst_rel = std::max(worst_rel, std::abs(solver - brute) / brute);
    ++compared;
    if (brute > 2 * load.force_O.norm() / mu) ++torque_dominated;
  }
  EXPECT_EQ(compared, 60);
  // The draw covers both regimes: force-limited and torsion-limited grasps.
  EXPECT_GT(torque_dominated, 10);
  EXPECT_LT(torque_dominated, 55);
  std::printf("worst relative difference %.2g over %d wrenches (%d torque-dominated)\n", worst_rel,
              compared, torque_dominated);
}

TEST(GripForce, RejectsNonFiniteInput) {
  const auto [a, b] = pinch_on_x(0.03, 0.005, 0.005);
  EXPECT_THROW(required_grip_force(a, b, -0.1, {}), std::invalid_argument);
  EXPECT_THROW(required_grip_force(a, b, 0.5, {{0, 0, std::nan("")}, {0, 0, 0}}),
               std::invalid_argument);
  SoftContact no_push = a;
  no_push.push_direction_O.setZero();
  EXPECT_THROW(required_grip_force(no_push, b, 0.5, {}), std::invalid_argument);
}

}  // namespace
}  // namespace quadgrasp
