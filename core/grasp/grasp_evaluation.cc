#include "core/grasp/grasp_evaluation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/geometry/in_frame.h"
#include "core/geometry/mesh_inside.h"
#include "core/mechanics/stability.h"

namespace quadgrasp {

std::string_view to_string(ContactModelKind kind) {
  return kind == ContactModelKind::mesh ? "mesh" : "quadric";
}

std::string_view to_string(RejectReason reason) {
  switch (reason) {
    case RejectReason::none:
      return "none";
    case RejectReason::width:
      return "width";
    case RejectReason::no_contact:
      return "no_contact";
    case RejectReason::off_target:
      return "off_target";
    case RejectReason::collision:
      return "collision";
    case RejectReason::obstacle:
      return "obstacle";
    case RejectReason::degenerate_contact:
      return "degenerate_contact";
    case RejectReason::not_force_closure:
      return "not_force_closure";
  }
  return "none";
}

Eigen::Isometry3d open_pad_frame(const Eigen::Isometry3d& X_OG, int k, double max_opening_m) {
  Eigen::Isometry3d X_GP = Eigen::Isometry3d::Identity();
  X_GP.translation() = Eigen::Vector3d(k * max_opening_m / 2, 0, 0);
  X_GP.linear().col(0) = Eigen::Vector3d(-k, 0, 0);
  X_GP.linear().col(1) = Eigen::Vector3d::UnitY();
  X_GP.linear().col(2) = Eigen::Vector3d::UnitZ();
  return X_OG * X_GP;
}

namespace {

// The mesh's first touch for a pad, over a coarse lattice that includes the pad's
// edges and corners: nearest hit on anything and nearest hit on the target clusters
// (the same when there is no target). Between lattice nodes a convex surface can come
// closer by its sag, (spacing/2)²/2R: 1.3 mm for a 12 mm neck, inside the refit's 3 mm reach.
struct MeshTouch {
  double any = kNoHit, target = kNoHit;
};

// Each ray looks only as far as a hit could still matter: a hit no nearer than the
// target's changes neither figure (any <= target), nor does one closing_depth or more
// past the nearest hit (a target there is off target, as is none): the same two
// figures, or the same rejection, as casting every ray to the end, in any order. The
// pad's centre goes first: on a surface it is often the nearest, and the others then
// look only that far.
MeshTouch mesh_touch(const GraspSurfaces& s, const Eigen::Isometry3d& X_OP,
                     const GripperParams& g) {
  constexpr int ny = 3, nz = 5, centre = (ny / 2) * nz + nz / 2;
  MeshTouch touch;
  const Eigen::Vector3d d = X_OP.linear().col(0);
  for (int k = 0; k < ny * nz; ++k) {
    const int node = k == 0 ? centre : k <= centre ? k - 1 : k;  // the centre, then the rest
    const int iy = node / nz, iz = node % nz;
    const double y = g.pad_width * (double(iy) / (ny - 1) - 0.5),
                 z = g.pad_length * (double(iz) / (nz - 1) - 0.5);
    const Eigen::Vector3d p = X_OP * Eigen::Vector3d(0, y, z);
    // Twice the depth and a nanometre past the nearest hit: clear of rounding in the
    // test evaluate_grasp() makes of them, however small the depth.
    const double reach = std::min(touch.target, touch.any + 2 * g.closing_depth + 1e-9);
    const RayHit hit = first_front_hit(s.mesh_surface->bvh, p, d, reach);
    if (hit.face < 0) continue;
    touch.any = std::min(touch.any, hit.t);
    if (s.target_clusters.empty() ||
        std::binary_search(s.target_clusters.begin(), s.target_clusters.end(),
                           (*s.cluster_of_face)[hit.face]))
      touch.target = std::min(touch.target, hit.t);
  }
  return touch;
}

// The target's faces within reach of a pad that first touched at t0, refitted: one
// piece per cluster (each on its side of a constriction's cutting plane), valid only
// in the pad's reach.
// Empty when the faces are too few, or when some group fits no quadric well (rms
// error over a tenth of the closing depth): the pad is then pressed on the mesh.
QuadricRaySurface local_pad_surface(const GraspSurfaces& s, const Eigen::Isometry3d& X_OP,
                                    double t0, const GripperParams& g) {
  constexpr double kBefore = 0.003, kAfter = 0.003, kSide = 0.001;
  OrientedBox reach;  // in the pad frame (B = P, S = O)
  reach.R_BS = X_OP.linear().transpose();
  reach.p_SB = X_OP.translation();
  reach.lo = Eigen::Vector3d(t0 - kBefore, -g.pad_width / 2 - kSide, -g.pad_length / 2 - kSide);
  reach.hi = Eigen::Vector3d(t0 + g.closing_depth + kAfter, g.pad_width / 2 + kSide,
                             g.pad_length / 2 + kSide);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d u((corner & 1) ? reach.hi.x() : reach.lo.x(),
                            (corner & 2) ? reach.hi.y() : reach.lo.y(),
                            (corner & 4) ? reach.hi.z() : reach.lo.z());
    const Eigen::Vector3d p = X_OP * u;
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  thread_local std::vector<int32_t> candidates, own;
  candidates.clear();
  const TriangleBvh& bvh = s.mesh_surface->bvh;
  leaves_with_centroid_in_box(bvh, lo, hi, candidates);
  const Eigen::Matrix3d R_OP = X_OP.linear();
  const Eigen::Vector3d x_P = R_OP.col(0);
  // The faces facing the pad with their centroid in reach, grouped by cluster (one
  // group without a constriction), with the centroid's (y, z) on the pad.
  struct Kept {
    int32_t group, face, slot;  // slot: the face's place in the face moments
    double y, z;
    bool operator<(const Kept& o) const {
      return group != o.group ? group < o.group : face < o.face;
    }
  };
  thread_local std::vector<Kept> kept;
  kept.clear();
  const FaceMoments& fm = *s.face_moments;
  FaceMoments::Figures scratch;
  for (int32_t k : candidates) {
    const int32_t f = bvh.faces[k].face, slot = fm.slot_of(f, k);
    const FaceMoments::Figures& face = fm.in_slot(slot, scratch);
    if (face.normal().dot(x_P) >= 0) continue;  // faces away from the pad
    const Eigen::Vector3d u = in_frame(R_OP, face.centroid() - reach.p_SB);  // in P
    if ((u.array() < reach.lo.array()).any() || (u.array() > reach.hi.array()).any()) continue;
    int32_t group = 0;
    if (s.cluster_of_face && !s.target_clusters.empty()) {
      const int32_t cluster = (*s.cluster_of_face)[f];
      if (!std::binary_search(s.target_clusters.begin(), s.target_clusters.end(), cluster))
        continue;
      if (s.ccp) group = cluster;
    }
    kept.push_back({group, f, slot, u.y(), u.z()});
  }
  if (s.ccp) std::sort(kept.begin(), kept.end());  // one group otherwise: no order needed
  QuadricRaySurface surface;
  for (size_t i = 0; i < kept.size();) {
    size_t j = i;
    own.clear();
    // The fit may only press where its faces are: its box across the pad is their
    // centroids' footprint grown by half a face (a fit to a strip along one pad edge
    // must not extrapolate across the pad).
    OrientedBox box = reach;
    box.lo.tail<2>().setConstant(1e300), box.hi.tail<2>().setConstant(-1e300);
    for (; j < kept.size() && kept[j].group == kept[i].group; ++j) {
      own.push_back(kept[j].slot);
      box.lo.tail<2>() = box.lo.tail<2>().cwiseMin(Eigen::Vector2d(kept[j].y, kept[j].z));
      box.hi.tail<2>() = box.hi.tail<2>().cwiseMax(Eigen::Vector2d(kept[j].y, kept[j].z));
    }
    if (own.size() >= 3) {
      if (auto fit = fit_faces(fm, own)) {
        if (fit->rms_error_m > 0.1 * g.closing_depth) return {};
        box.lo.tail<2>().array() -= fm.refit().half_face_size_m;
        box.hi.tail<2>().array() += fm.refit().half_face_size_m;
        QuadricPiece piece{fit->f_O, box, std::nullopt};
        if (s.ccp) {
          const Eigen::Vector3d n = (kept[i].group == s.ccp_cluster ? 1.0 : -1.0) * s.ccp->normal;
          piece.half_space = HalfSpace{n, n.dot(s.ccp->point)};
        }
        surface.pieces.push_back(std::move(piece));
      }
    }
    i = j;
  }
  return surface;
}

// Every figure a pad reports is a number (press_pad keeps them finite on any surface it
// can sample; this is the guard for whatever it cannot).
bool figures_finite(const PadContact& pad) {
  return std::isfinite(pad.force_integral_m3) && std::isfinite(pad.e_n) && pad.e_n >= 0 &&
         std::isfinite(pad.area) && pad.area >= 0 && pad.p_OC.allFinite() && pad.n_O.allFinite();
}

// Whether the open pad's face (the origin of X_OP) lies inside the object.
bool starts_inside(const GraspSurfaces& s, const Eigen::Isometry3d& X_OP) {
  return inside_mesh(s.mesh_surface->bvh, X_OP.translation(), -X_OP.linear().col(0));
}

}  // namespace

bool is_canonical_grasp_pose(const Eigen::Isometry3d& X_OG) {
  const Eigen::Vector3d z = X_OG.linear().col(2);
  for (int i = 0; i < 3; ++i) {
    if (z[i] > 0) return true;
    if (z[i] < 0) return false;
  }
  return true;  // no direction (zeros or NaN): left as it is, and so is its half turn
}

Eigen::Isometry3d half_turned(const Eigen::Isometry3d& X_OG) {
  Eigen::Isometry3d X = X_OG;
  X.linear().col(1) = -X_OG.linear().col(1);
  X.linear().col(2) = -X_OG.linear().col(2);
  return X;
}

GraspEvaluation half_turned(GraspEvaluation e) {
  e.X_OG = half_turned(e.X_OG);
  for (PadContact& pad : e.contacts) pad.cop_y_m = -pad.cop_y_m, pad.cop_z_m = -pad.cop_z_m;
  return e;
}

GraspEvaluation evaluate_grasp(const Eigen::Isometry3d& X_OG, const GraspSurfaces& s,
                               const GripperParams& g, const PadSampling& sampling) {
  if (s.model == ContactModelKind::quadric && !s.face_moments)
    throw std::invalid_argument("evaluate_grasp: the quadric contact model needs face moments");
  if (!is_canonical_grasp_pose(X_OG))
    return half_turned(evaluate_grasp(half_turned(X_OG), s, g, sampling));
  GraspEvaluation out;
  out.X_OG = X_OG;
  const double start = g.max_opening / 2;
  double t[2];
  for (int i = 0; i < 2; ++i) {
    const int k = i == 0 ? 1 : -1;
    const Eigen::Isometry3d X_OP = open_pad_frame(X_OG, k, g.max_opening);
    // The mesh says where the pad first touches, and whether that is the target.
    const MeshTouch touch = mesh_touch(s, X_OP, g);
    if (!std::isfinite(touch.any)) {
      // Nothing ahead of a pad that starts inside the object: wider than the stroke.
      out.reject = starts_inside(s, X_OP) ? RejectReason::width : RejectReason::no_contact;
      return out;
    }
    if (!std::isfinite(touch.target) || touch.any < touch.target - g.closing_depth) {
      out.reject = RejectReason::off_target;
      return out;
    }
    PadContact& pad = out.contacts[i];
    if (s.model == ContactModelKind::quadric) {
      // Quadrics fitted to the target's faces within reach of that first touch.
      const QuadricRaySurface local = local_pad_surface(s, X_OP, touch.target, g);
      pad = local.pieces.empty()
                ? press_pad(*s.mesh_surface, X_OP, g.pad_width, g.pad_length, g.closing_depth,
                            sampling)
                : press_pad(local, X_OP, g.pad_width, g.pad_length, g.closing_depth, sampling);
    } else {
      pad = press_pad(*s.mesh_surface, X_OP, g.pad_width, g.pad_length, g.closing_depth, sampling);
    }
    if (!pad.touched || !std::isfinite(pad.first_touch_m)) {
      out.reject = RejectReason::no_contact;
      return out;
    }
    if (!figures_finite(pad)) {
      out.reject = RejectReason::degenerate_contact;
      return out;
    }
    t[i] = pad.first_touch_m;
    // A pad that starts inside the object: the object is wider than the stroke there.
    if (t[i] <= 0 || starts_inside(s, X_OP)) {
      out.reject = RejectReason::width;
      return out;
    }
  }
  out.width_m = 2 * start - t[0] - t[1];
  if (out.width_m - 2 * g.closing_depth < g.min_opening) {
    out.reject = RejectReason::width;
    return out;
  }
  out.X_OG.translation() = X_OG * Eigen::Vector3d((t[1] - t[0]) / 2, 0, 0);
  out.stability_index = stability_index(g.friction, out.contacts[0].e_n, out.contacts[1].e_n);
  if (!std::isfinite(out.stability_index) || !std::isfinite(out.width_m) ||
      !out.X_OG.matrix().allFinite())
    out.reject = RejectReason::degenerate_contact;
  return out;
}

}  // namespace quadgrasp
