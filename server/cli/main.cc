// quadgrasp: grasp planning for soft-pad parallel grippers on constricted parts.
// Exit status: 0 answered, 2 bad input (one line on stderr), 1 anything else.
#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>

#include "core/common/deadline.h"
#include "core/common/errors.h"
#include "server/cli/cli_common.h"
#include "server/cli/cli_plan.h"
#include "server/cli/cli_score.h"
#include "server/cli/cli_segment.h"
#include "server/cli/cli_serve.h"
#include "server/cli/cli_view.h"

int main(int argc, char** argv) {
  using namespace quadgrasp::cli;
  // A worker that dies early must not kill us with SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  CLI::App app{"quadgrasp: grasp planning on constricted parts of meshes, answers as JSON"};
  app.set_version_flag("--version", QUADGRASP_VERSION);
  app.require_subcommand(1);
  SegmentArgs segment_args;
  add_segment_command(app, segment_args);
  PlanArgs plan_args;
  add_plan_command(app, plan_args);
  ScoreArgs score_args;
  add_score_command(app, score_args);
  quadgrasp::server::ServeConfig serve_config;
  add_serve_command(app, serve_config);
  ViewArgs view_args;
  add_view_command(app, view_args);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "quadgrasp: error: " << e.what() << " (see --help)\n";
    return kExitBadInput;
  }
  try {
    if (app.got_subcommand("segment")) return run_segment(segment_args);
    if (app.got_subcommand("plan")) return run_plan(plan_args);
    if (app.got_subcommand("score")) return run_score(score_args);
    if (app.got_subcommand("serve")) return run_serve(serve_config);
    if (app.got_subcommand("view")) return run_view(view_args);
  } catch (const quadgrasp::InputError& e) {
    std::cerr << "quadgrasp: error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const quadgrasp::DeadlineExceeded& e) {
    std::cerr << "quadgrasp: error: " << e.what() << '\n';
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "quadgrasp: internal error: " << e.what() << '\n';
    return kExitFailure;
  }
  return kExitFailure;
}
