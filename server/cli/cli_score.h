// quadgrasp score: one grasp pose on a mesh, the answer of POST /v1/score.
#pragma once

#include "server/cli/cli_common.h"

namespace quadgrasp::cli {

struct ScoreArgs {
  MeshArgs mesh;
  std::string levels = api::default_levels_text();
  // JSON-valued flags: inline JSON or a file's path (json_argument()).
  std::string grasp_path;
  std::string gripper_path;
  std::string object_pose_path;
  std::string obstacles_path;
  std::string contact_model = "quadric";
  bool pressure = false;  // --pressure
  FigureArgs figures;
};
void add_score_command(CLI::App& root, ScoreArgs& args);
int run_score(const ScoreArgs& args);

}  // namespace quadgrasp::cli
