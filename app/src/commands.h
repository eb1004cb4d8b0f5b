#pragma once

#include <CLI/CLI.hpp>
#include <stdexcept>

namespace ge::app {

/// Adds `gripper-eval sample` to the parser; the callback runs it.
void AddSampleCommand(CLI::App* app);
/// Adds `gripper-eval evaluate`.
void AddEvaluateCommand(CLI::App* app);
/// Adds `gripper-eval capture`.
void AddCaptureCommand(CLI::App* app);
/// Adds `gripper-eval scene`.
void AddSceneCommand(CLI::App* app);
/// Adds `gripper-eval jaw`.
void AddJawCommand(CLI::App* app);
/// Adds `gripper-eval optimize`.
void AddOptimizeCommand(CLI::App* app);
/// Adds `gripper-eval replay`.
void AddReplayCommand(CLI::App* app);
/// Adds `gripper-eval study`, `merge` and `report`.
void AddStudyCommands(CLI::App* app);

/// Thrown by a command that ends early on purpose (e.g. stopped by a signal); main exits
/// with `code`.
class ExitRequest : public std::runtime_error {
 public:
  explicit ExitRequest(int code) : std::runtime_error("exit"), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

}  // namespace ge::app
