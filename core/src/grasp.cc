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

PoseRecord PoseRecord::Of(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d& t = X.translation();
  return {{t.x(), t.y(), t.z()}, {q.w(), q.x(), q.y(), q.z()}};
}

Eigen::Isometry3d PoseRecord::Isometry() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return X;
}

}  // namespace ge
