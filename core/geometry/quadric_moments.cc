#include "core/geometry/quadric_moments.h"

#include <Eigen/Geometry>

namespace quadgrasp {
namespace {

// Exponents of the ten terms of p.
constexpr int kTermExp[10][3] = {{2, 0, 0}, {0, 2, 0}, {0, 0, 2}, {1, 1, 0}, {0, 1, 1},
                                 {1, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 0}};

struct MonomialTable {
  int index[5][5][5];
  int exp[QuadricMoments::kCount][3];
  MonomialTable() {
    int n = 0;
    for (int d = 0; d <= 4; ++d)
      for (int a = d; a >= 0; --a)
        for (int b = d - a; b >= 0; --b) {
          int c = d - a - b;
          index[a][b][c] = n;
          exp[n][0] = a, exp[n][1] = b, exp[n][2] = c;
          ++n;
        }
  }
};
const MonomialTable& table() {
  static const MonomialTable t;
  return t;
}

// One entry of N: ∫ ∂_d p_i ∂_d p_j summed over d, as weighted moment indices.
struct GradientTerm {
  double coef;
  int moment;
};
struct GradientTable {
  // Up to three axes contribute to each entry.
  GradientTerm terms[9][9][3];
  int count[9][9];
  GradientTable() {
    for (int i = 0; i < 9; ++i)
      for (int j = 0; j < 9; ++j) {
        count[i][j] = 0;
        for (int d = 0; d < 3; ++d) {
          int ei = kTermExp[i][d], ej = kTermExp[j][d];
          if (ei == 0 || ej == 0) continue;
          int e[3];
          for (int k = 0; k < 3; ++k) e[k] = kTermExp[i][k] + kTermExp[j][k];
          e[d] -= 2;
          terms[i][j][count[i][j]++] = {double(ei * ej), monomial_index(e[0], e[1], e[2])};
        }
      }
  }
};
const GradientTable& gradient_table() {
  static const GradientTable t;
  return t;
}

// Dunavant's 6-point rule, exact for polynomials of degree 4 on a triangle.
constexpr double kW1 = 0.223381589678011, kA1 = 0.108103018168070, kB1 = 0.445948490915965;
constexpr double kW2 = 0.109951743655322, kA2 = 0.816847572980459, kB2 = 0.091576213509771;

void accumulate(QuadricMoments& out, const Eigen::Vector3d& p, double w) {
  double px[5] = {1, p.x(), p.x() * p.x(), 0, 0};
  double py[5] = {1, p.y(), p.y() * p.y(), 0, 0};
  double pz[5] = {1, p.z(), p.z() * p.z(), 0, 0};
  px[3] = px[2] * p.x(), px[4] = px[2] * px[2];
  py[3] = py[2] * p.y(), py[4] = py[2] * py[2];
  pz[3] = pz[2] * p.z(), pz[4] = pz[2] * pz[2];
  const auto& t = table();
  for (int i = 0; i < QuadricMoments::kCount; ++i)
    out.m[i] += w * px[t.exp[i][0]] * py[t.exp[i][1]] * pz[t.exp[i][2]];
}

}  // namespace

int monomial_index(int a, int b, int c) {
  return table().index[a][b][c];
}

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
  for (int i = 0; i < 10; ++i)
    for (int j = i; j < 10; ++j) {
      int a = kTermExp[i][0] + kTermExp[j][0], b = kTermExp[i][1] + kTermExp[j][1],
          c = kTermExp[i][2] + kTermExp[j][2];
      M(i, j) = M(j, i) = moments.m[monomial_index(a, b, c)];
    }
  return M;
}

Eigen::Matrix<double, 9, 9> gradient_matrix(const QuadricMoments& moments) {
  const auto& g = gradient_table();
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
