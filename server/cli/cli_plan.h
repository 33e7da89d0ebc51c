#pragma once

#include "core/planning/planner.h"
#include "server/cli/cli_common.h"

namespace quadgrasp::cli {

struct PlanArgs {
  MeshArgs mesh;
  std::string levels = api::default_levels_text();
  // JSON-valued flags: inline JSON or a file's path (json_argument()).
  std::string gripper_path;
  std::string object_pose_path;
  std::string obstacles_path;
  size_t max_grasps = PlanOptions{}.max_grasps;
  std::string contact_model = "quadric";
  bool allow_non_force_closure = false;
  int workers = 2;
  bool pressure = false;  // --pressure: each contact's pressure field (api/pressure_json.h)
  FigureArgs figures;
  RankingArgs ranking;
};
void add_plan_command(CLI::App& root, PlanArgs& args);
int run_plan(const PlanArgs& args);

}  // namespace quadgrasp::cli
