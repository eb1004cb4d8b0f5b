#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "ge/core/gripper.h"
#include "ge/core/task_spec.h"
#include "ge/metrics/wrench_quality.h"
#include "ge/pipeline/evaluation.h"
#include "ge/pipeline/sampling.h"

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

/// The settings of the grasp databases, as they go into every report.
nlohmann::ordered_json SamplingSettingsJson(const RunOptions& options, const TaskSpec& task,
                                            std::uint64_t seed);
/// The scanned map of a task's environment (null for none): its source, resolution and
/// occupied voxels.
nlohmann::ordered_json MapJson(const OccupancyMap& map);
/// The part and how its mesh was read.
nlohmann::ordered_json ObjectJson(const ObjectModel& object);
/// The counts of every grasp database and of the sampler's draws.
nlohmann::ordered_json CountsJson(const pipeline::GraspDatabases& db);
/// The simulation settings and the models behind the verdicts, for the reports.
nlohmann::ordered_json SimulationJson(const SimParams& p, const metrics::WrenchParams& w);
/// Straight / planned / unreachable counts and the planning time.
nlohmann::ordered_json ApproachJson(const pipeline::ApproachSummary& a);
/// What a finished evaluation found beyond its stored rows (the store's run summary).
nlohmann::ordered_json RunSummaryJson(const pipeline::Evaluation& e);

}  // namespace ge::app
