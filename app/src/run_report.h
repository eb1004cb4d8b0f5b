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
  // The gripper's jaw indices (metrics::JawIndices); none in a store older than them.
  std::optional<double> stress_index, volume_index;
};

/// The row of an evaluation, from its run summary (pipeline::RunSummaryJson). Its counts:
/// the integers of the summary's "counts" in their order, then the episodes, the outcomes
/// and every failure reason proper (0 when it did not occur); its indices the summary's
/// "jaw" ones, its R, A and Q the summary's "indices" ones (none in a store older than
/// them).
RunRow MakeRunRow(const std::string& task, const std::string& gripper, std::uint64_t seed,
                  const metrics::GripperMetrics& metrics, std::int64_t episodes,
                  const nlohmann::ordered_json& summary);

/// A header, then per row: task, gripper, seed, S, C, W, W20 (empty when undefined), the
/// counts named in `columns` (every count when `columns` is empty), then the stress and
/// volume indices, robustness, alignment and Q (empty when unknown). "" for no rows.
std::string RunsCsv(const std::vector<RunRow>& rows, const std::vector<std::string>& columns = {});

/// {task, gripper, seed, S, C, W, W20, stress_index, volume_index, robustness, alignment, Q
/// (null when undefined), counts: {name: value}}.
nlohmann::ordered_json RunJson(const RunRow& row);

/// A metric as the reports write it: null when undefined.
nlohmann::ordered_json JsonOrNull(const std::optional<double>& x);

/// A number as the CSV files hold it: %.17g, which reads back as the same double.
std::string CsvNumber(double x);
/// A metric as the CSV files hold it: CsvNumber, or empty when undefined.
std::string CsvCell(const std::optional<double>& x);

}  // namespace ge::app
