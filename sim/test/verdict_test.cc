#include "ge/sim/verdict.h"

#include <vector>

#include "gtest/gtest.h"

namespace ge::sim {
namespace {

constexpr double kSlipLimit = 0.01;  // m

Thresholds Limits() {
  Thresholds t;
  t.w_min = 0.05;
  t.i_max = 0.1;
  return t;
}

// Held without slip, no neighbour moved, epsilon not yet known.
EpisodeFigures Held() {
  EpisodeFigures f;
  f.held = true;
  f.slip = 0.002;
  return f;
}

// Everything that can go wrong at once: every flag up, slip and interference too large,
// epsilon too small.
EpisodeFigures Worst() {
  EpisodeFigures f;
  f.unstable = f.hit_fixed = f.blocked = f.out_of_time = f.missed = true;
  f.held = false;
  f.slip = 2 * kSlipLimit;
  f.interference = 1.0;
  f.epsilon = 0.0;
  return f;
}

void ExpectVerdict(const EpisodeFigures& f, Outcome outcome, FailureReason reason) {
  const EpisodeVerdict v = Verdict(f, Limits(), kSlipLimit);
  EXPECT_EQ(v.outcome, outcome) << ToString(v.outcome);
  EXPECT_EQ(v.reason, reason) << ToString(v.reason);
}

TEST(VerdictTest, AHeldGraspWithoutSlipSucceeds) {
  ExpectVerdict(Held(), Outcome::kSuccess, FailureReason::kNone);
}

TEST(VerdictTest, DefaultFiguresAreADrop) {
  ExpectVerdict(EpisodeFigures{}, Outcome::kFailure, FailureReason::kDropped);
}

// A target without an approach is never simulated: its other figures are the defaults.
TEST(VerdictTest, AnUnreachableTargetIsAFailure) {
  EpisodeFigures f;
  f.unreachable = true;
  ExpectVerdict(f, Outcome::kFailure, FailureReason::kUnreachable);
  f = Worst();
  f.unreachable = true;
  ExpectVerdict(f, Outcome::kFailure, FailureReason::kUnreachable);
}

TEST(VerdictTest, UnstableWinsOverEverything) {
  ExpectVerdict(Worst(), Outcome::kUnstable, FailureReason::kUnstable);
}

// Clearing the winning figure each time walks down the precedence, one reason at a time.
TEST(VerdictTest, PrecedenceFromUnstableDownToSuccess) {
  struct Case {
    void (*clear)(EpisodeFigures*);
    Outcome outcome;
    FailureReason reason;
  };
  const std::vector<Case> cases{
      {[](EpisodeFigures* f) { f->unstable = false; }, Outcome::kFailure,
       FailureReason::kFixedCollision},
      {[](EpisodeFigures* f) { f->hit_fixed = false; }, Outcome::kFailure, FailureReason::kBlocked},
      // Out of time reads as a slip: the part never came to rest in the jaws.
      {[](EpisodeFigures* f) { f->blocked = false; }, Outcome::kFailure, FailureReason::kSlipped},
      {[](EpisodeFigures* f) { f->out_of_time = false; }, Outcome::kFailure,
       FailureReason::kMissed},
      {[](EpisodeFigures* f) { f->missed = false; }, Outcome::kFailure, FailureReason::kDropped},
      {[](EpisodeFigures* f) { f->held = true; }, Outcome::kFailure, FailureReason::kSlipped},
      {[](EpisodeFigures* f) { f->slip = 0; }, Outcome::kFailure, FailureReason::kLowWrench},
      {[](EpisodeFigures* f) { f->epsilon = 1.0; }, Outcome::kInterference, FailureReason::kNone},
      {[](EpisodeFigures* f) { f->interference = 0; }, Outcome::kSuccess, FailureReason::kNone},
  };
  EpisodeFigures f = Worst();
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE("case " + std::to_string(i));
    cases[i].clear(&f);
    ExpectVerdict(f, cases[i].outcome, cases[i].reason);
  }
}

TEST(VerdictTest, SlipAtTheLimitIsSlipped) {
  EpisodeFigures f = Held();
  f.slip = kSlipLimit;
  ExpectVerdict(f, Outcome::kFailure, FailureReason::kSlipped);
  f.slip = 0.999 * kSlipLimit;
  ExpectVerdict(f, Outcome::kSuccess, FailureReason::kNone);
}

TEST(VerdictTest, InterferenceOnlyAboveIMax) {
  EpisodeFigures f = Held();
  f.interference = Limits().i_max;
  ExpectVerdict(f, Outcome::kSuccess, FailureReason::kNone);
  f.interference = 1.001 * Limits().i_max;
  ExpectVerdict(f, Outcome::kInterference, FailureReason::kNone);
}

TEST(VerdictTest, LowEpsilonFailsASuccessAndAnInterference) {
  for (const double interference : {0.0, 1.0}) {
    EpisodeFigures f = Held();
    f.interference = interference;
    f.epsilon = 0.999 * Limits().w_min;
    ExpectVerdict(f, Outcome::kFailure, FailureReason::kLowWrench);
  }
}

TEST(VerdictTest, EpsilonAtWMinPasses) {
  EpisodeFigures f = Held();
  f.epsilon = Limits().w_min;
  ExpectVerdict(f, Outcome::kSuccess, FailureReason::kNone);
  f.interference = 1.0;
  ExpectVerdict(f, Outcome::kInterference, FailureReason::kNone);
}

TEST(VerdictTest, UnknownEpsilonIsNotChecked) {
  EpisodeFigures f = Held();
  ASSERT_FALSE(f.epsilon.has_value());
  ExpectVerdict(f, Outcome::kSuccess, FailureReason::kNone);
  f.interference = 1.0;
  ExpectVerdict(f, Outcome::kInterference, FailureReason::kNone);
}

TEST(VerdictTest, EpsilonDoesNotRescueAFailure) {
  EpisodeFigures f = Held();
  f.slip = kSlipLimit;
  f.epsilon = 1.0;
  ExpectVerdict(f, Outcome::kFailure, FailureReason::kSlipped);
}

}  // namespace
}  // namespace ge::sim
