// The plan and score answers of DESIGN §3, shared by the command line and the server.
//
// Plan: mesh_id, cached, gripper {every value in force}, grasps[] {id, rank, source
// {type, level, clusters[], ccp}, pose {position[3], orientation[4] (x, y, z, w),
// matrix[16] (row-major X_OG)}, pose_world (with an object pose), approach[3],
// closing[3], width, contacts[2] {position[3], normal[3], condition, regions,
// stress_model, e_n, area}, stability_index, epsilon, robust_index (with a pose
// tolerance), required_grip_force and robust_required_grip_force (N, with an object),
// holds and grip_force_margin (N, with an object and gripper.max_grip_force)}, stats
// {candidates, returned, refined, rejected {width, no_contact, off_target, collision,
// obstacle, duplicate}, limit_surface_edges}, warnings[] (api/warnings.h), timing_ms;
// after gripper the figures' echo (api/figures_json.h: object, gravity, pose_tolerance,
// support, rank_by, min_separation).
// Score: mesh_id, cached, gripper, the echo without rank_by and min_separation, grasp
// (the same fields; source null unless the request gave one), rejected (null, or why
// the pose holds nothing), warnings[], timing_ms. A rejected grasp keeps its pose,
// approach and closing; width, contacts, stability_index and epsilon are null, and it
// has no robust or grip force figure. A plan's grasps, and a held score's, have no null
// figure.
// A grip force no force reaches (+inf: the weight cannot be held at that pose, possible
// only for a grasp that is not force closure or a scored pose) is left out, never null
// or infinite: its grasp says holds false (with a max_grip_force) and the warnings say
// why (api/warnings.h). holds = required_grip_force ≤ max_grip_force, and
// grip_force_margin = max_grip_force − required_grip_force (negative: it slips).
// Metres, m², newtons, object frame O unless named _world.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "api/figures_json.h"
#include "api/json_geometry.h"
#include "core/planning/planner.h"

namespace quadgrasp::api {

Json grasp_json(const Grasp& grasp, const std::optional<Eigen::Isometry3d>& X_WO,
                std::optional<double> max_grip_force_N = std::nullopt);
Json source_json(const std::optional<GraspSource>& source);
Json stats_json(const PlanStats& stats);

Json plan_answer(const std::string& mesh_id, bool cached, const GripperParams& gripper,
                 const PlanResult& result, const std::optional<Eigen::Isometry3d>& X_WO,
                 const Json& timing_ms, const std::vector<std::string>& warnings,
                 const Figures& figures = {}, const RankingRequest& ranking = {});
Json score_answer(const std::string& mesh_id, bool cached, const GripperParams& gripper,
                  const ScoreResult& result, const std::optional<Eigen::Isometry3d>& X_WO,
                  const Json& timing_ms, const std::vector<std::string>& warnings,
                  const Figures& figures = {});

}  // namespace quadgrasp::api
