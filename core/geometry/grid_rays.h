// Many parallel rays from a regular grid of points on one plane (a pad's fine cells)
// against a TriangleBvh, answered together: the triangles that can be hit before t_max
// are found in one walk of the BVH and each is tested only against the rays whose start
// lies under it. Every ray gets exactly what first_front_hit() gives it alone (the same
// Möller–Trumbore arithmetic on the same ray), for a fraction of the cost when the rays
// are many and t_max is short: one BVH walk instead of one per ray.
//
// Plane frame P in the object frame O: R_OP's columns are x_P (the rays' direction,
// unit), y_P and z_P; p_OP the plane's origin. Ray (i, j) starts at
// p_OP + y_i·y_P + z_j·z_P with y_i = y0 + i·dy (i < ny) and z_j = z[j] (j < nz, z
// ascending), and t[j·ny + i] is its nearest front-face entry with 0 ≤ t < t_max, or
// +inf. Every length (p_OP, y0, dy, z, t_max, t) in metres. Thread-safe (scratch buffers are
// thread_local).
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "core/geometry/triangle_bvh.h"

namespace quadgrasp {

void front_hits_on_grid(const TriangleBvh& bvh, const Eigen::Matrix3d& R_OP,
                        const Eigen::Vector3d& p_OP, double y0, double dy, int ny, const double* z,
                        int nz, double t_max, double* t);

// The same for several grids on one plane, from one walk: a pad pressed on a mesh casts
// its coarse lattice, its fine grid and maybe finer ones over a part of it, each a
// front_hits_on_grid() over the pad's slab or less. gather() finds the front faces under
// a slab lo ≤ (x, y, z)_P ≤ hi once; cast() answers a grid whose slab it covers from
// them, exactly as front_hits_on_grid() does (the same triangles, tested in the same
// order), and one it does not cover with a walk of its own. Not thread-safe: one per
// thread.
class GridRayCandidates {
 public:
  void gather(const TriangleBvh& bvh, const Eigen::Matrix3d& R_OP, const Eigen::Vector3d& p_OP,
              const Eigen::Vector3d& lo_P, const Eigen::Vector3d& hi_P);
  bool gathered() const { return gathered_; }
  void clear() { gathered_ = false; }
  void cast(double y0, double dy, int ny, const double* z, int nz, double t_max, double* t) const;

  // A front face found, with its corners' box in P and Möller–Trumbore's part that
  // depends only on the rays' common direction.
  struct Candidate {
    TriangleBvh::Triangle tri;
    FrontFaceSetup setup;
    Eigen::Vector3d lo_P, hi_P;
  };

 private:
  const TriangleBvh* bvh_ = nullptr;
  Eigen::Matrix3d R_OP_;
  Eigen::Vector3d p_OP_, lo_P_, hi_P_;
  bool gathered_ = false;
  std::vector<Candidate> candidates_;
};

}  // namespace quadgrasp
