#pragma once

// The reports of a study, computed from its store alone.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "ge/store/store.h"
#include "plots.h"

namespace ge::app {

struct StudyReport {
  std::int64_t expected{0};  // evaluations the study defines
  std::int64_t present{0};   // complete in the store
  std::vector<TaskSummary> tasks;
};

/// Writes `dir`/report.json, metrics.csv (per task and gripper: mean and standard deviation
/// over seeds of S, C, W, W20 and every count), runs.csv (one row per evaluation) and
/// plots/<task>.png, plots/<task>_repeats.png. Metrics are recomputed from the stored
/// episodes. Throws InputError when the store holds no study.
StudyReport WriteStudyReports(const store::Store& db, const std::string& store_path,
                              const std::filesystem::path& dir);

/// The per-task table the study commands print.
void PrintStudyTable(const StudyReport& report);

}  // namespace ge::app
