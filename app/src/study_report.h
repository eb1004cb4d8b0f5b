#pragma once

// The reports of a study, computed from its store alone.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "ge/metrics/gripper_metrics.h"
#include "ge/store/store.h"
#include "plots.h"

namespace ge::app {

/// A bin's picks by one gripper over the fills it has runs of: a part is picked in a fill
/// when some grasp of it succeeded. A bin whose parts are each a target has a run per place.
struct BinPicks {
  std::string bin, gripper;
  std::size_t fills{0};
  double picked_share{0};    // of the fills, those where some part was picked
  metrics::Spread per_fill;  // parts picked per fill
};

struct StudyReport {
  std::int64_t expected{0};  // evaluations the study defines
  std::int64_t present{0};   // complete in the store
  std::vector<TaskSummary> tasks;
  std::vector<BinPicks> bins;  // per bin task and gripper; none without bins
  std::vector<std::pair<std::string, std::string>> failed;  // (task, why it was not evaluated)
  nlohmann::ordered_json json;                              // report.json's content
};

/// Writes `dir`/report.json, metrics.csv (per task and gripper: mean and standard deviation
/// over seeds of S, C, W, W20 and every count; for a task file over recordings also over its
/// recordings, under the file's task name; a task whose part was not found has a row of
/// gripper and 0 seeds, its reason in report.json's failed_tasks), runs.csv (one row per
/// evaluation), in a study with bins bins.csv (BinPicks), and plots/<task>.png,
/// plots/<task>_repeats.png. Metrics are recomputed from the stored episodes. Throws InputError
/// when the store holds no study.
StudyReport WriteStudyReports(const store::Store& db, const std::string& store_path,
                              const std::filesystem::path& dir);

/// The per-task table the study commands print.
void PrintStudyTable(const StudyReport& report);

}  // namespace ge::app
