#include "ge/pipeline/evaluation.h"

#include "ge/core/reference.h"
#include "ge/pipeline/sampling.h"
#include "ge/store/store.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "reference_gripper.h"
#include "temp_files.h"

namespace ge::pipeline {
namespace {

// The table scene's cylinder alone on the table.
TaskSpec LoneCylinder(std::int64_t samples) {
  TaskSpec task = ExampleTableTask(samples);
  task.neighbours.clear();
  return task;
}

Evaluation EvaluateOnTwoThreads(const TaskSpec& task, const GripperDesign& gripper) {
  EvaluationOptions options;
  options.seed = 3;
  options.threads = 2;
  return Evaluate(task, gripper, options, nullptr, 0);
}

TEST(EvaluationTest, FlatJawsTakeALoneCylinderFromTheTopMostOfTheTime) {
  const Evaluation e = EvaluateOnTwoThreads(LoneCylinder(150), Reference("c_flat"));
  ASSERT_GT(e.episodes.size(), 20u);
  ASSERT_LE(e.episodes.size(), 200u);
  ASSERT_TRUE(e.metrics.success_ratio);
  EXPECT_GT(*e.metrics.success_ratio, 0.5);
}

TEST(EvaluationTest, FrictionlessJawsNeverSucceed) {
  GripperDesign g = Reference("c_flat");
  g.friction = 0;
  const Evaluation e = EvaluateOnTwoThreads(LoneCylinder(150), g);
  ASSERT_GT(e.episodes.size(), 20u);
  EXPECT_EQ(e.metrics.counts.num_success, 0);
}

TEST(EvaluationTest, AJawThickerThanTheGapsHitsTheNeighbours) {
  // 50 mm jaws, 35 mm between the cylinders of the grid.
  const Evaluation clumsy = EvaluateOnTwoThreads(ExampleTableTask(150), Reference("g_clumsy"));
  const Evaluation flat = EvaluateOnTwoThreads(ExampleTableTask(150), Reference("c_flat"));
  auto hits = [](const Evaluation& e) {
    std::int64_t n = e.metrics.counts.num_interference;
    // With the approach planned, a gripper that cannot fit at the grasp is unreachable.
    for (FailureReason r :
         {FailureReason::kBlocked, FailureReason::kFixedCollision, FailureReason::kUnreachable}) {
      const auto it = e.metrics.counts.by_reason.find(r);
      if (it != e.metrics.counts.by_reason.end()) n += it->second;
    }
    return n;
  };
  ASSERT_GT(clumsy.episodes.size(), 20u);
  EXPECT_GT(hits(clumsy), static_cast<std::int64_t>(clumsy.episodes.size()) / 4);
  EXPECT_GT(hits(clumsy), hits(flat));
  EXPECT_LT(clumsy.metrics.counts.num_success, flat.metrics.counts.num_success);
}

// The copies of the successes re-simulated without noise end as their originals did; with
// more noise than the default, fewer hold.
TEST(EvaluationTest, RobustnessIsOneWithoutNoiseAndFallsWithIt) {
  TaskSpec task = LoneCylinder(60);
  task.robustness.position_sigma = 0;
  task.robustness.angle_sigma = 0;
  const Evaluation exact = EvaluateOnTwoThreads(task, Reference("c_flat"));
  ASSERT_GT(exact.metrics.counts.num_success, 10);
  EXPECT_EQ(exact.robustness.copies, 50);
  EXPECT_EQ(exact.robustness.robustness, 1.0);
  EXPECT_FALSE(exact.robustness.alignment);  // no noise to compare against

  task.robustness = RobustnessParams{};  // 3 mm, 8 degrees
  const Evaluation noisy = EvaluateOnTwoThreads(task, Reference("c_flat"));
  task.robustness.position_sigma = 0.015;
  task.robustness.angle_sigma = 40 * M_PI / 180;
  const Evaluation noisier = EvaluateOnTwoThreads(task, Reference("c_flat"));
  ASSERT_TRUE(noisy.robustness.robustness && noisier.robustness.robustness);
  EXPECT_LE(*noisy.robustness.robustness, 1.0);
  EXPECT_LT(*noisier.robustness.robustness, *noisy.robustness.robustness);
  EXPECT_LT(*noisier.robustness.robustness, 0.9);
  EXPECT_EQ(noisy.metrics.counts.num_success, exact.metrics.counts.num_success);
  // The flat jaw bends past its stress limit (index 0): Q's geometric mean is 0 however it
  // holds.
  EXPECT_EQ(noisy.quality, 0.0);
}

void ExpectSameEpisodes(const std::vector<EpisodeRecord>& a, const std::vector<EpisodeRecord>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].grasp_id, b[i].grasp_id);
    EXPECT_EQ(a[i].outcome, b[i].outcome);
    EXPECT_EQ(a[i].reason, b[i].reason);
    EXPECT_EQ(a[i].epsilon, b[i].epsilon);
    EXPECT_EQ(a[i].interference, b[i].interference);
    ASSERT_EQ(a[i].X_GO_end.has_value(), b[i].X_GO_end.has_value());
    if (a[i].X_GO_end) {
      EXPECT_EQ(a[i].X_GO_end->t, b[i].X_GO_end->t);
      EXPECT_EQ(a[i].X_GO_end->q, b[i].X_GO_end->q);
    }
  }
}

