#include "core/geometry/grid_rays.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "core/geometry/in_frame.h"

namespace quadgrasp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Margin on every bounding-box test (m): far above rounding at any coordinate a mesh in
// metres has, far below any triangle, so a triangle a ray can hit is never dropped.
constexpr double kMargin = 1e-9;

// The front faces (for rays along x_P) whose corners' box in P overlaps the slab
// lo ≤ (x, y, z)_P ≤ hi, through a walk of the BVH with the slab's box in O, in the
// walk's order (depth first, the same for any slab: a narrower one only skips more).
void gather_candidates(const TriangleBvh& bvh, const Eigen::Matrix3d& R_OP,
                       const Eigen::Vector3d& p_OP, const Eigen::Vector3d& lo_P,
                       const Eigen::Vector3d& hi_P,
                       std::vector<GridRayCandidates::Candidate>& out) {
  Eigen::Vector3d lo_O = Eigen::Vector3d::Constant(kInf), hi_O = -lo_O;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d u((corner & 1) ? hi_P.x() : lo_P.x(), (corner & 2) ? hi_P.y() : lo_P.y(),
                            (corner & 4) ? hi_P.z() : lo_P.z());
    const Eigen::Vector3d p = p_OP + R_OP * u;
    lo_O = lo_O.cwiseMin(p), hi_O = hi_O.cwiseMax(p);
  }
  lo_O.array() -= kMargin, hi_O.array() += kMargin;
  const Eigen::Vector3d d_O = R_OP.col(0);
  // Depth first (a node's children on the stack last first), so the leaves come in
  // leaf order: (ref, count) a node (count 0) or a leaf's faces.
  struct Item {
    int32_t ref, count;
  };
  Item stack[TriangleBvh::kWalkStack];
  int top = 0;
  stack[top++] = {0, 0};
  while (top > 0) {
    const Item item = stack[--top];
    if (item.count == 0) {
      const TriangleBvh::Node& n = bvh.nodes[item.ref];
      for (int k = 3; k >= 0; --k)
        if (n.count[k] >= 0 && n.meets(k, lo_O, hi_O)) stack[top++] = {n.ref[k], n.count[k]};
      continue;
    }
    for (int32_t k = item.ref; k < item.ref + item.count; ++k) {
      const TriangleBvh::Triangle tri = bvh.triangle(k);
      const FrontFaceSetup setup = front_face_setup(tri, d_O);
      if (!(setup.det > 0)) continue;  // back or edge-on: never hit
      const Eigen::Vector3d a = in_frame(R_OP, tri.v0 - p_OP);
      const Eigen::Vector3d b = a + in_frame(R_OP, tri.e1), c = a + in_frame(R_OP, tri.e2);
      const Eigen::Vector3d t_lo = a.cwiseMin(b).cwiseMin(c), t_hi = a.cwiseMax(b).cwiseMax(c);
      if ((t_hi.array() < lo_P.array() - kMargin).any() ||
          (t_lo.array() > hi_P.array() + kMargin).any())
        continue;
      out.push_back({tri, setup, t_lo, t_hi});
    }
  }
}

// ⌈x⌉ and ⌊x⌋ for x in [−1, n] (what std::ceil and std::floor give, as an int), without
// the library call that x86-64's baseline instruction set makes of them.
inline int ceil_small(double x) {
  const int c = static_cast<int>(x);  // towards zero
  return c < x ? c + 1 : c;
}
inline int floor_small(double x) {
  const int c = static_cast<int>(x);
  return c > x ? c - 1 : c;
}

// The grid's rays against the candidates of its slab lo ≤ (x, y, z)_P ≤ hi among
// `candidates` (found for that slab or a wider one: the test is the one
// gather_candidates() makes, so they are the same triangles in the same order), each
// against the rays whose start lies under its box (dy may be negative).
void cast_candidates(const std::vector<GridRayCandidates::Candidate>& candidates,
                     const Eigen::Matrix3d& R_OP, const Eigen::Vector3d& p_OP,
                     const Eigen::Vector3d& lo_P, const Eigen::Vector3d& hi_P, double y0, double dy,
                     int ny, const double* z, int nz, double t_max, double* t) {
  const Eigen::Vector3d d_O = R_OP.col(0);
  // The rays' starts, each exactly as a single cast computes it.
  thread_local std::vector<Eigen::Vector3d> starts;
  starts.resize(static_cast<size_t>(ny) * nz);
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < ny; ++i)
      starts[j * ny + i] = p_OP + (y0 + i * dy) * R_OP.col(1) + z[j] * R_OP.col(2);
  const Eigen::Vector3d lo_m = lo_P.array() - kMargin, hi_m = hi_P.array() + kMargin;
  // The rows under a box: what std::lower_bound and std::upper_bound give, walked from
  // where an even spacing puts them (the rows of a pad's grids are evenly spaced, so
  // the walk is a step or none; any ascending z gets the same rows).
  const double per_row = nz > 1 ? (nz - 1) / (z[nz - 1] - z[0]) : 0;
  const auto guess = [&](double v) {
    const double g = (v - z[0]) * per_row;
    return g > 0 ? (g < nz ? static_cast<int>(g) : nz) : 0;  // NaN (one row): 0
  };
  const auto first_not_below = [&](double v) {  // std::lower_bound
    int j = guess(v);
    while (j > 0 && !(z[j - 1] < v)) --j;
    while (j < nz && z[j] < v) ++j;
    return j;
  };
  const auto first_above = [&](double v) {  // std::upper_bound
    int j = guess(v);
    while (j > 0 && v < z[j - 1]) --j;
    while (j < nz && !(v < z[j])) ++j;
    return j;
  };
  // The columns under a box from a product, not a division: an ulp either way moves a
  // bound only where a ray passes the box a margin (1e-9 m) outside it, which no ray
  // there hits (the hit test, not this, decides: the same distances).
  const double per_column = 1 / dy;
  for (const GridRayCandidates::Candidate& c : candidates) {
    if ((c.hi_P.array() < lo_m.array()).any() || (c.lo_P.array() > hi_m.array()).any()) continue;
    const double a = (c.lo_P.y() - kMargin - y0) * per_column,
                 b = (c.hi_P.y() + kMargin - y0) * per_column;
    const double lo = std::max(-1.0, std::min(a, b)), hi = std::min(double(ny), std::max(a, b));
    const int i0 = std::max(0, ceil_small(lo));
    const int i1 = std::min(ny - 1, floor_small(hi));
    const int j0 = first_not_below(c.lo_P.z() - kMargin);
    const int j1 = first_above(c.hi_P.z() + kMargin) - 1;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const double hit = front_face_entry(c.tri, c.setup, starts[j * ny + i], d_O);
        double& best = t[j * ny + i];
        if (hit >= 0 && hit < t_max && hit < best) best = hit;
      }
  }
}

