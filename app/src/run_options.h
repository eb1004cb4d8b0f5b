#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ge/core/gripper.h"
#include "ge/core/task_spec.h"
#include "ge/pipeline/study.h"

namespace ge::app {

/// The options `sample` and `evaluate` share.
struct RunOptions {
  std::string task;
  std::string gripper;
  std::string out;
  std::int64_t seed{-1};    // -1: the task's seed
  std::int64_t samples{0};  // 0: the task's sampling.n
  int threads{0};           // 0: every hardware thread

  /// Adds --seed, --samples and --threads to `cmd`.
  void AddTuning(CLI::App* cmd);
  /// Adds --task, --gripper and --out as well, as `required` says.
  void AddInputs(CLI::App* cmd, bool required);
  std::uint64_t Seed(const TaskSpec& task) const;
  int Threads() const;
  /// The task with --samples applied and its scanned map, if any, loaded or captured.
  TaskSpec LoadTask() const;
};

/// Loads or captures the task's scanned map, if it names one, with the maps cached beside
/// the convex decompositions.
void ResolveTaskMap(TaskSpec* task);

/// One line per part found in the task's scan: its shape, pose and fit figures.
void PrintLocated(const std::vector<LocatedPart>& located);

/// Fills a bin task's bin for each seed, on `threads` threads, into the cache, before
/// anything is written: a pile that does not settle is refused as input (exit 2), and the
/// evaluations then read their fills from the cache. Does nothing for a task without a bin.
void FillBins(const TaskSpec& task, const std::vector<std::uint64_t>& seeds, int threads);

/// The settings of the grasp databases, as they go into every report.
nlohmann::ordered_json SamplingSettingsJson(const RunOptions& options, const TaskSpec& task,
                                            std::uint64_t seed);
/// The part and how its mesh was read.
nlohmann::ordered_json ObjectJson(const ObjectModel& object);

/// Adds --replays: report.html's replays per verdict in each 3-D view.
void AddReplaysOption(CLI::App* cmd, int* replays);

/// Parses --shard's "K/N" (1 <= K <= N); throws InputError naming the option and the value.
pipeline::Shard ParseShard(const std::string& text);

}  // namespace ge::app
