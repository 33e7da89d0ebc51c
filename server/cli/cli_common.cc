#include "server/cli/cli_common.h"

#include <sys/stat.h>
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>

#include "api/request_json.h"
#include "api/scene_json.h"
#include "core/common/errors.h"

namespace quadgrasp::cli {

void add_mesh_args(CLI::App& app, MeshArgs& args) {
  app.add_option("MESH", args.path, "Mesh file (STL, OBJ, PLY, OFF, GLB); - reads standard input")
      ->required();
  app.add_option("--unit", args.unit, "Unit the file is written in: m, cm, mm, in")
      ->capture_default_str();
  app.add_option("--format", args.format,
                 "stl, obj, ply, off or glb (default: from the file name's ending)");
  app.add_option("--max-faces", args.max_faces, "Refuse meshes with more faces")
      ->capture_default_str();
  app.add_option("--max-vertices", args.max_vertices, "Refuse meshes with more vertices")
      ->capture_default_str();
  app.add_flag("--pretty", args.pretty, "Indent the JSON answer");
}

std::string read_mesh_bytes(const MeshArgs& args, ImportOptions& options) {
  const auto unit = parse_length_unit(args.unit);
  if (!unit)
    throw InputError(InputErrorKind::invalid_argument,
                     "--unit: '" + args.unit + "' is not one of m, cm, mm, in");
  options.unit = *unit;
  options.limits.max_faces = args.max_faces;
  options.limits.max_vertices = args.max_vertices;
  if (!args.format.empty()) {
    const auto format = parse_mesh_format(args.format);
    if (!format)
      throw InputError(InputErrorKind::unsupported_format,
                       "--format: '" + args.format + "' is not one of stl, obj, ply, off, glb");
    options.format = *format;
  } else if (args.path == "-") {
    throw InputError(InputErrorKind::invalid_argument,
                     "standard input has no file name to tell its format by: pass --format");
  } else {
    const auto format = mesh_format_from_filename(args.path);
    if (!format)
      throw InputError(
          InputErrorKind::unsupported_format,
          args.path +
              ": unknown mesh format (expected .stl, .obj, .ply, .off or .glb; or pass --format)");
    options.format = *format;
  }

  const size_t limit = options.limits.max_input_bytes;
  std::string bytes;
  if (args.path == "-") {
    std::cin.rdbuf()->pubsetbuf(nullptr, 0);
    char buffer[1 << 16];
    while (std::cin.read(buffer, sizeof buffer) || std::cin.gcount() > 0) {
      bytes.append(buffer, size_t(std::cin.gcount()));
      if (bytes.size() > limit)
        throw InputError(InputErrorKind::too_large,
                         "standard input is larger than " + std::to_string(limit) + " bytes");
    }
    return bytes;
  }
  struct stat st {};
  if (::stat(args.path.c_str(), &st) != 0)
    throw InputError(InputErrorKind::invalid_argument, args.path + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw InputError(InputErrorKind::invalid_argument, args.path + ": not a regular file");
  if (size_t(st.st_size) > limit)
    throw InputError(InputErrorKind::too_large, args.path + " is " + std::to_string(st.st_size) +
                                                    " bytes, over the limit of " +
                                                    std::to_string(limit));
  std::ifstream in(args.path, std::ios::binary);
  if (!in) throw InputError(InputErrorKind::invalid_argument, args.path + ": cannot be read");
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return bytes;
}

void print_json(const api::Json& answer, bool pretty) {
  std::cout << answer.dump(pretty ? 2 : -1, ' ', false, api::Json::error_handler_t::replace)
            << '\n';
  std::cout.flush();
}

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

PreparedRun prepare(const MeshArgs& mesh, const std::vector<double>& levels,
                    std::chrono::steady_clock::time_point start) {
  const server::StepRunner here = [](const std::function<void()>& step) { step(); };
  PreparedRun run;
  run.timing.start = start;
  ImportOptions options;
  const auto read_start = std::chrono::steady_clock::now();
  std::string bytes = read_mesh_bytes(mesh, options);
  const double read_ms = elapsed_ms(read_start);
  auto imported = server::import_step(api::MeshFile{options.format, std::move(bytes)}, options.unit,
                                      options, here, &run.timing.import_ms);
  run.timing.import_ms += read_ms;
  run.prepared =
      server::segment_step(std::move(imported), levels, Deadline(), here, &run.timing.segment_ms);
  return run;
}

void add_planning_args(CLI::App& app, MeshArgs& mesh, std::string& levels, std::string& gripper,
                       std::string& object_pose, std::string& obstacles, std::string& model) {
  add_mesh_args(app, mesh);
  app.add_option("--levels", levels, "Segmentation error thresholds in metres, comma separated")
      ->capture_default_str();
  app.add_option(
      "--gripper", gripper,
      std::string("Gripper JSON (metres; missing fields take the defaults)") + kJsonArgumentForms);
  app.add_option("--object-pose", object_pose,
                 std::string("Object pose X_WO as JSON {position, orientation}: adds pose_world") +
                     kJsonArgumentForms);
  app.add_option("--obstacles", obstacles,
                 std::string("Obstacles JSON, a list in the world frame: {type: plane, point, "
                             "normal}, {type: box, pose, size}, {type: mesh, mesh: {vertices, "
                             "faces} or {format, data (base64)}} (metres)") +
                     kJsonArgumentForms);
  app.add_option("--contact-model", model,
                 "The model that seeds and refines candidates: quadric (fitted surfaces, fast) or "
                 "mesh (the triangles); returned figures always come from the mesh model")
      ->check(CLI::IsMember({"quadric", "mesh"}))
      ->capture_default_str();
}

void add_figure_args(CLI::App& app, FigureArgs& args) {
  app.add_option("--object", args.object,
                 std::string("The object's load: {\"mass\": kg} or {\"density\": kg/m³}, "
                             "optional \"center_of_mass\": [x, y, z] (metres, object frame; "
                             "default the mesh's volume centroid)") +
                     kJsonArgumentForms);
  app.add_option("--gravity", args.gravity,
                 "Gravity in the world frame, m/s²: x,y,z or a JSON array (default 0,0,-9.81)");
  app.add_option("--pose-tolerance", args.pose_tolerance,
                 std::string("Pose error for the robust figures: {\"position\": m, \"angle\": "
                             "rad} (default 0.002 m, 0.05 rad), or off") +
                     kJsonArgumentForms);
  app.add_option("--support", args.support,
                 "lowest: a plane under the object's lowest point (world frame), normal against "
                 "gravity, added to the obstacles")
      ->check(CLI::IsMember({"lowest"}));
}

void add_ranking_args(CLI::App& app, RankingArgs& args) {
  app.add_option("--rank-by", args.rank_by,
                 "stability_index (default), robust_index, required_grip_force (needs --object) "
                 "or epsilon")
      ->check(CLI::IsMember({"stability_index", "robust_index", "required_grip_force", "epsilon"}));
  app.add_option("--min-separation", args.min_separation,
                 std::string("No two grasps closer than {\"position\": m, \"angle\": rad} "
                             "(default 0.005 m, 15°)") +
                     kJsonArgumentForms);
}

api::Json figure_body(const FigureArgs& f, const RankingArgs* ranking) {
  api::Json body = api::Json::object();
  if (!f.object.empty()) body["object"] = json_argument(f.object, "--object");
  if (!f.gravity.empty()) {
    const size_t first = f.gravity.find_first_not_of(" \t\n\r");
    body["gravity"] = first != std::string::npos && f.gravity[first] == '['
                          ? json_argument(f.gravity, "--gravity")
                          : api::figure_query_value("gravity", f.gravity);
  }
  if (!f.pose_tolerance.empty())
    body["pose_tolerance"] = f.pose_tolerance == "off" || f.pose_tolerance == "null"
                                 ? api::Json(nullptr)
                                 : json_argument(f.pose_tolerance, "--pose-tolerance");
  if (!f.support.empty()) body["support"] = f.support;
  if (ranking) {
    if (!ranking->rank_by.empty()) body["rank_by"] = ranking->rank_by;
    if (!ranking->min_separation.empty())
      body["min_separation"] = json_argument(ranking->min_separation, "--min-separation");
  }
  return body;
}

api::Json json_argument(const std::string& value, const char* flag) {
  const size_t first = value.find_first_not_of(" \t\n\r");
  if (first == std::string::npos || (value[first] != '{' && value[first] != '['))
    return api::read_json_file(value, flag);
  api::Json j = api::Json::parse(value, nullptr, false);
  if (j.is_discarded())
    throw InputError(InputErrorKind::invalid_argument,
                     std::string(flag) + ": starts with " + value[first] +
                         " but is not valid JSON (inline JSON, or the path of a JSON file)");
  return j;
}

Scene scene_from(const std::string& obstacles_value, const std::string& object_pose) {
  const api::Json obstacles =
      obstacles_value.empty() ? api::Json() : json_argument(obstacles_value, "--obstacles");
  const api::Json pose =
      object_pose.empty() ? api::Json() : json_argument(object_pose, "--object-pose");
  const api::SceneRequest request = api::parse_scene(obstacles, pose);
  api::ObstacleMeshSource source;
  source.find = [](const std::string&, size_t index) -> std::shared_ptr<const ImportedMesh> {
    throw InputError(InputErrorKind::invalid_argument,
                     "obstacles[" + std::to_string(index) +
                         "].mesh_id: the command line holds no meshes: send the mesh inline "
                         "({vertices, faces} or {format, data}, in metres)");
  };
  source.import = [](const api::MeshPayload& mesh) {
    return std::make_shared<const ImportedMesh>(
        api::import_mesh_payload(mesh, LengthUnit::m, ImportOptions{}));
  };
  return api::resolve_scene(request, source);
}

GripperParams gripper_from(const std::string& value) {
  return value.empty() ? GripperParams{} : api::parse_gripper(json_argument(value, "--gripper"));
}

ContactModelKind model_of(const std::string& name) {
  return name == "mesh" ? ContactModelKind::mesh : ContactModelKind::quadric;
}

}  // namespace quadgrasp::cli