// Every ray walking the BVH alone (a slab without end gathers the whole mesh).
void cast_one_by_one(const TriangleBvh& bvh, const Eigen::Matrix3d& R_OP,
                     const Eigen::Vector3d& p_OP, double y0, double dy, int ny, const double* z,
                     int nz, double t_max, double* t) {
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < ny; ++i)
      t[j * ny + i] = first_front_hit(bvh, p_OP + (y0 + i * dy) * R_OP.col(1) + z[j] * R_OP.col(2),
                                      R_OP.col(0), t_max)
                          .t;
}

// A grid's slab: the plane's face to t_max, over the rays' starts.
void grid_slab(double y0, double dy, int ny, const double* z, int nz, double t_max,
               Eigen::Vector3d& lo_P, Eigen::Vector3d& hi_P) {
  const double y1 = y0 + (ny - 1) * dy;
  lo_P = Eigen::Vector3d(0, std::min(y0, y1), z[0]);
  hi_P = Eigen::Vector3d(t_max, std::max(y0, y1), z[nz - 1]);
}

}  // namespace

void front_hits_on_grid(const TriangleBvh& bvh, const Eigen::Matrix3d& R_OP,
                        const Eigen::Vector3d& p_OP, double y0, double dy, int ny, const double* z,
                        int nz, double t_max, double* t) {
  std::fill(t, t + static_cast<size_t>(std::max(0, ny)) * std::max(0, nz), kInf);
  if (bvh.nodes.empty() || ny <= 0 || nz <= 0) return;
  if (!(t_max < kInf)) return cast_one_by_one(bvh, R_OP, p_OP, y0, dy, ny, z, nz, t_max, t);
  Eigen::Vector3d lo_P, hi_P;
  grid_slab(y0, dy, ny, z, nz, t_max, lo_P, hi_P);
  thread_local std::vector<GridRayCandidates::Candidate> candidates;
  candidates.clear();
  gather_candidates(bvh, R_OP, p_OP, lo_P, hi_P, candidates);
  cast_candidates(candidates, R_OP, p_OP, lo_P, hi_P, y0, dy, ny, z, nz, t_max, t);
}

void GridRayCandidates::gather(const TriangleBvh& bvh, const Eigen::Matrix3d& R_OP,
                               const Eigen::Vector3d& p_OP, const Eigen::Vector3d& lo_P,
                               const Eigen::Vector3d& hi_P) {
  bvh_ = &bvh;
  R_OP_ = R_OP, p_OP_ = p_OP, lo_P_ = lo_P, hi_P_ = hi_P;
  candidates_.clear();
  if (!bvh.nodes.empty()) gather_candidates(bvh, R_OP, p_OP, lo_P, hi_P, candidates_);
  gathered_ = true;
}

void GridRayCandidates::cast(double y0, double dy, int ny, const double* z, int nz, double t_max,
                             double* t) const {
  if (!gathered_) throw std::logic_error("GridRayCandidates::cast before gather");
  std::fill(t, t + static_cast<size_t>(std::max(0, ny)) * std::max(0, nz), kInf);
  if (bvh_->nodes.empty() || ny <= 0 || nz <= 0) return;
  if (!(t_max < kInf)) return cast_one_by_one(*bvh_, R_OP_, p_OP_, y0, dy, ny, z, nz, t_max, t);
  Eigen::Vector3d lo_P, hi_P;
  grid_slab(y0, dy, ny, z, nz, t_max, lo_P, hi_P);
  // Within the gathered slab, its candidates hold every triangle a walk for this one
  // would find (its box in O is within theirs), and any other they hold meets no ray of
  // this grid before t_max; past it, a walk of its own.
  if ((lo_P.array() >= lo_P_.array()).all() && (hi_P.array() <= hi_P_.array()).all())
    return cast_candidates(candidates_, R_OP_, p_OP_, lo_P, hi_P, y0, dy, ny, z, nz, t_max, t);
  thread_local std::vector<Candidate> own;
  own.clear();
  gather_candidates(*bvh_, R_OP_, p_OP_, lo_P, hi_P, own);
  cast_candidates(own, R_OP_, p_OP_, lo_P, hi_P, y0, dy, ny, z, nz, t_max, t);
}

}  // namespace quadgrasp
