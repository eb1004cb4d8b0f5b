#include "study_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <tuple>

#include "ge/core/error.h"
#include "ge/pipeline/run_json.h"
#include "temp_files.h"

namespace ge::app {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

EpisodeRecord Success(std::int64_t id, double epsilon) {
  return {id, Outcome::kSuccess, FailureReason::kNone, epsilon};
}
EpisodeRecord Failure(std::int64_t id, FailureReason reason) {
  return {id, Outcome::kFailure, reason};
}

std::vector<GraspRecord> Grasps(int n) {
  std::vector<GraspRecord> grasps(n);
  for (int i = 0; i < n; ++i) grasps[i].id = i;
  return grasps;
}

// A complete study run of task `task` with 4 filtered targets and `samples` filtered samples;
// the coverage filter keeps every held target. A bin's run has the bin in its summary;
// gripper a's runs have its jaw's indices, b's are from a store older than them.
void AddRun(store::Store* db, const std::string& gripper, std::uint64_t seed, int draws,
            int samples, const std::vector<EpisodeRecord>& episodes, const std::string& task = "t",
            bool bin = false) {
  const std::int64_t run = db->BeginRun({"study", task, gripper, seed, "{}"});
  db->WriteGraspStage(run, "filtered_samples", Grasps(samples), 0);
  db->WriteGraspStage(run, "filtered_targets", Grasps(4), 0);
  db->AppendEpisodes(run, episodes);
  std::vector<GraspRecord> held;
  for (const EpisodeRecord& e : episodes) {
    if (e.outcome == Outcome::kSuccess || e.outcome == Outcome::kInterference) {
      held.push_back(Grasps(4)[e.grasp_id]);
    }
  }
  db->WriteGraspStage(run, store::kCoveredDatabase, held, 0);
  db->FinishEpisodes(run, 0);
  nlohmann::ordered_json summary{{"counts",
                                  {{"draws", draws},
                                   {"filtered_samples", samples},
                                   {"filtered_targets", 4},
                                   {"sampler_exhausted", false}}}};
  if (bin) summary["bin"] = nlohmann::ordered_json::object();
  if (gripper == "a") {
    summary["jaw"] = {{"stress_index", 0.75}, {"volume_index", 0.25}};
    metrics::QualityIndices indices;  // as the run summary writes them
    indices.robustness = 0.25 * static_cast<double>(seed);
    indices.alignment = 0.5;
    summary["indices"] = pipeline::IndicesJson(indices, 0.5 * static_cast<double>(seed));
  }
  db->FinishRun(run, summary.dump());
}

// Task t, grippers a and b, seeds 1 and 2; b's seed 2 is still running.
//   a, seed 1: S 2/4, C 3/4, W (0.5 + 0.25) / 2, W20 0.5 (the best of ceil(2/5) = 1).
//   a, seed 2: S 1/4, C 1/4, W 0.25, W20 0.25.
//   b, seed 1: no success: S 0, C 0, W and W20 undefined.
std::unique_ptr<store::Store> SmallStudyStore(const std::string& path) {
  auto db = store::Store::Open(path);
  db->SetMeta("study", R"({"name": "s", "grippers": [{"name": "a"}, {"name": "b"}],
                           "tasks": [{"name": "t"}], "seeds": [1, 2]})");
  AddRun(db.get(), "a", 1, 10, 4,
         {Success(0, 0.5),
          Success(1, 0.25),
          {2, Outcome::kInterference, FailureReason::kNone},
          Failure(3, FailureReason::kMissed)});
  AddRun(db.get(), "a", 2, 12, 4,
         {Success(0, 0.25), Failure(1, FailureReason::kMissed), Failure(2, FailureReason::kDropped),
          Failure(3, FailureReason::kLowWrench)});
  AddRun(db.get(), "b", 1, 8, 2,
         {Failure(0, FailureReason::kMissed), Failure(1, FailureReason::kMissed),
          Failure(2, FailureReason::kMissed), Failure(3, FailureReason::kMissed)});
  db->BeginRun({"study", "t", "b", 2, "{}"});
  return db;
}

