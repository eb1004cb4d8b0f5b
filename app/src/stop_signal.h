#pragma once

// SIGINT and SIGTERM as a clean stop for the long commands (study, optimize): no new episode
// starts, and the finished ones are already stored.

#include <atomic>

namespace ge::app {

/// One signal stops cleanly; a second one kills (the default action is restored).
void InstallStopHandlers();
/// Reads true once a stop signal arrived.
const std::atomic<bool>& StopRequested();
/// The exit code a stopped command ends with: 128 + the signal.
int StopExitCode();

}  // namespace ge::app
