// quadgrasp view MESH [--unit U] [--format F] [--port P]: the web viewer (GET /viewer,
// issue 13) on a loopback server holding MESH, its URL printed to open in a browser on
// this machine (none is launched).
#include "server/cli/cli_view.h"

#include <httplib.h>

#include <signal.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <csignal>
#include <iostream>

#include "server/cli/cli_serve.h"
#include "server/service/json_log.h"

namespace quadgrasp::cli {

void add_view_command(CLI::App& root, ViewArgs& args) {
  CLI::App* app = root.add_subcommand(
      "view",
      "Serve the web viewer on 127.0.0.1 with MESH loaded and print the URL to open (no browser "
      "is launched; Ctrl-C ends it)");
  add_mesh_args(*app, args.mesh);
  app->add_option("--port", args.port, "Loopback port (0: a free one)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
}

int run_view(const ViewArgs& args) {
  ImportOptions options;
  const std::string bytes = read_mesh_bytes(args.mesh, options);  // bad input: exit 2 now
  server::ServeConfig config;
  config.listen = "127.0.0.1:" + std::to_string(args.port);
  config.max_faces = args.mesh.max_faces;
  int status = kExitOk;
  const int served = run_serve(config, [&](int port) {
    httplib::Client client("127.0.0.1", port);
    client.set_read_timeout(std::chrono::seconds(int(config.timeout_seconds) + 5));
    const std::string path =
        "/v1/segment?format=" + std::string(to_string(options.format)) + "&unit=" + args.mesh.unit;
    const auto answer = client.Post(path, bytes, "application/octet-stream");
    std::string mesh_id;
    if (answer && answer->status == 200) {
      try {
        mesh_id = api::Json::parse(answer->body).at("mesh_id").get<std::string>();
      } catch (const std::exception&) {
      }
    }
    if (mesh_id.empty()) {
      std::string why = answer ? answer->body : std::string("the server did not answer");
      try {  // a problem answer: its detail
        why = api::Json::parse(why).at("detail").get<std::string>();
      } catch (const std::exception&) {
      }
      std::cerr << "quadgrasp: error: " << args.mesh.path << ": " << why << '\n';
      status = answer && answer->status < 500 ? kExitBadInput : kExitFailure;
      ::kill(::getpid(), SIGTERM);  // to the process: this thread blocks it (ShutdownSignal)
      return;
    }
    std::cout << "http://127.0.0.1:" << port << "/viewer?mesh_id=" << mesh_id << std::endl;
  });
  return status != kExitOk ? status : served;
}

}  // namespace quadgrasp::cli
