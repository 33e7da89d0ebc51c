// A bounding volume hierarchy over a triangle mesh's faces, for casting rays.
//
// Built as a binary tree of axis-aligned boxes, split by the surface area heuristic over
// 12 bins of the centroids along the node's longest centroid axis, at most 4 triangles
// per leaf. Past depth 48 splits are at the median, so the depth is at most
// 48 + log2(faces) < 80. Kept with two of its levels in one node: a binary inner node's
// two children, or their children where they are inner, side by side (up to four, in
// depth-first order, their boxes as structure of arrays); the leaves are the binary
// tree's. A walk reads one node and tests four boxes where a binary one read three nodes
// for them (one ray on the 19k-face bottle: 94 ns, 277 with the binary nodes), in about
// a quarter as many nodes of 224 B (~30 B a face, as the binary ones took). At most 40
// nodes deep: a walk's stack of kWalkStack entries always suffices. Built once,
// O(n log n): 1.1 ms for 10k faces and 7.3 ms for 19k in the benchmark's runs
// (tests/bench/contact_bench.cc; 2.3 ms for 19k on warm memory).
// Immutable after the build: any number of threads may query one TriangleBvh at once.
//
// Queries use Möller–Trumbore and count only FRONT-face hits: the ray runs against the
// face's outward normal (counter-clockwise faces, Mesh's convention), i.e. where the
// ray ENTERS the solid. Back faces are where a ray leaves the solid; skipping them
// means a ray that starts inside a closed mesh reports where it enters the next solid
// part along it (not t = 0), and a pad ray is never stopped by the far side of a thin
// shell it has already crossed. Hits on shared edges and vertices are kept on both
// sides (inclusive barycentric tests), so a ray through an edge cannot slip through.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "core/common/mesh.h"

namespace quadgrasp {

struct TriangleBvh {
  // A face as Möller–Trumbore wants it: vertex 0 and the two edges from it.
  struct Triangle {
    Eigen::Vector3d v0, e1, e2;  // p_OV0, V1 − V0, V2 − V0 in O, metres
    int32_t face = 0;            // index into Mesh::faces
  };
  // A face as it is kept: its corners' indices into `vertices`, in the order Mesh::faces
  // gives them (so the same orientation), and its index into Mesh::faces; 16 bytes,
  // where a Triangle is 80.
  struct Corners {
    int32_t v[3];
    int32_t face;
  };
  // Up to four children side by side, in depth-first order (child k's box is lo[axis][k]
  // to hi[axis][k]): a leaf's triangles are faces[ref, ref + count); an inner child is
  // nodes[ref]. Unused places (count −1) come last.
  struct Node {
    double lo[3][4], hi[3][4];  // O, metres
    int32_t ref[4];             // leaf: its first triangle; inner: its index in nodes
    int32_t count[4];           // triangles in a leaf; 0 for an inner child; −1: no child
    // The four children's low (side 0) or high (side 1) bounds along an axis.
    const double* box_side(int axis, int side) const { return side ? hi[axis] : lo[axis]; }
    // Whether child k's box meets the closed box [a, b] (O, metres).
    [[gnu::always_inline]] bool meets(int k, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b) const {
      return lo[0][k] <= b[0] && hi[0][k] >= a[0] && lo[1][k] <= b[1] && hi[1][k] >= a[1] &&
             lo[2][k] <= b[2] && hi[2][k] >= a[2];
    }
  };
  // A walk's stack: a node pushes at most 4 entries for the 1 it pops, and the tree is
  // at most 40 nodes deep (the binary one < 80).
  static constexpr int kWalkStack = 4 * 128;
  // In depth-first order; nodes[0] holds the root's children (a root that is a leaf, of
  // a mesh of a few faces, as its only child); empty for an empty mesh.
  std::vector<Node> nodes;
  std::vector<Corners> faces;             // in leaf order: a subtree's faces side by side
  std::vector<Eigen::Vector3d> vertices;  // the corners' p_OV (O, m), in order of first use

