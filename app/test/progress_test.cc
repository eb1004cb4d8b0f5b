#include "progress.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace ge::app {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(FormatDurationTest, PicksTheUnits) {
  EXPECT_EQ(FormatDuration(12.4), "12 s");
  EXPECT_EQ(FormatDuration(187), "3 m 07 s");
  EXPECT_EQ(FormatDuration(3720), "1 h 02 m");
  EXPECT_EQ(FormatDuration(NAN), "?");
}

TEST(ProgressDisplayTest, ShowsTheEvaluationAndTheStudy) {
  ProgressDisplay display(ProgressDisplay::Mode::kQuiet, stderr);
  display.Begin(4);
  display.Skip();
  pipeline::Progress* counters = display.StartEvaluation("table x a_standard, seed 2");
  const auto now = std::chrono::steady_clock::now();
  EXPECT_EQ(display.Line(now), "[2/4] table x a_standard, seed 2: sampling");
  counters->episodes_total = 100;
  counters->episodes_resumed = 20;
  counters->episodes_done = 60;  // 40 simulated in this call
  const std::string line = display.Line(now + std::chrono::seconds(4));
  EXPECT_THAT(line, StartsWith("[2/4] table x a_standard, seed 2: 60/100 episodes, "));
  // About 10 episodes/s (the display started just before `now`), so 4 s left, and two more
  // evaluations of about 8 s each.
  EXPECT_THAT(line, HasSubstr(" episodes/s, 4 s left (study: 2"));
  display.EndEvaluation();
  EXPECT_EQ(display.Line(now), "[2/4] evaluations done");
}

}  // namespace
}  // namespace ge::app