TEST(StudyReportTest, MetricsAreMeansAndSdsOverTheSeedsInTheStore) {
  const testing::TempDir dir;
  const auto db = SmallStudyStore(dir.Path("study.sqlite"));
  const StudyReport report = WriteStudyReports(*db, dir.Path("study.sqlite"), dir.Path("out"));
  EXPECT_EQ(report.expected, 4);
  EXPECT_EQ(report.present, 3);
  // a: S (0.5, 0.25): mean 0.375, sd sqrt(2 * 0.125^2) = 0.125 sqrt(2); draws (10, 12): 11,
  // sqrt(2); b: one seed, sd 0, W and W20 empty.
  EXPECT_EQ(
      ReadFile(dir.Path("out/metrics.csv")),
      "task,gripper,seeds,S_mean,S_sd,C_mean,C_sd,W_mean,W_sd,W20_mean,W20_sd,draws_mean,"
      "draws_sd,filtered_samples_mean,filtered_samples_sd,filtered_targets_mean,"
      "filtered_targets_sd,episodes_mean,episodes_sd,success_mean,success_sd,"
      "interference_mean,interference_sd,covered_mean,covered_sd,failure_mean,failure_sd,"
      "unstable_mean,unstable_sd,"
      "missed_mean,missed_sd,dropped_mean,dropped_sd,slipped_mean,slipped_sd,"
      "low_wrench_mean,low_wrench_sd,fixed_collision_mean,fixed_collision_sd,blocked_mean,"
      "blocked_sd,unreachable_mean,unreachable_sd,stress_index,volume_index,robustness_mean,"
      "robustness_sd,alignment_mean,alignment_sd,Q_mean,Q_sd\n"
      "t,a,2,0.375,0.17677669529663689,0.5,0.35355339059327379,0.3125,0.088388347648318447,"
      "0.375,0.17677669529663689,11,1.4142135623730951,4,0,4,0,4,0,1.5,0.70710678118654757,"
      "0.5,0.70710678118654757,2,1.4142135623730951,2,1.4142135623730951,0,0,1,0,0.5,"
      "0.70710678118654757,0,0,"
      "0.5,0.70710678118654757,0,0,0,0,0,0,0.75,0.25,0.375,0.17677669529663689,0.5,0,0.75,"
      "0.35355339059327379\n"
      "t,b,1,0,0,0,0,,,,,8,0,2,0,4,0,4,0,0,0,0,0,0,0,4,0,0,0,4,0,0,0,0,0,0,0,0,0,0,0,0,0,,,,,,,,"
      "\n");
  const std::string runs = ReadFile(dir.Path("out/runs.csv"));
  EXPECT_EQ(runs.substr(0, runs.find('\n')),
            "task,gripper,seed,S,C,W,W20,draws,filtered_samples,filtered_targets,episodes,"
            "success,interference,covered,failure,unstable,missed,dropped,slipped,low_wrench,"
            "fixed_collision,blocked,unreachable,stress_index,volume_index,robustness,alignment,Q");
  EXPECT_THAT(runs, HasSubstr("\nt,b,1,0,0,,,8,2,4,4,0,0,0,4,0,4,0,0,0,0,0,0,,,,,\n"));
  EXPECT_THAT(runs, HasSubstr(",0.75,0.25,0.5,0.5,1\n"));  // a, seed 2
  ASSERT_EQ(report.tasks.size(), 1u);
  ASSERT_EQ(report.tasks[0].grippers.size(), 2u);
  EXPECT_EQ(report.tasks[0].grippers[0].repeats.size(), 2u);
}

