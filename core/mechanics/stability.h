// Grasp scores from the pads' contacts (DESIGN §1.5).
//
// stability_index = μ (e_n,1 + e_n,2): the torque about the grasp axis the two soft
// pads resist per newton of grip force (N·m/N = m); ranking is by it.
//
// epsilon: the Ferrari-Canny quality of the grasp wrench space of soft contacts. Each
// contact's limit surface f_t² + τ_n²/e_n² ≤ μ² p² (the paper's eq. 5) at unit normal
// force is sampled by kLimitSurfaceEdges wrenches (directions on the unit sphere of
// (f_t1, f_t2, τ_n/e_n), spread by a Fibonacci lattice); torques are taken about the
// object's centre of mass and divided by the largest centroid-to-vertex distance (as
// GraspIt does), so epsilon is dimensionless. The wrench space is the convex hull of
// both contacts' samples (qhull); epsilon is the distance from the origin to its
// boundary, 0 when the origin is not strictly inside (no force closure). Thread-safe.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/common/mesh.h"

namespace quadgrasp {

// qhull in 6-D costs ~70 µs for 2 × 6 wrenches, ~130-170 µs for 2 × 8 and milliseconds for
// 2 × 16 (tests/bench/stability_bench), so 6; the planner computes epsilon only for the
// grasps it returns.
constexpr int kLimitSurfaceEdges = 6;

// A pad's contact C as the wrench space sees it. The push is the opposite of the
// object's outward normal (PadContact::n_O): push_direction_O = −n_O.
struct SoftContact {
  Eigen::Vector3d p_OC;              // contact point (the pad's centre of pressure), metres
  Eigen::Vector3d push_direction_O;  // unit direction of the pad's push on the object (inward)
  double e_n_m = 0;                  // torsional eccentricity, metres
};

double stability_index(double friction, double e_n1_m, double e_n2_m);

double ferrari_canny_epsilon(const std::vector<SoftContact>& contacts, double friction,
                             const Eigen::Vector3d& p_OOcm, double torque_scale_m,
                             int edges = kLimitSurfaceEdges);

// Volume centroid Ocm of a closed mesh O (area centroid when it encloses no volume) and
// the largest distance from it to a vertex. Summed about the mesh's bounding-box centre, so
// it is as exact 1 km from the origin as at it (and so is the epsilon taken about it).
// volume_m3 is the enclosed volume (|signed volume|, so an inside-out mesh has the same);
// closed: every edge is shared by exactly two faces that traverse it in opposite
// directions (a watertight, consistently oriented surface): only then are volume_m3 and
// a volume centroid meaningful. parts: the mesh's pieces, faces joined through shared
// vertices (two cans in one file are 2; a bottle and a cap shell that only touch it,
// also 2): the centroid is that of them all, as of one rigid object.
// open_edges: when it is not closed, how many edges make it so (used by one face only,
// or twice in one direction), and one of them, an_open_edge (its corners in O, metres),
// for the error that says where.
struct MassProperties {
  Eigen::Vector3d p_OOcm = Eigen::Vector3d::Zero();  // the centre of mass Ocm in O, metres
  double max_radius_m = 0;
  double volume_m3 = 0;
  bool closed = false;
  size_t parts = 0;
  size_t open_edges = 0;
  std::array<Eigen::Vector3d, 2> an_open_edge{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};
MassProperties mass_properties(const Mesh& mesh);

}  // namespace quadgrasp
