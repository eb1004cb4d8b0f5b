#include "ge/core/random.h"

#include "gtest/gtest.h"

namespace ge {
namespace {

TEST(RngTest, SameSeedAndStreamRepeat) {
  Rng a(7, 3), b(7, 3);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.Next(), b.Next());
}

TEST(RngTest, NeighbouringStreamsDiffer) {
  Rng a(7, 3), b(7, 4), c(8, 3);
  const std::uint64_t x = a.Next();
  EXPECT_NE(x, b.Next());
  EXPECT_NE(x, c.Next());
}

TEST(RngTest, UniformIsInRangeWithTheRightMean) {
  Rng rng(1, 0);
  double sum = 0;
  constexpr int kN = 100000;
  for (int i = 0; i < kN; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / kN, 0.5, 0.005);
}

TEST(RngTest, GaussianHasZeroMeanAndUnitSpread) {
  Rng rng(11, 0);
  double sum = 0, sum2 = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Gaussian();
    sum += x;
    sum2 += x * x;
  }
  // Standard errors: 1/sqrt(n) = 0.003 for the mean, sqrt(2/n) = 0.0045 for the variance.
  EXPECT_NEAR(sum / n, 0, 0.015);
  EXPECT_NEAR(sum2 / n, 1, 0.02);
}

}  // namespace
}  // namespace ge
