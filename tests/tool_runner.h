#pragma once

// Runs the gripper-eval binary the way a user does, for the end-to-end tests.

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace ge::testing {

struct RunResult {
  int exit_code{-1};
  std::string output;  // stdout and stderr
};

// Runs `command` in a shell, its stderr with its stdout.
inline RunResult RunCommand(const std::string& shell_command) {
  const std::string command = shell_command + " 2>&1";
  RunResult result;
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) result.output.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

inline RunResult RunTool(const std::string& args) {
  return RunCommand(std::string(GE_BINARY) + " " + args);
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace ge::testing
