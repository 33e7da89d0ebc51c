// A vector's coordinates in a frame P, R_PO·v = R_OPᵀ·v (R_OP: P's axes in O as columns),
// written out: on a hot path Eigen's 3 × 3 product is a call each (~2 % of a plan where
// it ran once a face). The sums are grouped as Eigen 3.4 groups them on SSE2 (x and y a
// lane pair, ((a₀b₀ + a₁b₁) + a₂b₂); z alone, a₀b₀ + (a₁b₁ + a₂b₂)), so the result is
// R_OP.transpose() * v to the bit (tests/core/geometry/in_frame_test.cc).
#pragma once

#include <Eigen/Core>

namespace quadgrasp {

[[gnu::always_inline]] inline Eigen::Vector3d in_frame(const Eigen::Matrix3d& R_OP,
                                                       const Eigen::Vector3d& v_O) {
  const auto x = R_OP.col(0), y = R_OP.col(1), z = R_OP.col(2);
  return Eigen::Vector3d(x.x() * v_O.x() + x.y() * v_O.y() + x.z() * v_O.z(),
                         y.x() * v_O.x() + y.y() * v_O.y() + y.z() * v_O.z(),
                         z.x() * v_O.x() + (z.y() * v_O.y() + z.z() * v_O.z()));
}

}  // namespace quadgrasp
