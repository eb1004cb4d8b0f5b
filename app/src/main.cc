// gripper-eval: scores parallel-jaw finger designs for a part and a cell.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.h"
#include "ge/core/error.h"

namespace {

// Parses the command line and runs the command; usage errors are answered here.
int Run(int argc, char** argv) {
  CLI::App app{"gripper-eval " GE_VERSION
               ": scores parallel-jaw finger designs with statistical gripper quality "
               "metrics from sampled, planned and simulated grasps"};
  app.require_subcommand(1);
  app.set_version_flag("--version", GE_VERSION);
  ge::app::AddSampleCommand(&app);
  ge::app::AddEvaluateCommand(&app);
  ge::app::AddStudyCommands(&app);
  ge::app::AddCaptureCommand(&app);
  ge::app::AddSceneCommand(&app);
  ge::app::AddJawCommand(&app);
  ge::app::AddOptimizeCommand(&app);
  ge::app::AddReplayCommand(&app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;  // a usage error is bad input too
  }
  return 0;
}

}  // namespace

// Nothing escapes main as a crash: bad input exits 2, anything else 1.
int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const ge::app::ExitRequest& e) {
    return e.code();
  } catch (const ge::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return 1;
  } catch (...) {
    std::fprintf(stderr, "internal error: an unknown exception\n");
    return 1;
  }
}
