// The plan and score answers of DESIGN §3, shared by the command line and the server.
//
// Plan: mesh_id, cached, gripper {every value in force}, grasps[] {id, rank, source
// {type, level, clusters[], ccp}, pose {position[3], orientation[4] (x, y, z, w),
// matrix[16] (row-major X_OG)}, pose_world (with an object pose), approach[3],
// closing[3], width, contacts[2] {position[3], normal[3], condition, regions,
// stress_model, e_n, area}, stability_index, epsilon}, stats {candidates, returned,
// refined, rejected {width, no_contact, off_target, collision, obstacle, duplicate},
// limit_surface_edges}, warnings[] (api/warnings.h), timing_ms.
// Score: mesh_id, cached, gripper, grasp (the same fields; source null unless the
// request gave one), rejected (null, or why the pose holds nothing), warnings[],
// timing_ms. A rejected grasp keeps its pose, approach and closing; width, contacts,
// stability_index and epsilon are null. A plan's grasps, and a held score's, have no
// null figure.
// Metres, m², object frame O unless named _world.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "api/json_geometry.h"
#include "core/planning/planner.h"

namespace quadgrasp::api {

Json grasp_json(const Grasp& grasp, const std::optional<Eigen::Isometry3d>& X_WO);
Json source_json(const std::optional<GraspSource>& source);
Json stats_json(const PlanStats& stats);

Json plan_answer(const std::string& mesh_id, bool cached, const GripperParams& gripper,
                 const PlanResult& result, const std::optional<Eigen::Isometry3d>& X_WO,
                 const Json& timing_ms, const std::vector<std::string>& warnings);
Json score_answer(const std::string& mesh_id, bool cached, const GripperParams& gripper,
                  const ScoreResult& result, const std::optional<Eigen::Isometry3d>& X_WO,
                  const Json& timing_ms, const std::vector<std::string>& warnings);

}  // namespace quadgrasp::api