TEST(EvaluationTest, AResumedRunKeepsItsEpisodesAndEndsAsAWholeOne) {
  const testing::TempDir dir;
  const TaskSpec task = ExampleTableTask(60);
  const GripperDesign gripper = Reference("a_standard");
  EvaluationOptions options;
  options.seed = 5;
  options.threads = 2;
  auto whole_store = store::Store::Open(dir.Path("whole.sqlite"));
  const std::int64_t whole_run = whole_store->BeginRun({"evaluate", "t", "g", 5, "{}"});
  const Evaluation whole = Evaluate(task, gripper, options, whole_store.get(), whole_run);
  ASSERT_TRUE(whole.complete);
  ASSERT_GE(whole.episodes.size(), 6u);
  EXPECT_EQ(whole_store->ReadEpisodes(whole_run).size(), whole.episodes.size());

  // An interrupted run: the grasp stages and the first third of the episodes are stored.
  auto store = store::Store::Open(dir.Path("resumed.sqlite"));
  const std::int64_t run = store->BeginRun({"evaluate", "t", "g", 5, "{}"});
  const std::atomic<bool> stop{true};
  options.stop = &stop;
  const Evaluation stopped = Evaluate(task, gripper, options, store.get(), run);
  EXPECT_FALSE(stopped.complete);
  EXPECT_TRUE(stopped.episodes.empty());
  EXPECT_EQ(stopped.metrics.counts.num_unrecorded,
            static_cast<std::int64_t>(whole.episodes.size()));
  EXPECT_EQ(store->Stages(run).size(), 4u);  // the databases, but no episodes stage
  const std::size_t kept = whole.episodes.size() / 3;
  store->AppendEpisodes(run, {whole.episodes.begin(), whole.episodes.begin() + kept});
  // And a few of the perturbed copies, which only run once every episode is in.
  const std::vector<store::PerturbedEpisode> copies = whole_store->ReadPerturbed(whole_run);
  ASSERT_EQ(copies.size(), static_cast<std::size_t>(task.robustness.n));
  store->AppendPerturbed(run, {copies.begin() + 3, copies.begin() + 9});

  options.stop = nullptr;
  Progress progress;
  options.progress = &progress;
  const Evaluation resumed = Evaluate(task, gripper, options, store.get(), run);
  EXPECT_TRUE(resumed.complete);
  EXPECT_EQ(resumed.resumed_episodes, static_cast<std::int64_t>(kept));
  EXPECT_EQ(progress.episodes_done, progress.episodes_total);
  ExpectSameEpisodes(resumed.episodes, whole.episodes);
  ExpectSameEpisodes(store->ReadEpisodes(run), whole.episodes);
  EXPECT_EQ(resumed.metrics.success_ratio, whole.metrics.success_ratio);
  EXPECT_EQ(resumed.metrics.wrench, whole.metrics.wrench);
  EXPECT_EQ(resumed.robustness.robustness, whole.robustness.robustness);
  EXPECT_EQ(resumed.robustness.alignment, whole.robustness.alignment);
  EXPECT_EQ(resumed.quality, whole.quality);
  std::vector<EpisodeRecord> resumed_copies, whole_copies;
  for (const store::PerturbedEpisode& c : store->ReadPerturbed(run)) {
    resumed_copies.push_back(c.episode);
  }
  for (const store::PerturbedEpisode& c : copies) whole_copies.push_back(c.episode);
  ExpectSameEpisodes(resumed_copies, whole_copies);
  EXPECT_EQ(store->Stages(run).back().name, "episodes");
  EXPECT_EQ(store->Stages(run).back().count, static_cast<std::int64_t>(whole.episodes.size()));
}

TEST(EvaluationTest, AStoreFromOtherSettingsIsNotResumed) {
  const testing::TempDir dir;
  auto store = store::Store::Open(dir.Path("study.sqlite"));
  const std::int64_t run = store->BeginRun({"evaluate", "t", "g", 5, "{}"});
  EvaluationOptions options;
  options.seed = 5;
  const std::atomic<bool> stop{true};
  options.stop = &stop;
  Evaluate(ExampleTableTask(60), Reference("a_standard"), options, store.get(), run);
  const std::vector<store::StageInfo> stages = store->Stages(run);
  const store::StageInfo* stored = store::FindStage(stages, "samples");
  ASSERT_NE(stored, nullptr);
  // 61 targets take more draws than 60, so the first stage compared, the samples, differs.
  const std::size_t now =
      BuildGraspDatabases(ExampleTableTask(61), Reference("a_standard"), 5, 2, nullptr, 0)
          .samples.size();
  ASSERT_GT(static_cast<std::int64_t>(now), stored->count);
  // The user's error (exit 2), naming the store: a folder reused with other settings.
  const std::string expected = dir.Path("study.sqlite") + ": run " + std::to_string(run) +
                               " of the store holds " + std::to_string(stored->count) +
                               " samples, but " + std::to_string(now) +
                               " were sampled now: the store was written with other settings "
                               "or by another build";
  EXPECT_THAT(
      [&] { Evaluate(ExampleTableTask(61), Reference("a_standard"), options, store.get(), run); },
      ::testing::ThrowsMessage<InputError>(::testing::StrEq(expected)));
}

}  // namespace
}  // namespace ge::pipeline
