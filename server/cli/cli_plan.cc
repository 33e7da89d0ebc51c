// quadgrasp plan MESH [--unit U] [--gripper G.json] [--obstacles O.json] [--object-pose P.json]
//                     [--max-grasps N] [--contact-model quadric|mesh] [--allow-non-force-closure]
//                     [--workers N]
// quadgrasp score MESH --grasp GRASP.json [--gripper G.json] [--contact-model ...]
#include "server/cli/cli_plan.h"

#include "api/options.h"
#include "api/plan_answer.h"
#include "api/request_json.h"
#include "api/scene_json.h"
#include "api/service_request.h"
#include "api/warnings.h"
#include "core/common/errors.h"
#include "core/import/mesh_canonical.h"
#include "core/planning/planner.h"
#include "core/segmentation/segmentation.h"

namespace quadgrasp::cli {
namespace {

void add_common(CLI::App& app, MeshArgs& mesh, std::string& levels, std::string& gripper, std::string& object_pose,
                std::string& obstacles, std::string& model) {
  add_mesh_args(app, mesh);
  app.add_option("--levels", levels, "Segmentation error thresholds in metres, comma separated")->capture_default_str();
  app.add_option("--gripper", gripper, "Gripper JSON (metres; missing fields take the defaults)");
  app.add_option("--object-pose", object_pose, "Object pose X_WO as JSON {position, orientation}: adds pose_world");
  app.add_option("--obstacles", obstacles,
                 "Obstacles JSON, a list in the world frame: {type: plane, point, normal}, {type: box, pose, size}, "
                 "{type: mesh, mesh: {vertices, faces}}");
  app.add_option("--contact-model", model, "quadric (fitted surfaces, fast) or mesh (the triangles)")
      ->check(CLI::IsMember({"quadric", "mesh"}))
      ->capture_default_str();
}

ContactModelKind model_of(const std::string& name) {
  return name == "mesh" ? ContactModelKind::mesh : ContactModelKind::quadric;
}

// The command line reads inline mesh obstacles ({vertices, faces} in metres) only.
std::shared_ptr<const Mesh> inline_obstacle_mesh(const api::Json& o, size_t index) {
  const std::string name = "obstacles[" + std::to_string(index) + "].mesh";
  const api::Json& m = o.value("mesh", api::Json());
  if (!m.is_object() || !m.contains("vertices") || !m.contains("faces"))
    throw InputError(InputErrorKind::invalid_argument, name + ": the command line takes {vertices, faces} in metres");
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Face> faces;
  try {
    for (const auto& v : m["vertices"]) vertices.push_back({v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>()});
    for (const auto& f : m["faces"]) faces.push_back({f.at(0).get<int32_t>(), f.at(1).get<int32_t>(), f.at(2).get<int32_t>()});
  } catch (const api::Json::exception&) {
    throw InputError(InputErrorKind::invalid_argument, name + ": vertices must be [x, y, z] numbers, faces [i, j, k] integers");
  }
  return std::make_shared<const Mesh>(canonical_mesh(vertices, faces, LengthUnit::m, ImportLimits{}).mesh);
}

Scene scene_from(const std::string& obstacles_path, const std::string& object_pose_path) {
  const api::Json obstacles = obstacles_path.empty() ? api::Json() : api::read_json_file(obstacles_path, "--obstacles");
  const api::Json pose = object_pose_path.empty() ? api::Json() : api::read_json_file(object_pose_path, "--object-pose");
  return api::parse_scene(obstacles, pose, inline_obstacle_mesh);
}

struct Prepared {
  ImportedMesh imported;
  Segmentation segmentation;
  double import_ms = 0, segment_ms = 0;
};

Prepared prepare(const MeshArgs& mesh, const std::string& levels) {
  Prepared p;
  SegmentationOptions options;
  options.levels_m = api::parse_levels(levels);
  ImportOptions import_options;
  const auto start = std::chrono::steady_clock::now();
  const std::string bytes = read_mesh_bytes(mesh, import_options);
  p.imported = import_mesh(bytes, import_options);
  p.import_ms = elapsed_ms(start);
  const auto segment_start = std::chrono::steady_clock::now();
  p.segmentation = segment(p.imported.mesh, options);
  p.segment_ms = elapsed_ms(segment_start);
  return p;
}

}  // namespace

void add_plan_command(CLI::App& root, PlanArgs& args) {
  CLI::App* app = root.add_subcommand("plan", "Plan ranked grasps on a mesh and print the JSON answer");
  add_common(*app, args.mesh, args.levels, args.gripper_path, args.object_pose_path, args.obstacles_path,
             args.contact_model);
  app->add_option("--max-grasps", args.max_grasps, "How many grasps to return")
      ->check(CLI::Range(size_t{1}, api::kMaxGraspsLimit))
      ->capture_default_str();
  app->add_flag("--allow-non-force-closure", args.allow_non_force_closure,
                "Also return grasps that are not force closure (epsilon 0)");
  app->add_option("--workers", args.workers, "Compute threads")->check(CLI::Range(1, 256))->capture_default_str();
}

int run_plan(const PlanArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  PlanOptions options;
  options.gripper = args.gripper_path.empty() ? GripperParams{}
                                              : api::parse_gripper(api::read_json_file(args.gripper_path, "--gripper"));
  options.max_grasps = args.max_grasps;
  options.contact_model = model_of(args.contact_model);
  options.allow_non_force_closure = args.allow_non_force_closure;
  options.scene = scene_from(args.obstacles_path, args.object_pose_path);
  Prepared p = prepare(args.mesh, args.levels);
  const auto plan_start = std::chrono::steady_clock::now();
  ThreadPool pool(args.workers);
  const PlanningContext context = make_planning_context(p.imported.mesh, p.segmentation);
  const PlanResult result = run_in_pool(pool, [&] { return plan(context, options, &pool); });
  api::Json timing = {{"import", p.import_ms}, {"segment", p.segment_ms}, {"plan", elapsed_ms(plan_start)},
                      {"total", elapsed_ms(start)}};
  const auto warnings = api::answer_warnings({.info = &p.imported.info,
                                              .mesh = &p.imported.mesh,
                                              .scene = &options.scene,
                                              .gripper = &options.gripper,
                                              .segmentation = &p.segmentation,
                                              .plan = &result});
  print_json(api::plan_answer(p.imported.info.mesh_id, false, options.gripper, result, options.scene.X_WO, timing,
                              warnings),
             args.mesh.pretty);
  return kExitOk;
}

void add_score_command(CLI::App& root, ScoreArgs& args) {
  CLI::App* app = root.add_subcommand("score", "Score one grasp pose on a mesh and print the JSON answer");
  add_common(*app, args.mesh, args.levels, args.gripper_path, args.object_pose_path, args.obstacles_path,
             args.contact_model);
  app->add_option("--grasp", args.grasp_path,
                  "Grasp JSON: {\"pose\": {position, orientation}} or a grasp of a plan answer")
      ->required();
}

int run_score(const ScoreArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const GripperParams gripper =
      args.gripper_path.empty() ? GripperParams{} : api::parse_gripper(api::read_json_file(args.gripper_path, "--gripper"));
  api::Json grasp = api::read_json_file(args.grasp_path, "--grasp");
  if (grasp.is_object() && grasp.contains("grasp")) grasp = grasp["grasp"];
  if (!grasp.is_object() || !grasp.contains("pose"))
    throw InputError(InputErrorKind::invalid_argument, "--grasp: expected an object with a pose");
  const Eigen::Isometry3d X_OG = api::parse_pose(grasp["pose"], "grasp.pose", api::PoseForms::agreeing);
  const Scene scene = scene_from(args.obstacles_path, args.object_pose_path);
  Prepared p = prepare(args.mesh, args.levels);
  const auto source = api::parse_source(grasp.value("source", api::Json()), p.segmentation);
  const auto score_start = std::chrono::steady_clock::now();
  const PlanningContext context = make_planning_context(p.imported.mesh, p.segmentation);
  const ScoreResult result = score(context, X_OG, source, gripper, model_of(args.contact_model), scene);
  api::Json timing = {{"import", p.import_ms}, {"segment", p.segment_ms}, {"score", elapsed_ms(score_start)},
                      {"total", elapsed_ms(start)}};
  const auto warnings = api::answer_warnings(
      {.info = &p.imported.info, .mesh = &p.imported.mesh, .scene = &scene, .gripper = &gripper, .score = &result});
  print_json(api::score_answer(p.imported.info.mesh_id, false, gripper, result, scene.X_WO, timing, warnings),
             args.mesh.pretty);
  return kExitOk;
}

}  // namespace quadgrasp::cli
