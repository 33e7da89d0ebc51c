// Grasp candidates from a segmentation (DESIGN §1.4): poses X_OG of the grasp frame
// G in the object frame O, each with the surface its pads are meant to touch.
//
//   ellipsoid              TCP at the bounded cluster's centre; approach ±rᵢ, closing
//                          ± one of the other two                                   24
//   elliptic_cylinder      on the axis at the middle and ±l/4; approach ±r₁ or ±r₂,
//                          closing ± the other; shorter than the pad is wide (a
//                          cap), also at the middle along ±axis, closing ±r₁ or ±r₂ 24 (+8)
//   one_sheet_hyperboloid  waist centre (when the waist lies inside the cluster; else tapered);
//                          approach ±r₁ or ±r₂ of the waist, closing ± the other      8
//   constriction           two adjacent quadrics: at each one's section by the common
//                          cutting plane, approach and closing along its axes       16
//   plane_pair             two facing planar clusters: mid-plane, centre of their
//                          overlap, approach along the overlap's axes, closing along
//                          the normal; an overlap whose centre the fingers cannot
//                          reach from any side also at each of its 4 edges        8 (+8)
//   tapered                an "other" that is an elliptic cone or a hyperboloid of two
//   (beyond the paper)     sheets, or a hyperboloid of one sheet without its waist, on
//                          one side of its apex (a cup's, a tumbler's or a funnel's
//                          side): on its axis at the middle and ±l/4, as a cylinder's 24
// Every level contributes; clusters too small to hold a pad are skipped
// (cluster_can_hold_a_pad: by area and extent, never by face count).
// Candidates that repeat another (same source type, same_grasp_pose and a target that
// shares faces with the other's: the same surface from another level, or the mirror
// image a half turn about the approach) are dropped and counted.
// Pure function.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string_view>
#include <vector>

#include "core/common/deadline.h"
#include "core/common/mesh.h"
#include "core/grasp/constriction.h"
#include "core/grasp/gripper.h"
#include "core/segmentation/segmentation.h"

namespace quadgrasp {

enum class GraspSourceType {
  ellipsoid,
  elliptic_cylinder,
  one_sheet_hyperboloid,
  constriction,
  plane_pair,
  tapered
};
std::string_view to_string(GraspSourceType type);

struct GraspSource {
  GraspSourceType type = GraspSourceType::ellipsoid;
  int level = 0;                  // index into Segmentation::levels
  std::vector<int32_t> clusters;  // the target: one cluster, or two (constriction, plane pair)
  // For a constriction: the common cutting plane; each pad ray uses the quadric on
  // its side (clusters[0] lies on the side the normal points to).
  std::optional<Plane> ccp;
};

struct GraspCandidate {
  GraspSource source;
  Eigen::Isometry3d X_OG = Eigen::Isometry3d::Identity();
};

struct CandidateSet {
  std::vector<GraspCandidate> candidates;
  size_t duplicates = 0;  // dropped as repeats across levels
};

// A pad's contact needs a quarter of the pad's width both ways: each cluster it lands on
// measures that much (cluster_can_hold_a_pad()), and two facing planes overlap by that
// much, so an 8 mm strip under a 22 mm pad is pinched, a 3 mm chamfer is not.
inline constexpr double kPadShare = 0.25;

// Whether a cluster is big enough to carry a pad's contact: its area is at least a
// quarter of the pad's square (pad_width²/4) and its bounded extent (DESIGN §1.3) is at
// least a quarter pad wide in its second-largest direction (a 3 mm chamfer or fillet
// strip is not, however long). Judged on the geometry only: a flat side of a CAD box,
// two triangles, is as good as the same side cut into hundreds (a quadric type needs
// enough faces to be fitted at all: segmentation.h calls smaller clusters planes).
bool cluster_can_hold_a_pad(const Cluster& cluster, const GripperParams& gripper);
// The second-largest side of a cluster's bounded extent (metres): how wide a strip it is.
double cluster_width(const Cluster& cluster);

// Past the deadline it throws DeadlineExceeded (a mesh with tens of thousands of plane
// clusters compares every pair of them).
CandidateSet generate_candidates(const Mesh& mesh, const Segmentation& segmentation,
                                 const GripperParams& gripper, const Deadline& deadline = {});

// The same grasp: TCP within 1 mm, approach within 5°, closing axis within 5° either
// way (the gripper is symmetric under a half turn about its approach: the fingers swap).
bool same_grasp_pose(const Eigen::Isometry3d& X_OA, const Eigen::Isometry3d& X_OB);

// The pose with z_G = approach and x_G = closing (both unit, orthogonal), TCP at p_OT.
Eigen::Isometry3d grasp_pose(const Eigen::Vector3d& p_OT, const Eigen::Vector3d& approach_O,
                             const Eigen::Vector3d& closing_O);

}  // namespace quadgrasp
