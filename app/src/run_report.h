#pragma once

// One evaluation's row in the reports of every command that evaluates (evaluate, study):
// the runs.csv row and the per-run object of report.json.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ge/metrics/gripper_metrics.h"
#include "ge/metrics/study_statistics.h"

namespace ge::app {

struct RunRow {
  std::string task;
  std::string gripper;
  metrics::SeedMetrics metrics;                              // the seed, S, C, W, W20
  std::vector<std::pair<std::string, std::int64_t>> counts;  // in column order
};

/// The row of an evaluation. Its counts: the integers of `summary_counts` (the "counts" of
/// its run summary, pipeline::RunSummaryJson) in their order, then the episodes, the
/// outcomes and every failure reason proper (0 when it did not occur).
RunRow MakeRunRow(const std::string& task, const std::string& gripper, std::uint64_t seed,
                  const metrics::GripperMetrics& metrics, std::int64_t episodes,
                  const nlohmann::ordered_json& summary_counts);

/// A header, then per row: task, gripper, seed, S, C, W, W20 (empty when undefined) and the
/// counts named in `columns`, or every count when `columns` is empty. "" for no rows.
std::string RunsCsv(const std::vector<RunRow>& rows, const std::vector<std::string>& columns = {});

/// {task, gripper, seed, S, C, W, W20 (null when undefined), counts: {name: value}}.
nlohmann::ordered_json RunJson(const RunRow& row);

/// A metric as the reports write it: null when undefined.
nlohmann::ordered_json JsonOrNull(const std::optional<double>& x);

/// A number as the CSV files hold it: %.17g, which reads back as the same double.
std::string CsvNumber(double x);

}  // namespace ge::app
