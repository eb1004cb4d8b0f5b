#include "ge/metrics/gripper_metrics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

namespace ge::metrics {
namespace {

using ::testing::ElementsAre;
using ::testing::Optional;
using ::testing::Pair;

EpisodeRecord Episode(std::int64_t id, Outcome outcome, FailureReason reason, double epsilon) {
  EpisodeRecord episode;
  episode.grasp_id = id;
  episode.outcome = outcome;
  episode.reason = reason;
  episode.epsilon = epsilon;
  return episode;
}

EpisodeRecord Success(std::int64_t id, double epsilon) {
  return Episode(id, Outcome::kSuccess, FailureReason::kNone, epsilon);
}
EpisodeRecord Interference(std::int64_t id) {
  return Episode(id, Outcome::kInterference, FailureReason::kNone, 0.1);
}
EpisodeRecord Failure(std::int64_t id, FailureReason reason) {
  return Episode(id, Outcome::kFailure, reason, 0);
}
EpisodeRecord Unstable(std::int64_t id) {
  return Episode(id, Outcome::kUnstable, FailureReason::kUnstable, 0);
}

// n successes with epsilon 0.1, 0.2, ..., 0.1 n in a shuffled order, ids from 0.
std::vector<EpisodeRecord> Successes(int n) {
  std::vector<EpisodeRecord> episodes;
  for (int i = 0; i < n; ++i) episodes.push_back(Success(i, 0.1 * (i + 1)));
  std::shuffle(episodes.begin(), episodes.end(), std::mt19937(5));
  return episodes;
}

TEST(GripperMetricsTest, ComputesAllFourMetrics) {
  std::vector<EpisodeRecord> episodes = Successes(6);  // epsilon 0.1 ... 0.6
  episodes.push_back(Interference(10));
  episodes.push_back(Failure(11, FailureReason::kDropped));
  episodes.push_back(Failure(12, FailureReason::kUnreachable));
  episodes.push_back(Unstable(13));
  const GripperMetrics m = ComputeGripperMetrics(episodes, 10, 40, 5);
  EXPECT_THAT(m.success_ratio, Optional(6.0 / 9.0));  // the unstable target is discarded
  // C counts the 7 held targets as the coverage filter left them.
  EXPECT_THAT(m.coverage, Optional(5.0 / 40.0));
  ASSERT_TRUE(m.wrench.has_value());
  EXPECT_NEAR(*m.wrench, 0.35, 1e-12);
  ASSERT_TRUE(m.wrench_top20.has_value());
  EXPECT_NEAR(*m.wrench_top20, 0.55, 1e-12);  // the best ceil(6 / 5) = 2
  EXPECT_EQ(m.counts.num_filtered_targets, 10);
  EXPECT_EQ(m.counts.num_filtered_samples, 40);
  EXPECT_EQ(m.counts.num_covered, 5);
  EXPECT_EQ(m.counts.num_success, 6);
  EXPECT_EQ(m.counts.num_interference, 1);
  EXPECT_EQ(m.counts.num_failure, 2);
  EXPECT_EQ(m.counts.num_unstable, 1);
  EXPECT_EQ(m.counts.num_unrecorded, 0);
  EXPECT_EQ(m.counts.num_top20, 2);
}

TEST(GripperMetricsTest, CountsFailuresAndUnstableByReason) {
  const std::vector<EpisodeRecord> episodes = {
      Success(0, 0.2),
      Interference(1),
      Failure(2, FailureReason::kSlipped),
      Failure(3, FailureReason::kSlipped),
      Failure(4, FailureReason::kFixedCollision),
      Unstable(5),
  };
  const GripperMetrics m = ComputeGripperMetrics(episodes, 6, 6, 2);
  EXPECT_THAT(m.counts.by_reason,
              ElementsAre(Pair(FailureReason::kSlipped, 2), Pair(FailureReason::kFixedCollision, 1),
                          Pair(FailureReason::kUnstable, 1)));
}

TEST(GripperMetricsTest, UnrecordedTargetsCountAsFailures) {
  const GripperMetrics m = ComputeGripperMetrics(Successes(3), 10, 10, 3);
  EXPECT_THAT(m.success_ratio, Optional(0.3));
  EXPECT_EQ(m.counts.num_unrecorded, 7);
  EXPECT_EQ(m.counts.num_failure, 0);
}

TEST(GripperMetricsTest, ZeroTargetsLeaveSuccessRatioUnset) {
  const GripperMetrics m = ComputeGripperMetrics({}, 0, 5, 0);
  EXPECT_FALSE(m.success_ratio.has_value());
  EXPECT_THAT(m.coverage, Optional(0.0));
  EXPECT_FALSE(m.wrench.has_value());
  EXPECT_FALSE(m.wrench_top20.has_value());
}

TEST(GripperMetricsTest, ZeroSamplesLeaveCoverageUnset) {
  const GripperMetrics m = ComputeGripperMetrics(Successes(2), 2, 0, 2);
  EXPECT_FALSE(m.coverage.has_value());
  EXPECT_THAT(m.success_ratio, Optional(1.0));
}

TEST(GripperMetricsTest, NoSuccessesLeaveWrenchUnset) {
  const GripperMetrics m =
      ComputeGripperMetrics({Interference(0), Failure(1, FailureReason::kMissed)}, 4, 8, 1);
  EXPECT_THAT(m.success_ratio, Optional(0.0));
  EXPECT_THAT(m.coverage, Optional(1.0 / 8.0));
  EXPECT_FALSE(m.wrench.has_value());
  EXPECT_FALSE(m.wrench_top20.has_value());
  EXPECT_EQ(m.counts.num_top20, 0);
}

TEST(GripperMetricsTest, AllUnstableLeavesSuccessRatioUnset) {
  const GripperMetrics m = ComputeGripperMetrics({Unstable(0), Unstable(1), Unstable(2)}, 3, 9, 0);
  EXPECT_FALSE(m.success_ratio.has_value());
  EXPECT_THAT(m.coverage, Optional(0.0));
  EXPECT_EQ(m.counts.num_unstable, 3);
}

// ceil(n / 5) of the best: the single best up to five successes.
TEST(GripperMetricsTest, Top20AveragesTheBestFifthRoundedUp) {
  const std::vector<std::pair<int, int>> n_and_top = {{1, 1},  {2, 1},  {4, 1},  {5, 1}, {6, 2},
                                                      {10, 2}, {11, 3}, {15, 3}, {16, 4}};
  for (const auto& [n, top] : n_and_top) {
    const GripperMetrics m = ComputeGripperMetrics(Successes(n), n, n, n);
    EXPECT_EQ(m.counts.num_top20, top) << "n = " << n;
    // The best `top` of 0.1 ... 0.1 n.
    const double expected = 0.1 * (n + n - top + 1) / 2;
    ASSERT_TRUE(m.wrench_top20.has_value());
    EXPECT_NEAR(*m.wrench_top20, expected, 1e-12) << "n = " << n;
  }
}

TEST(GripperMetricsDeathTest, MoreEpisodesThanTargetsIsAnInvariant) {
  EXPECT_DEATH(ComputeGripperMetrics(Successes(3), 2, 10, 0), "episodes.size");
}

TEST(GripperMetricsDeathTest, DuplicateGraspIdIsAnInvariant) {
  EXPECT_DEATH(ComputeGripperMetrics({Success(4, 0.1), Interference(4)}, 2, 2, 0), "seen_ids");
}

TEST(GripperMetricsDeathTest, ReasonMustMatchOutcome) {
  EXPECT_DEATH(
      ComputeGripperMetrics({Episode(0, Outcome::kSuccess, FailureReason::kDropped, 0.1)}, 1, 1, 0),
      "internal invariant failed");
  EXPECT_DEATH(ComputeGripperMetrics({Failure(0, FailureReason::kUnstable)}, 1, 1, 0),
               "internal invariant failed");
  EXPECT_DEATH(ComputeGripperMetrics({Failure(0, FailureReason::kNone)}, 1, 1, 0),
               "internal invariant failed");
}

TEST(GripperMetricsDeathTest, SuccessNeedsAFiniteEpsilon) {
  EXPECT_DEATH(ComputeGripperMetrics({Success(0, std::nan(""))}, 1, 1, 0), "epsilon");
}

TEST(GripperMetricsDeathTest, NegativeCountsAreAnInvariant) {
  EXPECT_DEATH(ComputeGripperMetrics({}, -1, 0, 0), "num_filtered_targets >= 0");
  EXPECT_DEATH(ComputeGripperMetrics({}, 0, -1, 0), "num_filtered_samples >= 0");
  EXPECT_DEATH(ComputeGripperMetrics({}, 0, 0, -1), "num_covered >= 0");
  // The coverage filter keeps a subset of the held targets, never more.
  EXPECT_DEATH(ComputeGripperMetrics({Success(0, 0.1)}, 1, 1, 2), "num_covered <=");
}

TEST(MeanAndSpreadTest, SampleStandardDeviation) {
  const Spread s = MeanAndSpread({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(s.n, 8);
  EXPECT_DOUBLE_EQ(s.mean, 5);
  EXPECT_DOUBLE_EQ(s.stddev, std::sqrt(32.0 / 7.0));  // n - 1, not the population's 2
}

TEST(MeanAndSpreadTest, SingleValueHasZeroSpread) {
  const Spread s = MeanAndSpread({0.42});
  EXPECT_EQ(s.n, 1);
  EXPECT_DOUBLE_EQ(s.mean, 0.42);
  EXPECT_EQ(s.stddev, 0);
}

TEST(MeanAndSpreadDeathTest, EmptyIsAnInvariant) {
  EXPECT_DEATH(MeanAndSpread({}), "values.empty");
}

}  // namespace
}  // namespace ge::metrics
