#include "core/geometry/mesh_inside.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace quadgrasp {

bool inside_mesh(const TriangleBvh& bvh, const Eigen::Vector3d& p, const Eigen::Vector3d& d) {
  if (bvh.nodes.empty()) return false;
  double best = std::numeric_limits<double>::infinity();
  bool leaving = false;
  const SlabRay ray(p, d);
  // Depth first (a node's children on the stack last first): (ref, count) a node
  // (count 0) or a leaf's faces, with where the ray enters its box.
  struct Item {
    int32_t ref, count;
    double t_enter;
  };
  Item stack[TriangleBvh::kWalkStack];
  int top = 0;
  stack[top++] = {0, 0, 0.0};
  while (top > 0) {
    const Item item = stack[--top];
    if (item.t_enter > best) continue;  // a nearer hit was found since it was pushed
    if (item.count == 0) {
      const TriangleBvh::Node& node = bvh.nodes[item.ref];
      double enter[4], leave[4];
      ray.hits(node, best, enter, leave);
      for (int k = 3; k >= 0; --k)
        if (node.count[k] >= 0 && enter[k] <= leave[k])
          stack[top++] = {node.ref[k], node.count[k], enter[k]};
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
