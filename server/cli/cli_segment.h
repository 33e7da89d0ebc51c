#pragma once

#include "server/cli/cli_common.h"

namespace quadgrasp::cli {

struct SegmentArgs {
  MeshArgs mesh;
  std::string levels = "0.001,0.002,0.004,0.008";
  bool face_ids = false;
};
void add_segment_command(CLI::App& root, SegmentArgs& args);
int run_segment(const SegmentArgs& args);

}  // namespace quadgrasp::cli
