#pragma once

// Runs the gripper-eval binary in the background and watches its store, for the end-to-end
// tests that stop or kill it part-way.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "ge/store/store.h"

namespace ge::testing {

// Starts the tool in the background; its output goes to `log`.
inline pid_t StartTool(const std::string& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string command =
        "exec " + std::string(GE_BINARY) + " " + args + " >" + log + " 2>&1";
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Episodes stored so far (0 while the store does not exist yet).
inline std::int64_t StoredEpisodes(const std::string& path) {
  if (!std::filesystem::exists(path)) return 0;
  try {
    auto db = store::Store::Open(path, store::Store::Access::kReadOnly);
    std::int64_t n = 0;
    for (const store::RunRecord& r : db->Runs()) {
      n += static_cast<std::int64_t>(db->ReadEpisodes(r.id).size());
    }
    return n;
  } catch (const std::exception&) {
    return 0;  // the schema is being created
  }
}

// Waits until the background tool has stored `episodes` episodes; false if it ended first.
inline bool WaitForEpisodes(pid_t pid, const std::string& store, std::int64_t episodes) {
  for (int i = 0; i < 1200; ++i) {
    if (waitpid(pid, nullptr, WNOHANG) == pid) return false;
    if (StoredEpisodes(store) >= episodes) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// The exit code of the background tool, or minus the signal that ended it.
inline int ExitCode(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// How many processes whose command line holds `text` are left a second after their parent
// ended: a worker process outliving its evaluation would still be simulating.
inline int ProcessesLeft(const std::string& text) {
  int left = 0;
  for (int attempt = 0; attempt < 20; ++attempt) {
    left = 0;
    for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
      std::ifstream in(entry.path() / "cmdline");
      const std::string cmdline{std::istreambuf_iterator<char>(in), {}};
      left += cmdline.find(text) != std::string::npos;
    }
    if (left == 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return left;
}

}  // namespace ge::testing
