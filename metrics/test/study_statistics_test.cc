#include "ge/metrics/study_statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ge::metrics {
namespace {

SeedResult Result(std::uint64_t seed, std::optional<double> s, std::optional<double> w,
                  std::vector<double> counts) {
  GripperMetrics m;
  m.success_ratio = s;
  m.coverage = 0.5;
  m.wrench = w;
  return {MetricsOfSeed(seed, m), std::move(counts)};
}

TEST(StudyStatisticsTest, MeansAndSdsOverThreeSeeds) {
  // S: 0.25, 0.5, 0.75 -> mean 0.5, sd sqrt((0.25^2 + 0 + 0.25^2) / 2) = 0.25.
  // C: 0.5 thrice -> mean 0.5, sd 0.
  // W: 0.125, undefined, 0.375 -> n 2, mean 0.25, sd sqrt(2 * 0.125^2 / 1) = 0.125 sqrt(2).
  // W20: undefined in every seed -> no value.
  // Counts: 10, 20, 30 -> mean 20, sd sqrt((100 + 0 + 100) / 2) = 10; 3 thrice -> 3, 0.
  const SeedStatistics stats =
      SummarizeSeeds({Result(1, 0.25, 0.125, {10, 3}), Result(2, 0.5, std::nullopt, {20, 3}),
                      Result(3, 0.75, 0.375, {30, 3})});
  EXPECT_EQ(stats.seeds, 3);
  ASSERT_TRUE(stats.S && stats.C && stats.W);
  EXPECT_DOUBLE_EQ(stats.S->mean, 0.5);
  EXPECT_DOUBLE_EQ(stats.S->stddev, 0.25);
  EXPECT_EQ(stats.S->n, 3);
  EXPECT_DOUBLE_EQ(stats.C->mean, 0.5);
  EXPECT_DOUBLE_EQ(stats.C->stddev, 0);
  EXPECT_DOUBLE_EQ(stats.W->mean, 0.25);
  EXPECT_DOUBLE_EQ(stats.W->stddev, 0.125 * std::sqrt(2.0));
  EXPECT_EQ(stats.W->n, 2);
  EXPECT_FALSE(stats.W20);
  ASSERT_EQ(stats.counts.size(), 2u);
  EXPECT_DOUBLE_EQ(stats.counts[0].mean, 20);
  EXPECT_DOUBLE_EQ(stats.counts[0].stddev, 10);
  EXPECT_EQ(stats.counts[0].n, 3);
  EXPECT_DOUBLE_EQ(stats.counts[1].mean, 3);
  EXPECT_DOUBLE_EQ(stats.counts[1].stddev, 0);
}

TEST(StudyStatisticsTest, OneSeedHasNoSpread) {
  const SeedStatistics stats = SummarizeSeeds({Result(7, 0.4, std::nullopt, {})});
  EXPECT_EQ(stats.seeds, 1);
  ASSERT_TRUE(stats.S);
  EXPECT_DOUBLE_EQ(stats.S->mean, 0.4);
  EXPECT_DOUBLE_EQ(stats.S->stddev, 0);
  EXPECT_FALSE(stats.W);
  EXPECT_TRUE(stats.counts.empty());
}

SeedStatistics Gripper(Spread s, Spread c, std::optional<Spread> w) {
  SeedStatistics g;
  g.seeds = 2;
  g.S = s;
  g.C = c;
  g.W = w;
  return g;
}

TEST(StudyStatisticsTest, SeparabilityOfTwoGrippers) {
  // S: gap 0.25, pooled sqrt((0.125^2 + 0.125^2) / 2) = 0.125 -> 2.
  // C: gap 0.25, pooled sqrt((0.1^2 + 0.7^2) / 2) = 0.5 -> 0.5.
  // W: gap 0.01, pooled 0 -> null, but it still counts in SCW.
  // SCW, scaled to the best means (S 0.75, C 0.5, W 0.02):
  //   distance^2 = 0.25^2/0.75^2 + 0.25^2/0.5^2 + 0.01^2/0.02^2 = 1/9 + 1/4 + 1/4 = 11/18,
  //   variance = 0.125^2/0.75^2 + 0.5^2/0.5^2 + 0 = 37/36 over 3 metrics,
  //   SCW = sqrt((11/18) / (37/108)) = sqrt(66/37).
  const std::vector<PairSeparability> pairs =
      Separability({Gripper({0.75, 0.125, 2}, {0.5, 0.1, 2}, Spread{0.02, 0, 2}),
                    Gripper({0.5, 0.125, 2}, {0.25, 0.7, 2}, Spread{0.01, 0, 2})});
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].a, 0u);
  EXPECT_EQ(pairs[0].b, 1u);
  ASSERT_TRUE(pairs[0].S && pairs[0].C && pairs[0].SCW);
  EXPECT_DOUBLE_EQ(*pairs[0].S, 2);
  EXPECT_DOUBLE_EQ(*pairs[0].C, 0.5);
  EXPECT_FALSE(pairs[0].W);
  EXPECT_DOUBLE_EQ(*pairs[0].SCW, std::sqrt(66.0 / 37.0));
}

