#include "ge/metrics/robustness.h"

#include <cmath>

#include "gtest/gtest.h"

namespace ge::metrics {
namespace {

EpisodeRecord Ended(Outcome outcome, const Eigen::Isometry3d& X_GO) {
  EpisodeRecord e;
  e.outcome = outcome;
  e.reason = outcome == Outcome::kSuccess ? FailureReason::kNone : FailureReason::kDropped;
  e.X_GO_end = PoseRecord::Of(X_GO);
  return e;
}

Eigen::Isometry3d Held() {
  return Eigen::Translation3d(0.01, -0.002, 0.03) *
         Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ());
}

TEST(RobustnessTest, CopiesThatEndWhereTheirBaseDidScoreOne) {
  const RobustnessParams noise;
  const std::vector<EpisodeRecord> bases(4, Ended(Outcome::kSuccess, Held()));
  const RobustnessIndices r = ComputeRobustness(bases, bases, noise);
  EXPECT_EQ(r.copies, 4);
  EXPECT_EQ(r.success, 4);
  EXPECT_DOUBLE_EQ(*r.robustness, 1.0);
  EXPECT_NEAR(*r.alignment, 1.0, 1e-9);
}

TEST(RobustnessTest, FailedCopiesLowerRobustnessAndUnstableOnesAreLeftOut) {
  const RobustnessParams noise;
  const std::vector<EpisodeRecord> bases(4, Ended(Outcome::kSuccess, Held()));
  std::vector<EpisodeRecord> copies = bases;
  copies[1] = Ended(Outcome::kFailure, Held());
  copies[2] = Ended(Outcome::kUnstable, Held());
  copies[2].reason = FailureReason::kUnstable;
  const RobustnessIndices r = ComputeRobustness(bases, copies, noise);
  EXPECT_EQ(r.unstable, 1);
  EXPECT_NEAR(*r.robustness, 2.0 / 3.0, 1e-15);
}

TEST(RobustnessTest, APartLeftAsFarOffAsItWasPutScoresNoAlignment) {
  RobustnessParams noise;
  noise.angle_sigma = 0;  // the position components only
  const std::vector<EpisodeRecord> bases(3, Ended(Outcome::kSuccess, Held()));
  // Off by exactly sigma on every axis, each copy: rms / sigma = 1.
  const double s = noise.position_sigma;
  std::vector<EpisodeRecord> copies;
  for (const Eigen::Vector3d& off :
       {Eigen::Vector3d(s, -s, s), Eigen::Vector3d(-s, s, s), Eigen::Vector3d(s, s, -s)}) {
    copies.push_back(Ended(Outcome::kSuccess, Eigen::Translation3d(off) * Held()));
  }
  EXPECT_NEAR(*ComputeRobustness(bases, copies, noise).alignment, 0.0, 1e-9);
  // Half as far: 1 - 1/2.
  for (EpisodeRecord& c : copies) {
    const Eigen::Isometry3d X = c.X_GO_end->Isometry();
    const Eigen::Vector3d off = X.translation() - Held().translation();
    c.X_GO_end = PoseRecord::Of(Eigen::Translation3d(Held().translation() + off / 2) *
                                Eigen::Isometry3d(X.linear()));
  }
  EXPECT_NEAR(*ComputeRobustness(bases, copies, noise).alignment, 0.5, 1e-9);
}

TEST(RobustnessTest, TurnsCountAgainstTheAngleSigma) {
  RobustnessParams noise;
  noise.position_sigma = 0;
  const std::vector<EpisodeRecord> bases(1, Ended(Outcome::kSuccess, Held()));
  // A turn of sigma/2 about x, at the TCP: rms (sigma/2, 0, 0) over the three components.
  const Eigen::Isometry3d turned(
      Eigen::AngleAxisd(noise.angle_sigma / 2, Eigen::Vector3d::UnitX()));
  const std::vector<EpisodeRecord> copies(1, Ended(Outcome::kSuccess, turned * Held()));
  EXPECT_NEAR(*ComputeRobustness(bases, copies, noise).alignment, 1 - 0.5 / 3, 1e-9);
}

TEST(RobustnessTest, WithoutCopiesOrSuccessesTheIndicesAreUndefined) {
  const RobustnessParams noise;
  const RobustnessIndices none = ComputeRobustness({}, {}, noise);
  EXPECT_FALSE(none.robustness);
  EXPECT_FALSE(none.alignment);
  const std::vector<EpisodeRecord> bases(2, Ended(Outcome::kSuccess, Held()));
  const std::vector<EpisodeRecord> dropped(2, Ended(Outcome::kFailure, Held()));
  const RobustnessIndices failed = ComputeRobustness(bases, dropped, noise);
  EXPECT_DOUBLE_EQ(*failed.robustness, 0.0);
  EXPECT_FALSE(failed.alignment);
}

}  // namespace
}  // namespace ge::metrics
