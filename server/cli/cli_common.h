// What every `quadgrasp` subcommand shares: reading the mesh argument, the import
// options, printing the JSON answer, and the exit status contract (0 ok, 2 bad input,
// 1 anything else).
#pragma once

#include <CLI/CLI.hpp>
#include "api/json_geometry.h"
#include <string>

#include "api/options.h"
#include "core/import/mesh_import.h"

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

double elapsed_ms(std::chrono::steady_clock::time_point since);

}  // namespace quadgrasp::cli
