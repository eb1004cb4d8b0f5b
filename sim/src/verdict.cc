#include "ge/sim/verdict.h"

namespace ge::sim {

EpisodeVerdict Verdict(const EpisodeFigures& figures, const Thresholds& thresholds,
                       double slip_limit) {
  if (figures.unreachable) return {Outcome::kFailure, FailureReason::kUnreachable};
  if (figures.unstable) return {Outcome::kUnstable, FailureReason::kUnstable};
  if (figures.hit_fixed) return {Outcome::kFailure, FailureReason::kFixedCollision};
  if (figures.blocked) return {Outcome::kFailure, FailureReason::kBlocked};
  // Out of time: the part never came to rest in the jaws.
  if (figures.out_of_time) return {Outcome::kFailure, FailureReason::kSlipped};
  if (figures.missed) return {Outcome::kFailure, FailureReason::kMissed};
  if (!figures.held) return {Outcome::kFailure, FailureReason::kDropped};
  if (figures.slip >= slip_limit) return {Outcome::kFailure, FailureReason::kSlipped};
  // A grasp too weak fails whether or not it disturbed the neighbours.
  if (figures.epsilon && *figures.epsilon < thresholds.w_min) {
    return {Outcome::kFailure, FailureReason::kLowWrench};
  }
  if (figures.interference > thresholds.i_max)
    return {Outcome::kInterference, FailureReason::kNone};
  return {Outcome::kSuccess, FailureReason::kNone};
}

}  // namespace ge::sim
