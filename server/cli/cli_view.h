#pragma once

#include "server/cli/cli_common.h"
#include "server/service/config.h"

namespace quadgrasp::cli {

struct ViewArgs {
  MeshArgs mesh;
  int port = 0;  // on 127.0.0.1; 0: a free one
};

void add_view_command(CLI::App& root, ViewArgs& args);
// Serves on loopback, sends the mesh to itself and prints the viewer's URL on standard
// output; serves until SIGTERM or SIGINT like `serve`.
int run_view(const ViewArgs& args);

}  // namespace quadgrasp::cli
