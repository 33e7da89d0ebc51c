// Contact finding and scoring of one grasp pose (DESIGN §1.5).
//
// Both pads start open, their faces at x_G = ±max_opening/2, and close along x_G
// independently until each first touches the object, then closing_depth further. The
// width is the distance between the two first-touch planes; the pose is re-centred so
// that its TCP lies midway between them (both fingers touch at the same moment and the
// object is not pushed).
//
// Each pad first casts a coarse lattice of rays on the mesh (3 × 5, edges included):
// where it touches, and whether that is the target (the candidate's clusters; without
// a source, anything). The `quadric` model then fits quadrics to the target's faces
// within reach of that touch (local_surface.h) and presses the pad on them (on the
// triangles where no quadric fits them); the `mesh` model presses it on the triangles. Rejections,
// in the order checked:
//   no_contact  a pad touches nothing
//   off_target  another surface is touched at least closing_depth before the target
//               (or the target not at all)
//   degenerate_contact  a pad's figures (force, e_n, area, centre of pressure) or the
//               index are not finite numbers: nothing that cannot be computed is ranked
//   width       a pad starts inside the object (it is wider than the stroke there) or
//               the pads would close below min_opening
// Thread-safe; allocation-light (the hot path of planning).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "core/geometry/ray_surfaces.h"
#include "core/grasp/candidates.h"
#include "core/grasp/gripper.h"
#include "core/grasp/local_surface.h"
#include "core/mechanics/contact_model.h"
#include "core/segmentation/segmentation.h"

namespace quadgrasp {

enum class ContactModelKind { quadric, mesh };
std::string_view to_string(ContactModelKind kind);

// degenerate_contact: a pad's figures cannot be computed (a sliver or speck of contact
// whose e_n or area is not finite); not_force_closure: epsilon is 0 (the pads' wrenches
// do not enclose the origin), returned only on request.
enum class RejectReason {
  none,
  width,
  no_contact,
  off_target,
  collision,
  obstacle,
  degenerate_contact,
  not_force_closure
};
std::string_view to_string(RejectReason reason);

// What a pose is evaluated against: the mesh (always), the face moments the quadric
// model refits from (that model needs them: evaluate_grasp() throws
// std::invalid_argument without), the target and, for a constriction, its cutting plane.
struct GraspSurfaces {
  const Mesh* mesh = nullptr;
  const MeshRaySurface* mesh_surface = nullptr;
  const FaceMoments* face_moments = nullptr;
  const std::vector<int32_t>* cluster_of_face = nullptr;  // at the target's level
  std::vector<int32_t> target_clusters;                   // sorted; empty: no target
  std::optional<Plane> ccp;  // a constriction's cutting plane; normal towards ccp_cluster
  int32_t ccp_cluster = -1;
  ContactModelKind model = ContactModelKind::quadric;
};

struct GraspEvaluation {
  RejectReason reject = RejectReason::none;
  Eigen::Isometry3d X_OG = Eigen::Isometry3d::Identity();  // re-centred
  // The width the pads close to (m). Rejected for width, it is what they closed to when
  // that is under min_opening + 2·closing_depth (the part is too thin: too_thin()), 0
  // when a pad starts inside the object (it is wider than the stroke).
  double width_m = 0;
  std::array<PadContact, 2> contacts;  // [0]: finger k = +1 (at +x_G), [1]: k = −1
  double stability_index = 0;          // μ (e_n,1 + e_n,2), metres
};

// Rejected because the pads, each pressed closing_depth deep, would close past
// min_opening: the object is thinner there than the stroke allows.
inline bool too_thin(const GraspEvaluation& e) {
  return e.reject == RejectReason::width && e.width_m > 0;
}

// A pose and its half turn about the closing axis x_G (y_G and z_G negated: the gripper
// approaching from the other side) put each pad on the same rectangle of the same
// plane, so they press the same patches: evaluate_grasp() evaluates the one of the two
// whose approach z_G has a positive first nonzero coordinate (x, then y, then z; the
// canonical one) and gives the other that answer turned (its pose's rotation, the
// centres of pressure in pad coordinates negated). The two then get the same figures
// to the bit, and the evaluation cache one entry. Each evaluated alone, they differed in
// the last digits (the order a pad's cells are summed in) and, where the sampling breaks
// a tie between equally near points (a pad square to a flat face near its edge, whose
// first touch is a line), by what that sampling resolves: one pad of assimp's regr01 in
// mm covered 60 or 38 mm² at the robust figures' coarse sampling, 54 mm² at the full one.
bool is_canonical_grasp_pose(const Eigen::Isometry3d& X_OG);
Eigen::Isometry3d half_turned(const Eigen::Isometry3d& X_OG);
GraspEvaluation half_turned(GraspEvaluation e);

GraspEvaluation evaluate_grasp(const Eigen::Isometry3d& X_OG, const GraspSurfaces& surfaces,
                               const GripperParams& gripper, const PadSampling& sampling = {});

// Pad frame of finger k (+1, −1) of an open gripper at X_OG: origin on the pad's face
// at x_G = k·max_opening/2, x_P = −k·x_G (closing), y_P = y_G, z_P = z_G.
Eigen::Isometry3d open_pad_frame(const Eigen::Isometry3d& X_OG, int k, double max_opening_m);

}  // namespace quadgrasp
