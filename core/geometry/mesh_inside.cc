#include "core/geometry/mesh_inside.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace quadgrasp {

bool inside_mesh(const TriangleBvh& bvh, const Eigen::Vector3d& p, const Eigen::Vector3d& d) {
  if (bvh.nodes.empty()) return false;
  Eigen::Vector3d inv;
  for (int i = 0; i < 3; ++i)
    inv[i] = std::abs(d[i]) > 1e-300 ? 1 / d[i] : std::copysign(1e300, d[i]);
  double best = std::numeric_limits<double>::infinity();
  bool leaving = false;
  int32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const int32_t index = stack[--top];
    const TriangleBvh::Node& node = bvh.nodes[index];
    double t0 = 0, t1 = best;
    for (int i = 0; i < 3; ++i) {
      double a = (node.lo(i) - p[i]) * inv[i], b = (node.hi(i) - p[i]) * inv[i];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a), t1 = std::min(t1, b);
    }
    if (t0 > t1) continue;
    if (node.count == 0) {
      if (top + 2 > 128) continue;
      stack[top++] = node.first;
      stack[top++] = index + 1;
      continue;
    }
    for (int32_t k = node.first; k < node.first + node.count; ++k) {
      const TriangleBvh::Triangle tri = bvh.triangle(k);
      const Eigen::Vector3d pvec = d.cross(tri.e2);
      const double det = tri.e1.dot(pvec);
      if (std::abs(det) < 1e-300) continue;
      const Eigen::Vector3d tvec = p - tri.v0;
      const double u = tvec.dot(pvec) / det;
      if (u < 0 || u > 1) continue;
      const Eigen::Vector3d qvec = tvec.cross(tri.e1);
      const double v = d.dot(qvec) / det;
      if (v < 0 || u + v > 1) continue;
      const double t = tri.e2.dot(qvec) / det;
      // det > 0: the ray runs against the outward normal (enters); det < 0: it leaves.
      if (t >= 0 && t < best) best = t, leaving = det < 0;
    }
  }
  return leaving;
}

}  // namespace quadgrasp