TEST(StudyReportTest, ReportJsonSaysWhatIsMissingAndSeparatesThePair) {
  const testing::TempDir dir;
  const auto db = SmallStudyStore(dir.Path("study.sqlite"));
  WriteStudyReports(*db, dir.Path("study.sqlite"), dir.Path("out"));
  const nlohmann::json report = nlohmann::json::parse(ReadFile(dir.Path("out/report.json")));
  EXPECT_EQ(report["evaluations"]["present"], 3);
  EXPECT_EQ(report["evaluations"]["complete"], false);
  EXPECT_EQ(report["runs"].size(), 3u);
  EXPECT_EQ(report["runs"][2]["counts"]["missed"], 4);
  // a against b: S gap 0.375 over sqrt((0.125^2 * 2 + 0) / 2) = 0.125 -> 3; C gap 0.5 over
  // 0.25 -> 2; W undefined for b. SCW over S and C, scaled to a's means (b's are 0):
  // sqrt((1 + 1) / ((1/9 + 1/4) / 2)) = 12 / sqrt(13).
  const nlohmann::json& pair = report["tasks"][0]["separability"]["pairs"][0];
  EXPECT_EQ(pair["a"], "a");
  EXPECT_EQ(pair["b"], "b");
  EXPECT_DOUBLE_EQ(pair["S"].get<double>(), 3);
  EXPECT_DOUBLE_EQ(pair["C"].get<double>(), 2);
  EXPECT_TRUE(pair["W"].is_null());
  EXPECT_DOUBLE_EQ(pair["SCW"].get<double>(), 12 / std::sqrt(13.0));
  EXPECT_EQ(report["tasks"][0]["grippers"][1]["W"]["n"], 0);
}

// A bin whose two parts are each a target, three fills: both parts picked in fill 1, the
// second in fill 2, none in fill 3.
TEST(StudyReportTest, ABinsFillsSayHowOftenAPartWasPickedAndHowMany) {
  const testing::TempDir dir;
  auto db = store::Store::Open(dir.Path("study.sqlite"));
  db->SetMeta("study", R"({"name": "s", "grippers": [{"name": "a"}],
                           "tasks": [{"name": "bin", "bin_targets": 2}], "seeds": [1, 2, 3]})");
  const std::vector<EpisodeRecord> picked = {Success(0, 0.5)};
  const std::vector<EpisodeRecord> missed = {Failure(0, FailureReason::kMissed)};
  for (const auto& [seed, first, second] :
       {std::tuple(1, picked, picked), std::tuple(2, missed, picked),
        std::tuple(3, missed, missed)}) {
    AddRun(db.get(), "a", seed, 10, 4, first, "bin part 1", true);
    AddRun(db.get(), "a", seed, 10, 4, second, "bin part 2", true);
  }
  const StudyReport report = WriteStudyReports(*db, dir.Path("study.sqlite"), dir.Path("out"));
  ASSERT_EQ(report.bins.size(), 1u);
  EXPECT_EQ(report.bins[0].fills, 3u);
  EXPECT_DOUBLE_EQ(report.bins[0].picked_share, 2.0 / 3);
  EXPECT_DOUBLE_EQ(report.bins[0].per_fill.mean, 1);
  EXPECT_DOUBLE_EQ(report.bins[0].per_fill.stddev, 1);
  EXPECT_EQ(ReadFile(dir.Path("out/bins.csv")),
            "bin,gripper,fills,picked_share,picks_per_fill_mean,picks_per_fill_sd\n"
            "bin,a,3,0.66666666666666663,1,1\n");
  const nlohmann::json json = nlohmann::json::parse(ReadFile(dir.Path("out/report.json")));
  EXPECT_EQ(json["bins"][0]["picks_per_fill"]["mean"], 1);
}

TEST(StudyReportTest, AStudyWithoutBinsWritesNoBinsFile) {
  const testing::TempDir dir;
  const auto db = SmallStudyStore(dir.Path("study.sqlite"));
  const StudyReport report = WriteStudyReports(*db, dir.Path("study.sqlite"), dir.Path("out"));
  EXPECT_TRUE(report.bins.empty());
  EXPECT_FALSE(std::filesystem::exists(dir.Path("out/bins.csv")));
}

TEST(StudyReportTest, AStoreWithoutAStudyIsRefused) {
  const testing::TempDir dir;
  const auto db = store::Store::Open(dir.Path("study.sqlite"));
  EXPECT_THAT([&] { WriteStudyReports(*db, dir.Path("study.sqlite"), dir.Path("out")); },
              ThrowsMessage<InputError>(HasSubstr(
                  dir.Path("study.sqlite") + ": holds no study (was it written by `study`?)")));
}

}  // namespace
}  // namespace ge::app
