// quadgrasp score MESH --grasp GRASP.json [--gripper G.json] [--obstacles O.json]
//                      [--object-pose P.json] [--contact-model quadric|mesh]
//                      [--object O.json] [--gravity x,y,z] [--pose-tolerance T.json|off]
//                      [--support lowest]
// (every JSON-valued flag: inline JSON or a file's path)
#include "server/cli/cli_score.h"

#include <CLI/CLI.hpp>

#include "api/options.h"
#include "api/plan_answer.h"
#include "api/pressure_json.h"
#include "api/request_json.h"
#include "api/warnings.h"
#include "core/common/errors.h"
#include "core/planning/planner.h"

namespace quadgrasp::cli {

void add_score_command(CLI::App& root, ScoreArgs& args) {
  CLI::App* app =
      root.add_subcommand("score", "Score one grasp pose on a mesh and print the JSON answer");
  add_planning_args(*app, args.mesh, args.levels, args.gripper_path, args.object_pose_path,
                    args.obstacles_path, args.contact_model);
  app->add_option("--grasp", args.grasp_path,
                  std::string("Grasp JSON: {\"pose\": {position, orientation}} or a grasp of a "
                              "plan answer") +
                      kJsonArgumentForms)
      ->required();
  app->add_flag("--pressure", args.pressure,
                "Include each contact's pressure field (as \"include\": [\"pressure\"])");
  add_figure_args(*app, args.figures);
}

int run_score(const ScoreArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const GripperParams gripper = gripper_from(args.gripper_path);
  api::Json grasp_json = json_argument(args.grasp_path, "--grasp");
  if (grasp_json.is_object() && grasp_json.contains("grasp")) grasp_json = grasp_json["grasp"];
  if (!grasp_json.is_object() || !grasp_json.contains("pose"))
    throw InputError(InputErrorKind::invalid_argument, "--grasp: expected an object with a pose");
  const api::GraspRequest grasp = api::parse_grasp(grasp_json);
  Scene scene = scene_from(args.obstacles_path, args.object_pose_path);
  const api::FigureRequest figure_request = api::parse_figures(figure_body(args.figures, nullptr));
  const PreparedRun p = prepare(args.mesh, api::parse_levels(args.levels), start);
  if (grasp.source) api::check_source(*grasp.source, *p.prepared->segmentation);
  const ImportedMesh& imported = *p.prepared->imported;
  const PlanningContext& context = p.prepared->context;
  const api::Figures figures =
      api::resolve_figures(figure_request, *context.mesh, context.mass, scene);
  const auto score_start = std::chrono::steady_clock::now();
  const ScoreResult result = score(context, grasp.X_OG, grasp.source, gripper,
                                   model_of(args.contact_model), scene, figures.options());
  const api::Json timing = server::timing_json(p.timing, "score", elapsed_ms(score_start));
  const auto warnings = api::answer_warnings({.info = &imported.info,
                                              .mesh = &imported.mesh,
                                              .scene = &scene,
                                              .gripper = &gripper,
                                              .score = &result,
                                              .figures = &figures});
  api::Json answer = api::score_answer(imported.info.mesh_id, false, gripper, result, scene.X_WO,
                                       timing, warnings, figures);
  if (args.pressure)
    api::put_score_pressure(answer, context, result.grasp, result.reject == RejectReason::none,
                            gripper);
  print_json(answer, args.mesh.pretty);
  return kExitOk;
}

}  // namespace quadgrasp::cli
