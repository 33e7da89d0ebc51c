// Area-weighted moments of a surface patch, the sufficient statistics of a fit.
//
// A quadric fit (Taubin) needs M = ∫ p pᵀ dA and N = ∫ Jᵀ J dA with
// p = [x², y², z², xy, yz, zx, x, y, z, 1] and J = ∂p/∂x (DESIGN §1.2). Every entry
// of both is an integral of a monomial x^a y^b z^c with a + b + c ≤ 4, so a patch is
// described by those 35 numbers. They are sums over faces, so the moments of a
// merged cluster are the sum of its parts: merging costs 35 additions, no pass over
// points. Each face is integrated exactly (a 6-point rule exact to degree 4).
//
// Coordinates are those of a NormalizedFrame (centred on the mesh, scaled to unit
// size) so the degree-4 moments of a 5 cm object keep their digits.
#pragma once

#include <Eigen/Core>
#include <array>

namespace quadgrasp {

// x_n = (x - center) / scale, with x in metres.
struct NormalizedFrame {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // metres
  double scale = 1.0;                                // metres per normalized unit
  Eigen::Vector3d to_normalized(const Eigen::Vector3d& p_OQ) const {
    return (p_OQ - center) / scale;
  }
  Eigen::Vector3d to_object(const Eigen::Vector3d& p_N) const { return center + scale * p_N; }
};

struct QuadricMoments {
  static constexpr int kCount = 35;
  std::array<double, kCount> m{};  // ∫ x^a y^b z^c dA, indexed by monomial_index(a, b, c)

  // Component by component, as Eigen packets: the same sums, about twice as fast as the
  // plain loop, which g++ -O2 leaves scalar (the local refit sums hundreds per fit).
  QuadricMoments& operator+=(const QuadricMoments& other) {
    Eigen::Map<Eigen::Matrix<double, kCount, 1>>(m.data()) +=
        Eigen::Map<const Eigen::Matrix<double, kCount, 1>>(other.m.data());
    return *this;
  }
  double area() const { return m[0]; }
};

// Index of x^a y^b z^c (a + b + c ≤ 4) in QuadricMoments::m: by degree, then by
// decreasing a, then by decreasing b. A constant expression, so the fits' gathers of
// the moments into matrices compile to fixed offsets.
constexpr int monomial_index(int a, int b, int c) {
  const int d = a + b + c, rest = d - a;  // the C(d + 2, 3) monomials of lower degree first
  return d * (d + 1) * (d + 2) / 6 + rest * (rest + 1) / 2 + (rest - b);
}

// Exact moments of one triangle (corners in normalized coordinates).
QuadricMoments triangle_moments(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                const Eigen::Vector3d& c);

// M (10×10) and N (9×9, without the constant's zero row) of a patch.
Eigen::Matrix<double, 10, 10> moment_matrix(const QuadricMoments& moments);
Eigen::Matrix<double, 9, 9> gradient_matrix(const QuadricMoments& moments);

}  // namespace quadgrasp
