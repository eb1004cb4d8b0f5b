#include "ge/core/grasp.h"

#include <cmath>
#include <limits>

#include "gtest/gtest.h"

namespace ge {
namespace {

TEST(EpisodeBytesTest, AnEpisodeComesBackWholeWithItsNoteAndApproach) {
  EpisodeRecord e{42,
                  Outcome::kFailure,
                  FailureReason::kSlipped,
                  0.25,
                  1e-3,
                  std::numeric_limits<double>::quiet_NaN()};
  e.X_GO_end = PoseRecord{{0.1, -0.2, 0.3}, {0.5, 0.5, 0.5, 0.5}};
  e.note = "penetration of 3.1 mm between jaw 1 and the part for 20 steps during the lift";
  e.approach = {PoseRecord{{0, 0, 0.3}, {1, 0, 0, 0}}, PoseRecord{{0, 0.1, 0.2}, {0, 1, 0, 0}}};
  const EpisodeRecord back = DecodeEpisode(EncodeEpisode(e));
  EXPECT_EQ(back.grasp_id, 42);
  EXPECT_EQ(back.outcome, Outcome::kFailure);
  EXPECT_EQ(back.reason, FailureReason::kSlipped);
  EXPECT_EQ(back.epsilon, 0.25);
  EXPECT_EQ(back.interference, 1e-3);
  EXPECT_TRUE(std::isnan(back.slip));
  ASSERT_TRUE(back.X_GO_end.has_value());
  EXPECT_EQ(back.X_GO_end->t, e.X_GO_end->t);
  EXPECT_EQ(back.X_GO_end->q, e.X_GO_end->q);
  EXPECT_EQ(back.note, e.note);
  ASSERT_EQ(back.approach.size(), 2u);
  EXPECT_EQ(back.approach[1].t, e.approach[1].t);
  EXPECT_EQ(back.approach[1].q, e.approach[1].q);
}

TEST(EpisodeBytesTest, ANeverSimulatedTargetHasNoEndPoseNoteOrApproach) {
  const EpisodeRecord back =
      DecodeEpisode(EncodeEpisode({7, Outcome::kFailure, FailureReason::kUnreachable}));
  EXPECT_EQ(back.grasp_id, 7);
  EXPECT_EQ(back.reason, FailureReason::kUnreachable);
  EXPECT_FALSE(back.X_GO_end.has_value());
  EXPECT_TRUE(back.note.empty());
  EXPECT_TRUE(back.approach.empty());
}

}  // namespace
}  // namespace ge
