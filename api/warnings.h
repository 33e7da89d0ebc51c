// The `warnings` of the segment, plan and score answers (DESIGN §3): short sentences a
// person can act on, naming numbers, so that an answer with no grasp says why and a
// mesh read in the wrong unit or posed through the table does not pass unnoticed.
//
// One pure function of what the answer is about; the same inputs give the same list,
// in this order (each at most once, except one per plane an object lies behind):
//   "no grasp: ..."          a plan with no grasp (why: every candidate rejected, with
//                            the counts of stats.rejected by decreasing count; or no
//                            candidate at all, with the object's size vs max_opening or
//                            the largest cluster), or a score whose pose is rejected
//   "no grip force holds ..." a grasp whose required_grip_force is +inf (left out of
//                            the answer), naming the grasps; the same for
//                            robust_required_grip_force ("... at every pose within
//                            pose_tolerance ...")
//   "none of the grasps ..." with max_grip_force, when no grasp with a required grip
//                            force holds, with the least one needed (a score: "this
//                            pose does not hold ...")
//   "the mesh is N separate parts ..." a load whose centre of mass is the mesh's
//                            volume centroid, on a mesh of more than one piece (two
//                            objects in one file are weighed as one rigid body)
//   "the object is ... "     its bounding box's largest side over 2 m or under 5 mm,
//                            with the unit it was read in and the one that would fit
//   "the object lies ..."    some of it behind a plane obstacle (world frame, object
//                            pose applied) by more than 1 mm, and how deep
//   "N faces were ..."       MeshInfo::faces_reoriented > 0
// Thread-safe, no allocation beyond the strings.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "api/figures_json.h"
#include "core/common/mesh.h"
#include "core/grasp/gripper.h"
#include "core/planning/planner.h"
#include "core/planning/scene.h"
#include "core/segmentation/segmentation.h"

namespace quadgrasp::api {

// Sizes outside [kSmallObject, kLargeObject] (the bounding box's largest side) are
// probably read in the wrong unit; a vertex more than kBelowPlane behind a plane
// obstacle is probably posed through it (scans touching the table are not).
constexpr double kLargeObject_m = 2.0;
constexpr double kSmallObject_m = 0.005;
constexpr double kBelowPlane_m = 0.001;

struct WarningInputs {
  const MeshInfo* info = nullptr;  // required: bbox (metres, O), unit, faces_reoriented
  std::string_view unit = {};      // the unit this request read the mesh in; empty: info->unit
  const Mesh* mesh = nullptr;      // with a scene: the vertices checked against its planes
  const Scene* scene = nullptr;
  const GripperParams* gripper = nullptr;      // plan and score
  const Segmentation* segmentation = nullptr;  // plan: the largest cluster, when no candidate
  const PlanResult* plan = nullptr;            // plan: no grasp and why
  const ScoreResult* score = nullptr;          // score: a rejected pose
  const Figures* figures = nullptr;            // plan and score: the load as resolved
};

std::vector<std::string> answer_warnings(const WarningInputs& in);

// A length for people: "85 mm", "2.3 m", "0.4 mm" (three significant digits).
std::string format_length(double metres);

}  // namespace quadgrasp::api
