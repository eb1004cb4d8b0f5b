#include "ge/core/grasp.h"

namespace ge {

std::string_view ToString(Outcome outcome) {
  switch (outcome) {
    case Outcome::kSuccess:
      return "success";
    case Outcome::kInterference:
      return "interference";
    case Outcome::kFailure:
      return "failure";
    case Outcome::kUnstable:
      return "unstable";
  }
  return "?";
}

std::string_view ToString(FailureReason reason) {
  switch (reason) {
    case FailureReason::kNone:
      return "none";
    case FailureReason::kMissed:
      return "missed";
    case FailureReason::kDropped:
      return "dropped";
    case FailureReason::kSlipped:
      return "slipped";
    case FailureReason::kLowWrench:
      return "low_wrench";
    case FailureReason::kFixedCollision:
      return "fixed_collision";
    case FailureReason::kBlocked:
      return "blocked";
    case FailureReason::kUnreachable:
      return "unreachable";
    case FailureReason::kUnstable:
      return "unstable";
  }
  return "?";
}

}  // namespace ge
