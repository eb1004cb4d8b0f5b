#pragma once

#include <CLI/CLI.hpp>

namespace ge::app {

/// Adds `gripper-eval sample` to the parser; the callback runs it.
void AddSampleCommand(CLI::App* app);
/// Adds `gripper-eval evaluate`.
void AddEvaluateCommand(CLI::App* app);

}  // namespace ge::app
