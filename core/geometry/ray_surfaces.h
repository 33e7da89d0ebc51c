// Surfaces a pad's rays are cast onto (DESIGN §1.5, the `quadric` and `mesh` contact
// models). Each answers, for a ray p + t·d (d a unit vector), the distance t ≥ 0 at
// which the ray first ENTERS the solid, or +inf.
//
// QuadricRaySurface: one or more quadric pieces f(x) = 0 with f > 0 outside and f < 0
// inside the solid (the orientation segment() guarantees; orient_outward() makes it).
// A piece may be limited by a box in its canonical coordinates (hits outside are
// ignored: the fit is only trusted near its cluster) and by a half-space n·x ≥ c
// (hits behind are ignored: at a constriction each ray uses the quadric on its side of
// the common cutting plane). The nearest valid entry over all pieces wins. A ray that
// starts inside a piece (f < 0 at a valid origin) gets t = 0.
//
// MeshRaySurface: a triangle mesh through a TriangleBvh; the nearest front-face hit,
// i.e. where the ray enters the solid (see triangle_bvh.h for why back faces are
// skipped). Unlike the quadric, a ray starting inside the mesh is not reported as 0.
//
// Plain data and free functions; all queries are const and thread-safe. Frames: the
// surfaces live in the object frame O unless re-expressed with expressed_in().
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "core/common/mesh.h"
#include "core/geometry/canonical_form.h"
#include "core/geometry/quadric_fit.h"
#include "core/geometry/triangle_bvh.h"

namespace quadgrasp {

constexpr double kNoHit = std::numeric_limits<double>::infinity();

// A box with its own frame B, written in the surface's frame S (O, or the pad frame P
// once expressed_in() it): valid where lo ≤ u ≤ hi, with u = R_BS·(p_SQ − p_SB) the
// coordinates of a point Q in B. A cluster's box (canonical_box()) has B = its
// canonical frame C; a pad's reach (grasp_evaluation.cc) has B = the pad frame P.
struct OrientedBox {
  Eigen::Matrix3d R_BS = Eigen::Matrix3d::Identity();  // rows: B's unit axes in S
  Eigen::Vector3d p_SB = Eigen::Vector3d::Zero();      // B's origin in S, metres
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // in B, metres

  [[gnu::always_inline]] bool contains(const Eigen::Vector3d& p_SQ) const {
    const Eigen::Vector3d u = R_BS * (p_SQ - p_SB);
    return (u.array() >= lo.array()).all() && (u.array() <= hi.array()).all();
  }
};
// A cluster's extent (CanonicalForm::extent_min/max) grown by margin_m on every side,
// in its canonical frame (B = C, S = O).
OrientedBox canonical_box(const CanonicalForm& form, double margin_m);

// Valid where n·p ≥ c.
struct HalfSpace {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();  // unit normal
  double c = 0;                                  // metres
  bool contains(const Eigen::Vector3d& p) const { return n.dot(p) >= c; }
};

struct QuadricPiece {
  QuadricCoefficients f = QuadricCoefficients::Zero();  // f > 0 outside, metres
  std::optional<OrientedBox> box;
  std::optional<HalfSpace> half_space;

  // Inlined: a ray row tests every hit (the call cost ~3 % of a plan).
  [[gnu::always_inline]] bool valid(const Eigen::Vector3d& p) const {
    return (!box || box->contains(p)) && (!half_space || half_space->contains(p));
  }
};

struct QuadricRaySurface {
  std::vector<QuadricPiece> pieces;
};

struct MeshRaySurface {
  TriangleBvh bvh;
};
MeshRaySurface make_mesh_ray_surface(const Mesh& mesh);

// f signed so that its gradient agrees with the area-weighted outward normals of the
// given faces (Mesh's counter-clockwise convention): f > 0 outside near them.
QuadricCoefficients orient_outward(const QuadricCoefficients& f, const Mesh& mesh,
                                   const std::vector<int32_t>& faces);

// f_P(p_P) = f_O(X_OP·p_P): the same surface written in frame P.
QuadricCoefficients expressed_in(const QuadricCoefficients& f_O, const Eigen::Isometry3d& X_OP);
// Every piece (coefficients, box, half-space) re-expressed in frame P.
QuadricRaySurface expressed_in(const QuadricRaySurface& surface_O, const Eigen::Isometry3d& X_OP);

// The entry root of f(t) = A t² + B t + C: the t where f falls through 0 (from + to −),
// i.e. (−B − sqrt(B² − 4AC)) / 2A, computed without cancellation and without dividing
// by A when B ≤ 0, so A ≈ 0 (a plane, a ray along a cylinder's axis) degrades
// smoothly into the linear root −C/B. +inf when there is no crossing (no real root, or
// f never falls); the result may be negative (an entry behind the ray's origin).
inline double quadratic_entry(double A, double B, double C) {
  const double disc = B * B - 4 * A * C;
  if (!(disc > 0)) return kNoHit;  // no root, or a tangent touch that never enters
  const double s = std::sqrt(disc);
  if (B <= 0) return 2 * C / (s - B);  // s − B ≥ s > 0
  if (A == 0) return kNoHit;           // f rises linearly: never enters ahead or behind
  return -(B + s) / (2 * A);
}

// Entry of the ray p + t·d (d unit) into one piece / the nearest over all pieces.
double ray_entry(const QuadricPiece& piece, const Eigen::Vector3d& p, const Eigen::Vector3d& d);
double ray_entry(const QuadricRaySurface& surface, const Eigen::Vector3d& p,
                 const Eigen::Vector3d& d);
// Nearest front-face entry of the ray from S, p_OS + t·d_O, with t < t_max (a caller that only
// needs near hits saves the far traversal), else +inf.
double ray_entry(const MeshRaySurface& surface, const Eigen::Vector3d& p_OS,
                 const Eigen::Vector3d& d_O, double t_max = kNoHit);

// The hot path of pressing a pad: a piece expressed in the pad frame P, ray from
// (0, y, z)_P along +x_P. f(t) = A t² + B t + C with A = f_x², B = f_xy y + f_zx z +
// f_x, C = f(0, y, z): a handful of multiplies, no frame change per ray.
inline double ray_entry_along_x(const QuadricPiece& piece_P, double y, double z) {
  const QuadricCoefficients& f = piece_P.f;
  const double A = f[0];
  const double B = f[3] * y + f[5] * z + f[6];
  const double C = (f[1] * y + f[4] * z + f[7]) * y + (f[2] * z + f[8]) * z + f[9];
  if (C < 0) {
    if (piece_P.valid({0, y, z})) return 0;
  }
  const double t = quadratic_entry(A, B, C);
  if (!(t >= 0) || t == kNoHit) return kNoHit;
  return piece_P.valid({t, y, z}) ? t : kNoHit;
}

inline double ray_entry_along_x(const QuadricRaySurface& surface_P, double y, double z) {
  double best = kNoHit;
  for (const QuadricPiece& piece : surface_P.pieces)
    best = std::min(best, ray_entry_along_x(piece, y, z));
  return best;
}

// A row of those rays, from (0, y0 + i·dy, z)_P for i < n, into t[0, n). Same answers
// as ray_entry_along_x; the loop has no data-dependent branches on its common path, so
// the square roots and divisions of successive rays overlap. Rays whose hit is off a
// piece's box or half-space are redone one by one.
void ray_entries_along_x(const QuadricRaySurface& surface_P, double y0, double dy, int n, double z,
                         double* t);

}  // namespace quadgrasp
