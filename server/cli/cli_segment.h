#pragma once

#include "server/cli/cli_common.h"

namespace quadgrasp::cli {

struct SegmentArgs {
  MeshArgs mesh;
  std::string levels = api::default_levels_text();
  bool face_ids = false;
  bool geometry = false;
};
void add_segment_command(CLI::App& root, SegmentArgs& args);
int run_segment(const SegmentArgs& args);

}  // namespace quadgrasp::cli
