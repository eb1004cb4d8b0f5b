#include "run_report.h"

#include <gtest/gtest.h>

#include "ge/pipeline/run_json.h"

namespace ge::app {
namespace {

// 7 episodes: 2 successes, 1 interference, 3 failures (2 missed, 1 unreachable), 1 unstable.
// Seed 3's summary has the jaw's indices; the others' are from a store older than them.
RunRow BeltRow(std::uint64_t seed, std::optional<double> s) {
  metrics::GripperMetrics m;
  m.success_ratio = s;
  m.wrench = 0.25;
  m.wrench_top20 = 0.5;
  m.counts.num_success = 2;
  m.counts.num_interference = 1;
  m.counts.num_covered = 2;
  m.counts.num_failure = 3;
  m.counts.num_unstable = 1;
  m.counts.by_reason = {
      {FailureReason::kMissed, 2}, {FailureReason::kUnreachable, 1}, {FailureReason::kUnstable, 1}};
  nlohmann::ordered_json summary = {
      {"counts", {{"draws", 40}, {"sampler_exhausted", true}, {"filtered_targets", 7}}}};
  if (seed == 3) {
    summary["jaw"] = {{"stress_mpa", 2.4}, {"stress_index", 0.9}, {"volume_index", 0.5}};
    metrics::QualityIndices indices;  // as the run summary writes them
    indices.robustness = 0.75;
    summary["indices"] = pipeline::IndicesJson(indices, 0.5);
  }
  return MakeRunRow("belt", "a_standard", seed, m, 7, summary);
}

constexpr char kAllCounts[] =
    "draws,filtered_targets,episodes,success,interference,covered,failure,unstable,missed,"
    "dropped,"
    "slipped,low_wrench,fixed_collision,blocked,unreachable";

TEST(RunReportTest, TheRowHoldsTheSummarysIntegersThenTheOutcomesAndEveryReason) {
  const RunRow row = BeltRow(3, 0.5);
  std::string names;
  std::vector<std::int64_t> values;
  for (const auto& [name, value] : row.counts) {
    names += (names.empty() ? "" : ",") + name;
    values.push_back(value);
  }
  EXPECT_EQ(names, kAllCounts);  // sampler_exhausted is no count
  EXPECT_EQ(values, (std::vector<std::int64_t>{40, 7, 7, 2, 1, 2, 3, 1, 2, 0, 0, 0, 0, 0, 1}));
  EXPECT_EQ(row.metrics.seed, 3u);
  EXPECT_FALSE(row.metrics.C);
}

TEST(RunReportTest, CsvHasEveryCountOrTheOnesNamed) {
  const std::vector<RunRow> rows = {BeltRow(3, 0.5), BeltRow(4, 0.1)};
  // 0.1 is written with 17 significant digits, so that it reads back as the same double.
  EXPECT_EQ(RunsCsv(rows), std::string("task,gripper,seed,S,C,W,W20,") + kAllCounts +
                               ",stress_index,volume_index,robustness,alignment,Q\n"
                               "belt,a_standard,3,0.5,,0.25,0.5,40,7,7,2,1,2,3,1,2,0,0,0,0,0,1,"
                               "0.90000000000000002,0.5,0.75,,0.5\n"
                               "belt,a_standard,4,0.10000000000000001,,0.25,0.5,40,7,7,2,1,2,3,1,2,"
                               "0,0,0,0,0,1,,,,,\n");
  EXPECT_EQ(RunsCsv(rows, {"success", "draws"}),
            "task,gripper,seed,S,C,W,W20,success,draws,stress_index,volume_index,robustness,"
            "alignment,Q\n"
            "belt,a_standard,3,0.5,,0.25,0.5,2,40,0.90000000000000002,0.5,0.75,,0.5\n"
            "belt,a_standard,4,0.10000000000000001,,0.25,0.5,2,40,,,,,\n");
  EXPECT_EQ(RunsCsv({}), "");
}

TEST(RunReportTest, JsonHasTheRowsFieldsWithNullForUndefined) {
  EXPECT_EQ(
      RunJson(BeltRow(4, std::nullopt)).dump(),
      "{\"task\":\"belt\",\"gripper\":\"a_standard\",\"seed\":4,\"S\":null,\"C\":null,"
      "\"W\":0.25,\"W20\":0.5,\"stress_index\":null,\"volume_index\":null,\"robustness\":null,"
      "\"alignment\":null,\"Q\":null,\"counts\":{\"draws\":40,"
      "\"filtered_targets\":7,\"episodes\":7,"
      "\"success\":2,\"interference\":1,\"covered\":2,\"failure\":3,\"unstable\":1,\"missed\":2,"
      "\"dropped\":0,\"slipped\":0,\"low_wrench\":0,\"fixed_collision\":0,\"blocked\":0,"
      "\"unreachable\":1}}");
}

}  // namespace
}  // namespace ge::app
