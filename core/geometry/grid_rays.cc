#include "core/geometry/grid_rays.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace quadgrasp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Margin on every bounding-box test (m): far above rounding at any coordinate a mesh in
// metres has, far below any triangle, so a triangle a ray can hit is never dropped.
constexpr double kMargin = 1e-9;

// A triangle that can be hit, with the box of its corners in P (y, z only) and its
// part of Möller–Trumbore that depends only on the rays' common direction.
struct Candidate {
  TriangleBvh::Triangle tri;  // decoded once, for every ray it is tested against
  double y_lo, y_hi, z_lo, z_hi;
  FrontFaceSetup setup;
};

// The front faces (for rays along x_P) whose corners' box in P overlaps the slab
// lo ≤ (x, y, z)_P ≤ hi, through a walk of the BVH with the slab's box in O.
void gather(const TriangleBvh& bvh, const Eigen::Matrix3d& R_OP, const Eigen::Vector3d& p_OP,
            const Eigen::Vector3d& lo_P, const Eigen::Vector3d& hi_P, std::vector<Candidate>& out) {
  Eigen::Vector3d lo_O = Eigen::Vector3d::Constant(kInf), hi_O = -lo_O;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d u((corner & 1) ? hi_P.x() : lo_P.x(), (corner & 2) ? hi_P.y() : lo_P.y(),
                            (corner & 4) ? hi_P.z() : lo_P.z());
    const Eigen::Vector3d p = p_OP + R_OP * u;
    lo_O = lo_O.cwiseMin(p), hi_O = hi_O.cwiseMax(p);
  }
  lo_O.array() -= kMargin, hi_O.array() += kMargin;
  const Eigen::Matrix3d R_PO = R_OP.transpose();
  const Eigen::Vector3d d_O = R_OP.col(0);
  int32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const int32_t n = stack[--top];
    const TriangleBvh::Node& node = bvh.nodes[n];
    bool overlaps = true;
    for (int i = 0; i < 3; ++i)
      overlaps = overlaps && node.hi[i] >= lo_O[i] && node.lo[i] <= hi_O[i];
    if (!overlaps) continue;
    if (node.count == 0) {
      if (top + 2 > 128) continue;  // deeper than any tree the builder makes
      stack[top++] = node.first;
      stack[top++] = n + 1;
      continue;
    }
    for (int32_t k = node.first; k < node.first + node.count; ++k) {
      const TriangleBvh::Triangle tri = bvh.triangle(k);
      const FrontFaceSetup setup = front_face_setup(tri, d_O);
      if (!(setup.det > 0)) continue;  // back or edge-on: never hit
      const Eigen::Vector3d a = R_PO * (tri.v0 - p_OP);
      const Eigen::Vector3d b = a + R_PO * tri.e1, c = a + R_PO * tri.e2;
      const Eigen::Vector3d t_lo = a.cwiseMin(b).cwiseMin(c), t_hi = a.cwiseMax(b).cwiseMax(c);
      if ((t_hi.array() < lo_P.array() - kMargin).any() ||
          (t_lo.array() > hi_P.array() + kMargin).any())
        continue;
      out.push_back({tri, t_lo.y(), t_hi.y(), t_lo.z(), t_hi.z(), setup});
    }
  }
}

}  // namespace

void front_hits_on_grid(const TriangleBvh& bvh, const Eigen::Matrix3d& R_OP,
                        const Eigen::Vector3d& p_OP, double y0, double dy, int ny, const double* z,
                        int nz, double t_max, double* t) {
  const Eigen::Vector3d d_O = R_OP.col(0);
  std::fill(t, t + static_cast<size_t>(ny) * nz, kInf);
  if (bvh.nodes.empty() || ny <= 0 || nz <= 0) return;
  if (!(t_max < kInf)) {  // an unbounded slab gathers the whole mesh: one walk per ray
    for (int j = 0; j < nz; ++j)
      for (int i = 0; i < ny; ++i)
        t[j * ny + i] =
            first_front_hit(bvh, p_OP + (y0 + i * dy) * R_OP.col(1) + z[j] * R_OP.col(2), d_O,
                            t_max)
                .t;
    return;
  }
  const double y1 = y0 + (ny - 1) * dy;
  // The rays' starts, each exactly as a single cast computes it.
  thread_local std::vector<Eigen::Vector3d> starts;
  starts.resize(static_cast<size_t>(ny) * nz);
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < ny; ++i)
      starts[j * ny + i] = p_OP + (y0 + i * dy) * R_OP.col(1) + z[j] * R_OP.col(2);
  thread_local std::vector<Candidate> candidates;
  candidates.clear();
  gather(bvh, R_OP, p_OP, Eigen::Vector3d(0, std::min(y0, y1), z[0]),
         Eigen::Vector3d(t_max, std::max(y0, y1), z[nz - 1]), candidates);
  for (const Candidate& c : candidates) {
    const TriangleBvh::Triangle& tri = c.tri;
    // The rays whose start lies under the triangle's box (dy may be negative).
    const double a = (c.y_lo - kMargin - y0) / dy, b = (c.y_hi + kMargin - y0) / dy;
    const double lo = std::max(-1.0, std::min(a, b)), hi = std::min(double(ny), std::max(a, b));
    const int i0 = std::max(0, static_cast<int>(std::ceil(lo)));
    const int i1 = std::min(ny - 1, static_cast<int>(std::floor(hi)));
    const int j0 = static_cast<int>(std::lower_bound(z, z + nz, c.z_lo - kMargin) - z);
    const int j1 = static_cast<int>(std::upper_bound(z, z + nz, c.z_hi + kMargin) - z) - 1;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const double hit = front_face_entry(tri, c.setup, starts[j * ny + i], d_O);
        double& best = t[j * ny + i];
        if (hit >= 0 && hit < t_max && hit < best) best = hit;
      }
  }
}

}  // namespace quadgrasp
