// quadgrasp plan MESH [--unit U] [--gripper G.json] [--obstacles O.json] [--object-pose P.json]
//                     [--max-grasps N] [--contact-model quadric|mesh] [--allow-non-force-closure]
//                     [--workers N] [--object O.json] [--gravity x,y,z]
//                     [--pose-tolerance T.json|off] [--support lowest]
//                     [--rank-by stability_index|robust_index|required_grip_force|epsilon]
//                     [--min-separation S.json]
// (every JSON-valued flag: inline JSON or a file's path)
#include "server/cli/cli_plan.h"

#include <CLI/CLI.hpp>

#include "api/options.h"
#include "api/plan_answer.h"
#include "api/pressure_json.h"
#include "api/service_request.h"
#include "api/warnings.h"
#include "core/planning/planner.h"

namespace quadgrasp::cli {

void add_plan_command(CLI::App& root, PlanArgs& args) {
  CLI::App* app =
      root.add_subcommand("plan", "Plan ranked grasps on a mesh and print the JSON answer");
  add_planning_args(*app, args.mesh, args.levels, args.gripper_path, args.object_pose_path,
                    args.obstacles_path, args.contact_model);
  app->add_option("--max-grasps", args.max_grasps, "How many grasps to return")
      ->check(CLI::Range(size_t{1}, api::kMaxGraspsLimit))
      ->capture_default_str();
  app->add_flag("--allow-non-force-closure", args.allow_non_force_closure,
                "Also return grasps that are not force closure (epsilon 0)");
  app->add_flag("--pressure", args.pressure,
                "Include each contact's pressure field (as \"include\": [\"pressure\"])");
  app->add_option("--workers", args.workers, "Compute threads")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  add_figure_args(*app, args.figures);
  add_ranking_args(*app, args.ranking);
}

int run_plan(const PlanArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  PlanOptions options;
  options.gripper = gripper_from(args.gripper_path);
  options.max_grasps = args.max_grasps;
  options.contact_model = model_of(args.contact_model);
  options.allow_non_force_closure = args.allow_non_force_closure;
  options.scene = scene_from(args.obstacles_path, args.object_pose_path);
  const api::Json body = figure_body(args.figures, &args.ranking);
  const api::FigureRequest figure_request = api::parse_figures(body);
  const api::RankingRequest ranking = api::parse_ranking(body, figure_request);
  const PreparedRun p = prepare(args.mesh, api::parse_levels(args.levels), start);
  const ImportedMesh& imported = *p.prepared->imported;
  const PlanningContext& context = p.prepared->context;
  const api::Figures figures =
      api::resolve_figures(figure_request, *context.mesh, context.mass, options.scene);
  options.figures = figures.options();
  options.rank_by = ranking.rank_by;
  options.min_separation = ranking.min_separation;
  const auto plan_start = std::chrono::steady_clock::now();
  ThreadPool pool(args.workers);
  const PlanResult result = run_in_pool(pool, [&] { return plan(context, options, &pool); });
  const api::Json timing = server::timing_json(p.timing, "plan", elapsed_ms(plan_start));
  const auto warnings = api::answer_warnings({.info = &imported.info,
                                              .mesh = &imported.mesh,
                                              .scene = &options.scene,
                                              .gripper = &options.gripper,
                                              .segmentation = p.prepared->segmentation.get(),
                                              .plan = &result,
                                              .figures = &figures});
  api::Json answer = api::plan_answer(imported.info.mesh_id, false, options.gripper, result,
                                      options.scene.X_WO, timing, warnings, figures, ranking);
  if (args.pressure)
    run_in_pool(pool, [&] {
      api::put_plan_pressure(answer, context, result.grasps, options.gripper, &pool);
      return 0;
    });
  print_json(answer, args.mesh.pretty);
  return kExitOk;
}

}  // namespace quadgrasp::cli
