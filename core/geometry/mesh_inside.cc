#include "core/geometry/mesh_inside.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <utility>

namespace quadgrasp {

bool inside_mesh(const TriangleBvh& bvh, const Eigen::Vector3d& p, const Eigen::Vector3d& d) {
  if (bvh.nodes.empty()) return false;
  Eigen::Vector3d inv;
  for (int i = 0; i < 3; ++i)
    inv[i] = std::abs(d[i]) > 1e-300 ? 1 / d[i] : std::copysign(1e300, d[i]);
  double best = std::numeric_limits<double>::infinity();
  bool leaving = false;
  // Depth first (a node's children on the stack last first): (ref, count) a node
  // (count 0) or a leaf's faces, with where the ray enters its box.
  struct Item {
    int32_t ref, count;
    double t_enter;
  };
  Item stack[4 * 128];
  int top = 0;
  stack[top++] = {0, 0, 0.0};
  while (top > 0) {
    const Item item = stack[--top];
    if (item.t_enter > best) continue;  // a nearer hit was found since it was pushed
    if (item.count == 0) {
      const TriangleBvh::Node& node = bvh.nodes[item.ref];
      for (int k = 3; k >= 0; --k) {
        if (node.count[k] < 0) continue;
        double t0 = 0, t1 = best;
        for (int i = 0; i < 3; ++i) {
          double a = (node.lo[i][k] - p[i]) * inv[i], b = (node.hi[i][k] - p[i]) * inv[i];
          if (a > b) std::swap(a, b);
          t0 = std::max(t0, a), t1 = std::min(t1, b);
        }
        if (t0 <= t1) stack[top++] = {node.ref[k], node.count[k], t0};
      }
      continue;
    }
    for (int32_t k = item.ref; k < item.ref + item.count; ++k) {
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
