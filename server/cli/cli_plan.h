#pragma once

#include "server/cli/cli_common.h"

namespace quadgrasp::cli {

struct PlanArgs {
  MeshArgs mesh;
  std::string levels = "0.001,0.002,0.004,0.008";
  std::string gripper_path;
  std::string object_pose_path;
  std::string obstacles_path;
  size_t max_grasps = 10;
  std::string contact_model = "quadric";
  bool allow_non_force_closure = false;
  int workers = 2;
};
void add_plan_command(CLI::App& root, PlanArgs& args);
int run_plan(const PlanArgs& args);

}  // namespace quadgrasp::cli
