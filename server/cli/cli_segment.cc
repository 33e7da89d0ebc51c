// quadgrasp segment MESH [--unit U] [--format F] [--levels a,b,...] [--faces]
#include "server/cli/cli_segment.h"

#include "api/options.h"
#include "api/segment_answer.h"
#include "core/segmentation/segmentation.h"

namespace quadgrasp::cli {

void add_segment_command(CLI::App& root, SegmentArgs& args) {
  CLI::App* app = root.add_subcommand("segment", "Segment a mesh into bounded quadrics and print the JSON answer");
  add_mesh_args(*app, args.mesh);
  app->add_option("--levels", args.levels, "Error thresholds in metres, comma separated")
      ->capture_default_str();
  app->add_flag("--faces", args.face_ids, "Include each cluster's face_ids");
}

int run_segment(const SegmentArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  ImportOptions import_options;
  SegmentationOptions options;
  options.levels_m = api::parse_levels(args.levels);
  const std::string bytes = read_mesh_bytes(args.mesh, import_options);
  const ImportedMesh imported = import_mesh(bytes, import_options);
  const double import_ms = elapsed_ms(start);
  const auto segment_start = std::chrono::steady_clock::now();
  const Segmentation segmentation = segment(imported.mesh, options);
  const double segment_ms = elapsed_ms(segment_start);
  api::Json timing = {{"import", import_ms}, {"segment", segment_ms}, {"total", elapsed_ms(start)}};
  print_json(api::segment_answer(imported, segmentation, false, {args.face_ids}, timing), args.mesh.pretty);
  return kExitOk;
}

}  // namespace quadgrasp::cli
