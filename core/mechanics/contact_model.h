// Pressing one soft pad onto a surface: where it first touches, the Winkler pressure
// field, and its integrals (DESIGN §1.5, the paper's §V).
//
// Pad frame P (X_OP = pose of P in the object frame O): origin at the pad's centre;
// x_P = the closing direction, from the pad towards the object; y_P = the pad's width
// direction, z_P = its length direction. The pad is the rectangle |y| ≤ w/2, |z| ≤ l/2
// in the plane x_P = 0, and should start clear of the object (a ray that starts inside
// a quadric reads t = 0; one inside a mesh is not detected). Only the columns of R_OP
// are used, so either handedness works.
//
// Each pad point (0, y, z)_P casts a ray along +x_P; t(y, z) is where it enters the
// solid. The pad moves along x_P until it first touches (t_min = min t) and then δ
// further; h = t − t_min and the pressure is s = k·max(0, δ − h). Reported with k = 1:
// the normal force is k·force_integral_m3, the largest tangential force μ times that,
// the largest frictional moment μ·k·force_integral_m3·e_n. r in e_n is measured from
// the centre of pressure (DESIGN §1.5), not from the pad's centre.
//
// Sampling (PadSampling): a coarse lattice of nodes over the whole pad, its edges and
// corners included, finds the first touch and the pressed region's bounding box; the
// first touch is then refined by parabolas through extra rays (at most 24; an edge or
// corner minimum is found too); a fine grid of cells over the box (grown by one coarse
// span, clipped to the pad, aligned so the pad's own edges are cell edges) carries the
// indentation to integrate_pressure() (pad_pressure.h: midpoint rule with its leading
// error terms, edge cells integrated on sub-points). Defaults: 12 coarse spans along
// the longer side (8 × 13 = 104 rays on a 22 × 38 mm pad) and about 256 fine cells
// (plus a ring of one cell around the box): e_n within 0.3 % and the area within
// 0.5 % of a converged integration on the analytic tests (tests/contact_model_test.cc
// pins 0.5 %), 7-9 µs per pad on a quadric (tests/bench/contact_bench.cc). Raise
// fine_cells for more: the error falls as 1/fine_cells. A patch narrower than a coarse
// span that is not the first touch, and lies between nodes, can be missed. On a mesh the
// coarse lattice (bounded by its corner and centre rays + δ) and each fine grid are
// cast as one batch (core/geometry/grid_rays.h): the same distances as ray by ray,
// about 33 µs per pad on the shipped bottle instead of 110.
//
// Pure functions; thread-safe (scratch buffers are thread_local).
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <limits>
#include <string_view>

#include "core/geometry/ray_surfaces.h"

namespace quadgrasp {

struct PressureGrid;  // pad_pressure.h

struct PadSampling {
  int coarse_spans = 12;  // coarse node spacing = the pad's longer side / coarse_spans
  int fine_cells = 256;   // about this many cells over the pressed region's box
  // Whether to name the pressed region's StressModel (a quadratic fit to it, ~4 % of a
  // plan's instructions). false leaves every pad's stress_model `general`: for presses
  // whose contacts nobody sees (the planner's quadric screening and robust figures).
  bool name_stress_model = true;
};

// CC1: the pressed region is one patch; CC2: two or more (a flat pad bridging a waist).
enum class ContactCondition { CC1, CC2 };
std::string_view to_string(ContactCondition condition);

// The shape of h over the pressed region, from a quadratic fit h ≈ ½ κᵢ uᵢ² + ... (its
// principal curvatures κ₁ ≥ κ₂). A curvature counts as ≈ 0 when it changes h by less
// than 10 % of δ across the pressed region.
//   paraboloid_of_revolution  κ₁, κ₂ > 0 (an ellipsoid, a sphere)
//   parabolic_cylinder        κ₁ > 0, κ₂ ≈ 0 (along a cylinder)
//   hyperbolic_paraboloid     κ₁ > 0 > κ₂, or two patches (a waist, a constriction)
//   uniform                   κ₁, κ₂ ≈ 0 and h nearly constant (a flat face pressed flat)
//   general                   anything else: a poor fit (rms > 10 % δ), a tilted flat
//                             face (h linear, so the pressure is not uniform), a concave
//                             surface, or too few samples
enum class StressModel {
  paraboloid_of_revolution,
  parabolic_cylinder,
  hyperbolic_paraboloid,
  uniform,
  general
};
std::string_view to_string(StressModel model);

// Field names follow the plan answer's contacts[] (DESIGN §3) where there is one:
// position = p_OC (C, the centre of pressure), normal = n_O (outward).
struct PadContact {
  bool touched = false;  // false: no ray of the pad hits the surface; the rest is unset.
                         // A grazing touch (first touch found, nothing pressed) is
                         // touched with zero force, e_n and area.
  double first_touch_m = std::numeric_limits<double>::infinity();  // t_min along x_P
  double force_integral_m3 = 0;  // ∫∫ max(0, δ − h) dA: the indented volume
  double e_n = 0;                // m, ∫∫ r s / ∫∫ s with r from the centre of pressure
  double area = 0;               // m², where s > 0
  int regions = 0;               // pressed patches, specks under 2 % of the area ignored
  ContactCondition condition = ContactCondition::CC1;
  StressModel stress_model = StressModel::general;
  // The centre of pressure C on the first-touch plane x_P = t_min (the surface side of
  // the pad), in O; and in pad coordinates.
  Eigen::Vector3d p_OC = Eigen::Vector3d::Zero();
  double cop_y_m = 0, cop_z_m = 0;
  // The contact normal in O, outward from the object: −x_P, the pad's face normal
  // (pads stay parallel), which is the object's outward normal at a contact between
  // smooth surfaces. The pad pushes the other way, along x_P.
  Eigen::Vector3d n_O = Eigen::Vector3d::Zero();
};

// Throws std::invalid_argument unless width, length and closing depth are positive
// and finite and the sample counts are at least 1. With `field`, also the pressure field
// the figures were integrated from: the last fine grid's indentations g = δ − h at its
// cell centres, in pad coordinates (pad_pressure.h; the pressure is k·max(0, g); left
// empty when nothing is touched).
PadContact press_pad(const QuadricRaySurface& surface_O, const Eigen::Isometry3d& X_OP,
                     double width_m, double length_m, double closing_depth_m,
                     const PadSampling& sampling = {}, PressureGrid* field = nullptr);
PadContact press_pad(const MeshRaySurface& surface_O, const Eigen::Isometry3d& X_OP, double width_m,
                     double length_m, double closing_depth_m, const PadSampling& sampling = {},
                     PressureGrid* field = nullptr);

// Any other surface: cast(p_OS, d_O, t_max) returns the entry distance of the ray
// from S, p_OS + t·d_O, or anything ≥ t_max (+inf) when it does not enter before t_max.
using RayCaster =
    std::function<double(const Eigen::Vector3d& p_OS, const Eigen::Vector3d& d_O, double t_max_m)>;
PadContact press_pad(const RayCaster& cast, const Eigen::Isometry3d& X_OP, double width_m,
                     double length_m, double closing_depth_m, const PadSampling& sampling = {});

}  // namespace quadgrasp
