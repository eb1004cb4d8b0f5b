#include "ge/metrics/combined_quality.h"

#include <cmath>

#include "gtest/gtest.h"

namespace ge::metrics {
namespace {

TEST(CombinedQualityTest, TheGeometricMeanWeighsEachIndexByItsShare) {
  EXPECT_NEAR(*CombinedQuality({{0.5, 1}, {0.8, 1}}), std::sqrt(0.4), 1e-15);
  EXPECT_NEAR(*CombinedQuality({{0.5, 3}, {0.8, 1}}), std::pow(0.5, 0.75) * std::pow(0.8, 0.25),
              1e-15);
  // Weights count only by their shares.
  EXPECT_NEAR(*CombinedQuality({{0.5, 6}, {0.8, 2}}), *CombinedQuality({{0.5, 3}, {0.8, 1}}),
              1e-15);
  EXPECT_DOUBLE_EQ(*CombinedQuality({{0.7, 1}}), 0.7);
  // A jaw that breaks scores 0 whatever else it does.
  EXPECT_EQ(*CombinedQuality({{0.0, 1}, {1.0, 5}}), 0.0);
}

TEST(CombinedQualityTest, TheWeightedSumLetsGoodIndicesBuyBackAPoorOne) {
  const auto sum = Combination::kWeightedSum;
  EXPECT_NEAR(*CombinedQuality({{0.5, 3}, {0.8, 1}}, sum), 0.575, 1e-15);
  EXPECT_NEAR(*CombinedQuality({{0.0, 1}, {1.0, 3}}, sum), 0.75, 1e-15);
}

TEST(CombinedQualityTest, AnUndefinedIndexMakesQUndefinedUnlessItsWeightIsZero) {
  EXPECT_FALSE(CombinedQuality({{std::nullopt, 1}, {0.8, 1}}));
  EXPECT_FALSE(CombinedQuality({{std::nullopt, 1}, {0.8, 1}}, Combination::kWeightedSum));
  EXPECT_DOUBLE_EQ(*CombinedQuality({{std::nullopt, 0}, {0.8, 1}}), 0.8);
  EXPECT_DOUBLE_EQ(*CombinedQuality({{0.1, 0}, {0.8, 1}}), 0.8);
}

TEST(CombinedQualityTest, AGeometricMeanWithAZeroIsZeroWhateverElseIsUndefined) {
  // S = 0 leaves W undefined: the design still scores, and scores 0.
  EXPECT_EQ(*CombinedQuality({{0.0, 1}, {std::nullopt, 1}}), 0.0);
  EXPECT_FALSE(CombinedQuality({{0.0, 1}, {std::nullopt, 1}}, Combination::kWeightedSum));
}

TEST(CombinedQualityTest, QualityNormalizesEpsilonAndCoverageAndFollowsTheWeights) {
  QualityIndices x;
  x.success = 0.8;
  x.coverage = 1.3;  // above 1: counts as 1
  x.wrench = 0.05;   // half of wrench_full
  x.robustness = 0.9;
  x.alignment = 0.4;
  x.stress = 0.9;
  x.volume = 0.5;
  QualityParams p;
  p.alignment = 1;  // W20 keeps its default weight, 0
  const double expected = std::pow(0.8 * 1.0 * 0.5 * 0.9 * 0.4 * 0.9 * 0.5, 1.0 / 7);
  EXPECT_NEAR(*Quality(x, p), expected, 1e-12);
  p.combine = "sum";
  EXPECT_NEAR(*Quality(x, p), (0.8 + 1.0 + 0.5 + 0.9 + 0.4 + 0.9 + 0.5) / 7, 1e-12);
  p.alignment = 0;
  EXPECT_NEAR(*Quality(x, p), (0.8 + 1.0 + 0.5 + 0.9 + 0.9 + 0.5) / 6, 1e-12);
  // Only S weighs: Q is S.
  QualityParams only_s;
  only_s.coverage = only_s.wrench = only_s.robustness = only_s.alignment = only_s.stress =
      only_s.volume = 0;
  EXPECT_DOUBLE_EQ(*Quality(x, only_s), 0.8);
}

TEST(CombinedQualityTest, EpsilonIsNormalizedAgainstFullMarks) {
  EXPECT_DOUBLE_EQ(*Normalized(0.05, 0.2), 0.25);
  EXPECT_DOUBLE_EQ(*Normalized(0.3, 0.2), 1.0);
  EXPECT_FALSE(Normalized(std::nullopt, 0.2));
}

}  // namespace
}  // namespace ge::metrics
