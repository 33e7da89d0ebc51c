#pragma once

#include "server/service/config.h"  // and the declaration of CLI::App

namespace quadgrasp::cli {

void add_serve_command(CLI::App& root, server::ServeConfig& config);
// Serves until SIGTERM or SIGINT, then drains; 0 after a clean drain. Throws
// std::runtime_error for a configuration that cannot start (exit 1).
int run_serve(server::ServeConfig& config);

}  // namespace quadgrasp::cli
