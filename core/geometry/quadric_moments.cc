#include "core/geometry/quadric_moments.h"

#include <Eigen/Geometry>
#include <utility>

namespace quadgrasp {
namespace {

// Exponents of the ten terms of p.
constexpr int kTermExp[10][3] = {{2, 0, 0}, {0, 2, 0}, {0, 0, 2}, {1, 1, 0}, {0, 1, 1},
                                 {1, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 0}};

// Exponents of each moment, the inverse of monomial_index.
struct MonomialExponents {
  int exp[QuadricMoments::kCount][3] = {};
  constexpr MonomialExponents() {
    for (int a = 0; a <= 4; ++a)
      for (int b = 0; a + b <= 4; ++b)
        for (int c = 0; a + b + c <= 4; ++c) {
          const int i = monomial_index(a, b, c);
          exp[i][0] = a, exp[i][1] = b, exp[i][2] = c;
        }
  }
};
constexpr MonomialExponents kMonomials;

// Moment index of each entry of M (p pᵀ).
struct MomentIndex {
  int index[10][10] = {};
  constexpr MomentIndex() {
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j)
        index[i][j] =
            monomial_index(kTermExp[i][0] + kTermExp[j][0], kTermExp[i][1] + kTermExp[j][1],
                           kTermExp[i][2] + kTermExp[j][2]);
  }
};
constexpr MomentIndex kMomentIndex;

// One entry of N: ∫ ∂_d p_i ∂_d p_j summed over d, as weighted moment indices.
struct GradientTerm {
  double coef = 0;
  int moment = 0;
};
struct GradientTable {
  // Up to three axes contribute to each entry.
  GradientTerm terms[9][9][3] = {};
  int count[9][9] = {};
  constexpr GradientTable() {
    for (int i = 0; i < 9; ++i)
      for (int j = 0; j < 9; ++j) {
        count[i][j] = 0;
        for (int d = 0; d < 3; ++d) {
          int ei = kTermExp[i][d], ej = kTermExp[j][d];
          if (ei == 0 || ej == 0) continue;
          int e[3] = {};
          for (int k = 0; k < 3; ++k) e[k] = kTermExp[i][k] + kTermExp[j][k];
          e[d] -= 2;
          terms[i][j][count[i][j]++] = {double(ei * ej), monomial_index(e[0], e[1], e[2])};
        }
      }
  }
};
constexpr GradientTable kGradientTable;

// Dunavant's 6-point rule, exact for polynomials of degree 4 on a triangle.
constexpr double kW1 = 0.223381589678011, kA1 = 0.108103018168070, kB1 = 0.445948490915965;
constexpr double kW2 = 0.109951743655322, kA2 = 0.816847572980459, kB2 = 0.091576213509771;

// Every moment's term at one point, each computed as (w·x^a)·y^b·z^c. Unrolled with the
// exponents as constants, so the powers stay in registers: the same numbers as a loop
// over kMonomials, in about half the time.
template <size_t... I>
[[gnu::always_inline]] inline void add_terms(QuadricMoments& out, double w, const double* px,
                                             const double* py, const double* pz,
                                             std::index_sequence<I...>) {
  ((out.m[I] += w * px[kMonomials.exp[I][0]] * py[kMonomials.exp[I][1]] * pz[kMonomials.exp[I][2]]),
   ...);
}

void accumulate(QuadricMoments& out, const Eigen::Vector3d& p, double w) {
  double px[5] = {1, p.x(), p.x() * p.x(), 0, 0};
  double py[5] = {1, p.y(), p.y() * p.y(), 0, 0};
  double pz[5] = {1, p.z(), p.z() * p.z(), 0, 0};
  px[3] = px[2] * p.x(), px[4] = px[2] * px[2];
  py[3] = py[2] * p.y(), py[4] = py[2] * py[2];
  pz[3] = pz[2] * p.z(), pz[4] = pz[2] * pz[2];
  add_terms(out, w, px, py, pz, std::make_index_sequence<QuadricMoments::kCount>{});
}

}  // namespace

QuadricMoments triangle_moments(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                const Eigen::Vector3d& c) {
  QuadricMoments out;
  const double area = 0.5 * (b - a).cross(c - a).norm();
  auto point = [&](double l0, double l1, double l2) { return l0 * a + l1 * b + l2 * c; };
  accumulate(out, point(kA1, kB1, kB1), kW1 * area);
  accumulate(out, point(kB1, kA1, kB1), kW1 * area);
  accumulate(out, point(kB1, kB1, kA1), kW1 * area);
  accumulate(out, point(kA2, kB2, kB2), kW2 * area);
  accumulate(out, point(kB2, kA2, kB2), kW2 * area);
  accumulate(out, point(kB2, kB2, kA2), kW2 * area);
  return out;
}

Eigen::Matrix<double, 10, 10> moment_matrix(const QuadricMoments& moments) {
  Eigen::Matrix<double, 10, 10> M;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i) M(i, j) = moments.m[kMomentIndex.index[i][j]];
  return M;
}

Eigen::Matrix<double, 9, 9> gradient_matrix(const QuadricMoments& moments) {
  const GradientTable& g = kGradientTable;
  Eigen::Matrix<double, 9, 9> N;
  for (int i = 0; i < 9; ++i)
    for (int j = i; j < 9; ++j) {
      double s = 0;
      for (int k = 0; k < g.count[i][j]; ++k)
        s += g.terms[i][j][k].coef * moments.m[g.terms[i][j][k].moment];
      N(i, j) = N(j, i) = s;
    }
  return N;
}

}  // namespace quadgrasp