  // Leaf-order face k as a Triangle: the edges are the same differences, so the same
  // bits, as a Triangle kept whole would hold.
  [[gnu::always_inline]] Triangle triangle(int32_t k) const {
    const Corners& c = faces[k];
    const Eigen::Vector3d& v0 = vertices[c.v[0]];
    return {v0, vertices[c.v[1]] - v0, vertices[c.v[2]] - v0, c.face};
  }
  // The faces [first, end) in leaf order under a child (ref, count) of a node: from its
  // leftmost leaf's first to its rightmost leaf's last.
  std::pair<int32_t, int32_t> faces_under(int32_t ref, int32_t count) const {
    int32_t left = ref, left_count = count, right = ref, right_count = count;
    while (left_count == 0) left_count = nodes[left].count[0], left = nodes[left].ref[0];
    while (right_count == 0) {
      const Node& n = nodes[right];
      int k = 3;
      while (n.count[k] < 0) --k;
      right = n.ref[k], right_count = n.count[k];
    }
    return {left, right + right_count};
  }
};

TriangleBvh build_triangle_bvh(const Mesh& mesh);

// A ray as the slab test takes it: its start, 1/d (zero components replaced by huge
// finite values, so that 0 · 1/d cannot make a NaN), and which of a box's faces it
// meets first along each axis: lo where 1/d ≥ 0, hi where it is negative. Rounding keeps
// (lo − p)·(1/d) ≤ (hi − p)·(1/d) for a positive 1/d and ≥ for a negative one, so the
// entry and exit are those of the test that computes both and swaps them, to the bit,
// without its branch per axis.
struct SlabRay {
  double p[3], inv_d[3];  // p_OS (O, metres); 1/d_O
  int near[3];            // the side of a box (Node::box_side) the ray meets first along the axis
  SlabRay(const Eigen::Vector3d& p_OS, const Eigen::Vector3d& d_O) {
    for (int i = 0; i < 3; ++i) {
      p[i] = p_OS[i];
      inv_d[i] = std::abs(d_O[i]) > 1e-300 ? 1 / d_O[i] : std::copysign(1e300, d_O[i]);
      near[i] = inv_d[i] < 0;
    }
  }
  // Where the ray enters a node's child k's box and leaves it, before t_max, for the
  // four at once (it meets the box when enter[k] ≤ leave[k]).
  [[gnu::always_inline]] void hits(const TriangleBvh::Node& node, double t_max, double enter[4],
                                   double leave[4]) const {
    const double* near_x = node.box_side(0, near[0]);
    const double* far_x = node.box_side(0, 1 - near[0]);
    const double* near_y = node.box_side(1, near[1]);
    const double* far_y = node.box_side(1, 1 - near[1]);
    const double* near_z = node.box_side(2, near[2]);
    const double* far_z = node.box_side(2, 1 - near[2]);
    for (int k = 0; k < 4; ++k) {
      const double ax = (near_x[k] - p[0]) * inv_d[0], bx = (far_x[k] - p[0]) * inv_d[0];
      const double ay = (near_y[k] - p[1]) * inv_d[1], by = (far_y[k] - p[1]) * inv_d[1];
      const double az = (near_z[k] - p[2]) * inv_d[2], bz = (far_z[k] - p[2]) * inv_d[2];
      double t0 = 0, t1 = t_max;
      t0 = ax > t0 ? ax : t0, t1 = bx < t1 ? bx : t1;
      t0 = ay > t0 ? ay : t0, t1 = by < t1 ? by : t1;
      t0 = az > t0 ? az : t0, t1 = bz < t1 ? bz : t1;
      enter[k] = t0, leave[k] = t1;
    }
  }
};

struct RayHit {
  double t = std::numeric_limits<double>::infinity();  // metres along the unit direction
  int32_t face = -1;                                   // Mesh face index, −1 for a miss
};

// Möller–Trumbore on one triangle, front faces only (the test first_front_hit() runs
// on each leaf triangle): the distance t along the ray p_OS + t·d_O at which it enters
// through the triangle, or NaN when it does not (back or edge-on face, outside the
// triangle by more than a relative 1e-12 of barycentric slack: a ray through a
// shared edge hits at least one side). t may be negative (an entry behind S).
// The part that depends only on the direction: pvec = d × e2 and det = e1·pvec
// (det = −d·(e1 × e2): positive exactly when the ray runs against the outward normal).
struct FrontFaceSetup {
  Eigen::Vector3d pvec;
  double det;
};
[[gnu::always_inline]] inline FrontFaceSetup front_face_setup(const TriangleBvh::Triangle& tri,
                                                              const Eigen::Vector3d& d_O) {
  const Eigen::Vector3d pvec = d_O.cross(tri.e2);
  return {pvec, tri.e1.dot(pvec)};
}
// The rest, for one ray start (rays that share d_O share the setup: the same numbers).
[[gnu::always_inline]] inline double front_face_entry(const TriangleBvh::Triangle& tri,
                                                      const FrontFaceSetup& setup,
                                                      const Eigen::Vector3d& p_OS,
                                                      const Eigen::Vector3d& d_O) {
  constexpr double kSlack = 1e-12;
  constexpr double kMiss = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d& pvec = setup.pvec;
  const double det = setup.det;
  if (!(det > 0)) return kMiss;
  const Eigen::Vector3d tvec = p_OS - tri.v0;
  const double u = tvec.dot(pvec);
  if (u < -kSlack * det || u > det * (1 + kSlack)) return kMiss;
  const Eigen::Vector3d qvec = tvec.cross(tri.e1);
  const double v = d_O.dot(qvec);
  if (v < -kSlack * det || u + v > det * (1 + kSlack)) return kMiss;
  return tri.e2.dot(qvec) / det;
}
[[gnu::always_inline]] inline double front_face_entry(const TriangleBvh::Triangle& tri,
                                                      const Eigen::Vector3d& p_OS,
                                                      const Eigen::Vector3d& d_O) {
  return front_face_entry(tri, front_face_setup(tri, d_O), p_OS, d_O);
}

// The nearest front-face hit with 0 ≤ t < t_max of the ray p_OS + t·d_O from its start S
// (d_O unit, O frame), or a miss. t_max lets a caller that only cares about near hits stop early.
RayHit first_front_hit(const TriangleBvh& bvh, const Eigen::Vector3d& p_OS,
                       const Eigen::Vector3d& d_O,
                       double t_max = std::numeric_limits<double>::infinity());

}  // namespace quadgrasp
