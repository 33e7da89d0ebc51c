// What every `quadgrasp` subcommand shares: reading the mesh argument, the import
// options, printing the JSON answer, and the exit status contract (0 ok, 2 bad input,
// 1 anything else).
#pragma once

#include <string>
#include "api/figures_json.h"
#include "api/json_geometry.h"
#include "api/options.h"
#include "core/grasp/grasp_evaluation.h"
#include "core/grasp/gripper.h"
#include "core/import/mesh_import.h"
#include "core/planning/scene.h"
#include "server/service/mesh_path.h"

// CLI11 costs ~10 s of compile per file that parses it: a declaration here, the
// header only in the files that add options.
namespace CLI {
class App;
}  // namespace CLI

namespace quadgrasp::cli {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;

// The options of a subcommand that reads one mesh.
struct MeshArgs {
  std::string path;  // "-" = standard input
  std::string unit = "m";
  std::string format;  // empty = from the path's ending
  size_t max_faces = ImportLimits{}.max_faces;
  size_t max_vertices = ImportLimits{}.max_vertices;
  bool pretty = false;
};
void add_mesh_args(CLI::App& app, MeshArgs& args);

// Reads the file (or stdin) under the byte limit and fills in the import options.
// Throws InputError on an unreadable path, a missing format or an oversized input.
std::string read_mesh_bytes(const MeshArgs& args, ImportOptions& options);

void print_json(const api::Json& answer, bool pretty);

// The import -> segment path of server/service/mesh_path.h, as the service takes it,
// steps run on the calling thread; timing.start = `start`, import_ms counts the read.
struct PreparedRun {
  std::shared_ptr<server::PreparedMesh> prepared;
  server::PathTiming timing;
};
PreparedRun prepare(const MeshArgs& mesh, const std::vector<double>& levels,
                    std::chrono::steady_clock::time_point start);

// The options plan and score share besides the mesh: --levels, --gripper, --object-pose,
// --obstacles, --contact-model.
void add_planning_args(CLI::App& app, MeshArgs& mesh, std::string& levels, std::string& gripper,
                       std::string& object_pose, std::string& obstacles, std::string& model);
// --obstacles and --object-pose, read with the server's parser (api/scene_json.h): the
// same forms as obstacles and object_pose, inline meshes in metres as {vertices, faces}
// or {format, data}; a mesh_id is refused, the command line holds no meshes. Each flag
// is inline JSON or a file (json_argument()).
Scene scene_from(const std::string& obstacles, const std::string& object_pose);
// --gripper (empty: the defaults).
GripperParams gripper_from(const std::string& value);

// A JSON-valued flag's value: inline JSON when it starts with `{` or `[` (after blanks),
// else the path of a JSON file. InputError naming the flag when it is neither.
api::Json json_argument(const std::string& value, const char* flag);
// What the --help of a JSON-valued flag says of its forms.
constexpr const char* kJsonArgumentForms = " (inline JSON, or the path of a JSON file)";

// --object, --gravity, --pose-tolerance, --support (plan and score) and --rank-by,
// --min-separation (plan): the request fields of api/figures_json.h, built into the same
// JSON and read by the same parser.
struct FigureArgs {
  std::string object;          // JSON {mass | density, center_of_mass}
  std::string gravity;         // "x,y,z" or a JSON array
  std::string pose_tolerance;  // JSON {position, angle}, or off
  std::string support;         // lowest
};
struct RankingArgs {
  std::string rank_by;
  std::string min_separation;  // JSON {position, angle}
};
void add_figure_args(CLI::App& app, FigureArgs& args);
void add_ranking_args(CLI::App& app, RankingArgs& args);
// The flags given as the request body would give them ({} for none).
api::Json figure_body(const FigureArgs& figures, const RankingArgs* ranking);
ContactModelKind model_of(const std::string& name);

double elapsed_ms(std::chrono::steady_clock::time_point since);

}  // namespace quadgrasp::cli
