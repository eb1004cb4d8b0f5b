#include "run_report.h"

#include <algorithm>
#include <cstdio>

#include "ge/core/error.h"
#include "ge/pipeline/run_json.h"

namespace ge::app {
namespace {

using Json = nlohmann::ordered_json;

std::int64_t CountOf(const RunRow& row, const std::string& name) {
  const auto it = std::find_if(row.counts.begin(), row.counts.end(),
                               [&](const auto& count) { return count.first == name; });
  GE_DEMAND(it != row.counts.end());
  return it->second;
}

}  // namespace

RunRow MakeRunRow(const std::string& task, const std::string& gripper, std::uint64_t seed,
                  const metrics::GripperMetrics& metrics, std::int64_t episodes,
                  const nlohmann::ordered_json& summary) {
  RunRow row{task, gripper, metrics::MetricsOfSeed(seed, metrics), {}, {}, {}};
  if (const auto jaw = summary.find("jaw"); jaw != summary.end()) {
    row.stress_index = jaw->at("stress_index").get<double>();
    row.volume_index = jaw->at("volume_index").get<double>();
  }
  if (const auto stored = summary.find("indices"); stored != summary.end()) {
    const auto [indices, quality] = pipeline::IndicesFromJson(*stored);
    row.metrics.R = indices.robustness;
    row.metrics.A = indices.alignment;
    row.metrics.Q = quality;
  }
  for (const auto& [name, value] : summary.at("counts").items()) {
    if (value.is_number_integer()) row.counts.emplace_back(name, value.get<std::int64_t>());
  }
  const metrics::MetricCounts& c = metrics.counts;
  row.counts.emplace_back("episodes", episodes);
  row.counts.emplace_back("success", c.num_success);
  row.counts.emplace_back("interference", c.num_interference);
  row.counts.emplace_back("covered", c.num_covered);
  row.counts.emplace_back("failure", c.num_failure);
  row.counts.emplace_back("unstable", c.num_unstable);
  for (FailureReason reason : kAllFailureReasons) {
    // The failure reasons proper: kNone and kUnstable are counted as outcomes above.
    if (reason == FailureReason::kNone || reason == FailureReason::kUnstable) continue;
    const auto it = c.by_reason.find(reason);
    row.counts.emplace_back(std::string(ToString(reason)),
                            it != c.by_reason.end() ? it->second : 0);
  }
  return row;
}

std::string RunsCsv(const std::vector<RunRow>& rows, const std::vector<std::string>& columns) {
  if (rows.empty()) return "";
  std::vector<std::string> names = columns;
  if (names.empty()) {
    for (const auto& [name, value] : rows.front().counts) names.push_back(name);
  }
  std::string csv = "task,gripper,seed,S,C,W,W20";
  for (const std::string& name : names) csv += "," + name;
  csv += ",stress_index,volume_index,robustness,alignment,Q\n";
  for (const RunRow& row : rows) {
    const metrics::SeedMetrics& m = row.metrics;
    csv += row.task + "," + row.gripper + "," + std::to_string(m.seed) + "," + CsvCell(m.S) + "," +
           CsvCell(m.C) + "," + CsvCell(m.W) + "," + CsvCell(m.W20);
    for (const std::string& name : names) csv += "," + std::to_string(CountOf(row, name));
    csv += "," + CsvCell(row.stress_index) + "," + CsvCell(row.volume_index) + "," + CsvCell(m.R) +
           "," + CsvCell(m.A) + "," + CsvCell(m.Q) + "\n";
  }
  return csv;
}

nlohmann::ordered_json RunJson(const RunRow& row) {
  Json counts = Json::object();
  for (const auto& [name, value] : row.counts) counts[name] = value;
  return {{"task", row.task},
          {"gripper", row.gripper},
          {"seed", row.metrics.seed},
          {"S", JsonOrNull(row.metrics.S)},
          {"C", JsonOrNull(row.metrics.C)},
          {"W", JsonOrNull(row.metrics.W)},
          {"W20", JsonOrNull(row.metrics.W20)},
          {"stress_index", JsonOrNull(row.stress_index)},
          {"volume_index", JsonOrNull(row.volume_index)},
          {"robustness", JsonOrNull(row.metrics.R)},
          {"alignment", JsonOrNull(row.metrics.A)},
          {"Q", JsonOrNull(row.metrics.Q)},
          {"counts", counts}};
}

nlohmann::ordered_json JsonOrNull(const std::optional<double>& x) {
  return x ? Json(*x) : Json(nullptr);
}

std::string CsvCell(const std::optional<double>& x) { return x ? CsvNumber(*x) : std::string(); }

std::string CsvNumber(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

}  // namespace ge::app
