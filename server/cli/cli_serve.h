#pragma once

#include <functional>

#include "server/service/config.h"  // and the declaration of CLI::App

namespace quadgrasp::cli {

void add_serve_command(CLI::App& root, server::ServeConfig& config);
// Serves until SIGTERM or SIGINT, then drains; 0 after a clean drain. Throws
// std::runtime_error for a configuration that cannot start (exit 1). With
// `on_listening`, calls it on a thread of its own with the bound port once the socket
// listens (requests it makes are answered as soon as serving starts); it may end the
// server by raising SIGTERM.
int run_serve(server::ServeConfig& config,
              const std::function<void(int port)>& on_listening = nullptr);

}  // namespace quadgrasp::cli