TEST(StudyStatisticsTest, AnUndefinedMetricIsLeftOutOfItsPairs) {
  // Gripper 2 has no W: pairs (0, 2) and (1, 2) separate on S and C alone. Pair (0, 2):
  //   S: gap 0.25, pooled 0.125 -> 2; C: gap 0.25, pooled 0.5 -> 0.5;
  //   SCW = sqrt((1/9 + 1/4) / ((1/36 + 1) / 2)) = sqrt(26/37).
  const std::vector<PairSeparability> pairs =
      Separability({Gripper({0.75, 0.125, 2}, {0.5, 0.1, 2}, Spread{0.02, 0, 2}),
                    Gripper({0.75, 0.125, 2}, {0.5, 0.1, 2}, Spread{0.02, 0, 2}),
                    Gripper({0.5, 0.125, 2}, {0.25, 0.7, 2}, std::nullopt)});
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[1].a, 0u);
  EXPECT_EQ(pairs[1].b, 2u);
  EXPECT_EQ(pairs[2].a, 1u);
  EXPECT_FALSE(pairs[1].W);
  ASSERT_TRUE(pairs[1].S && pairs[1].SCW);
  EXPECT_DOUBLE_EQ(*pairs[1].S, 2);
  EXPECT_DOUBLE_EQ(*pairs[1].SCW, std::sqrt(26.0 / 37.0));
  // Pair (0, 1): the same means and spreads -> 0 in S, C and SCW; W has no spread: null.
  ASSERT_TRUE(pairs[0].S && pairs[0].SCW);
  EXPECT_DOUBLE_EQ(*pairs[0].S, 0);
  EXPECT_DOUBLE_EQ(*pairs[0].SCW, 0);
  EXPECT_FALSE(pairs[0].W);
}

TEST(StudyStatisticsTest, AZeroPooledSpreadGivesNull) {
  // One seed each: every sd is 0, so no metric and no SCW has a spread to divide by.
  const std::vector<PairSeparability> pairs =
      Separability({Gripper({0.75, 0, 1}, {0.5, 0, 1}, Spread{0.02, 0, 1}),
                    Gripper({0.5, 0, 1}, {0.25, 0, 1}, Spread{0.01, 0, 1})});
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_FALSE(pairs[0].S);
  EXPECT_FALSE(pairs[0].C);
  EXPECT_FALSE(pairs[0].W);
  EXPECT_FALSE(pairs[0].SCW);
}

TEST(StudyStatisticsTest, NoPositiveBestLeavesNoScw) {
  // Every S, C and W is 0: the pairs have spreads but no scale, so SCW is null.
  const std::vector<PairSeparability> pairs =
      Separability({Gripper({0, 0.1, 2}, {0, 0.1, 2}, Spread{0, 0.1, 2}),
                    Gripper({0, 0.1, 2}, {0, 0.1, 2}, Spread{0, 0.1, 2})});
  ASSERT_EQ(pairs.size(), 1u);
  ASSERT_TRUE(pairs[0].S);
  EXPECT_DOUBLE_EQ(*pairs[0].S, 0);
  EXPECT_FALSE(pairs[0].SCW);
}

}  // namespace
}  // namespace ge::metrics
