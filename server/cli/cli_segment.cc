// quadgrasp segment MESH [--unit U] [--format F] [--levels a,b,...] [--faces] [--geometry]
#include "server/cli/cli_segment.h"

#include <CLI/CLI.hpp>

#include "api/options.h"
#include "api/segment_answer.h"

namespace quadgrasp::cli {

void add_segment_command(CLI::App& root, SegmentArgs& args) {
  CLI::App* app = root.add_subcommand(
      "segment", "Segment a mesh into bounded quadrics and print the JSON answer");
  add_mesh_args(*app, args.mesh);
  app->add_option("--levels", args.levels, "Error thresholds in metres, comma separated")
      ->capture_default_str();
  app->add_flag("--faces", args.face_ids, "Include each cluster's face_ids");
  app->add_flag("--geometry", args.geometry,
                "Include the canonical mesh the face_ids index (mesh.geometry: base64 float32 "
                "positions and uint32 triangles)");
}

int run_segment(const SegmentArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const PreparedRun p = prepare(args.mesh, api::parse_levels(args.levels), start);
  print_json(api::segment_answer(*p.prepared->imported, *p.prepared->segmentation, false,
                                 {args.face_ids, args.geometry}, server::timing_json(p.timing)),
             args.mesh.pretty);
  return kExitOk;
}

}  // namespace quadgrasp::cli
