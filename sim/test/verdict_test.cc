#include "ge/sim/verdict.h"

#include <optional>
#include <string>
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

// Every combination of the figures: seven flags, slip below or at the limit, interference
// none, at i_max or above, epsilon unknown, below w_min or at it (2304 cases). The header's
// rules as a table, first match wins; and whatever the case, the outcome and reason agree
// (unstable goes with unstable, interference and success with no reason).
TEST(VerdictTest, EveryCombinationFollowsTheDocumentedOrder) {
  using Figures = const EpisodeFigures&;
  struct Rule {
    bool (*applies)(Figures);
    EpisodeVerdict verdict;
  };
  const Thresholds t = Limits();
  static const Rule kRules[] = {
      {[](Figures f) { return f.unreachable; }, {Outcome::kFailure, FailureReason::kUnreachable}},
      {[](Figures f) { return f.unstable; }, {Outcome::kUnstable, FailureReason::kUnstable}},
      {[](Figures f) { return f.hit_fixed; }, {Outcome::kFailure, FailureReason::kFixedCollision}},
      {[](Figures f) { return f.blocked; }, {Outcome::kFailure, FailureReason::kBlocked}},
      {[](Figures f) { return f.out_of_time; }, {Outcome::kFailure, FailureReason::kSlipped}},
      {[](Figures f) { return f.missed; }, {Outcome::kFailure, FailureReason::kMissed}},
      {[](Figures f) { return !f.held; }, {Outcome::kFailure, FailureReason::kDropped}},
      {[](Figures f) { return f.slip >= kSlipLimit; },
       {Outcome::kFailure, FailureReason::kSlipped}},
      {[](Figures f) { return f.epsilon && *f.epsilon < Limits().w_min; },
       {Outcome::kFailure, FailureReason::kLowWrench}},
      {[](Figures f) { return f.interference > Limits().i_max; },
       {Outcome::kInterference, FailureReason::kNone}},
      {[](Figures) { return true; }, {Outcome::kSuccess, FailureReason::kNone}},
  };
  const std::optional<double> epsilons[] = {std::nullopt, 0.5 * t.w_min, t.w_min};
  int cases = 0;
  for (int flags = 0; flags < (1 << 7); ++flags) {
    for (const double slip : {0.5 * kSlipLimit, kSlipLimit}) {
      for (const double interference : {0.0, t.i_max, 2 * t.i_max}) {
        for (const std::optional<double>& epsilon : epsilons) {
          EpisodeFigures f;
          bool* const bits[] = {&f.unreachable, &f.unstable, &f.hit_fixed, &f.blocked,
                                &f.out_of_time, &f.missed,   &f.held};
          for (int b = 0; b < 7; ++b) *bits[b] = (flags >> b) & 1;
          f.slip = slip;
          f.interference = interference;
          f.epsilon = epsilon;
          const Rule* rule = kRules;
          while (!rule->applies(f)) ++rule;
          SCOPED_TRACE("flags " + std::to_string(flags) + ", slip " + std::to_string(slip) +
                       ", interference " + std::to_string(interference) + ", epsilon " +
                       (epsilon ? std::to_string(*epsilon) : "unknown"));
          ExpectVerdict(f, rule->verdict.outcome, rule->verdict.reason);
          const EpisodeVerdict v = Verdict(f, t, kSlipLimit);
          EXPECT_EQ(v.outcome == Outcome::kUnstable, v.reason == FailureReason::kUnstable);
          EXPECT_EQ(v.outcome == Outcome::kFailure,
                    v.reason != FailureReason::kNone && v.reason != FailureReason::kUnstable);
          ++cases;
        }
      }
    }
  }
  EXPECT_EQ(cases, 2304);
}

}  // namespace
}  // namespace ge::sim
