#include "ge/core/grasp.h"

#include <cstring>

#include "ge/core/error.h"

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

namespace {

// The fixed-size part of an encoded episode; the note's bytes and the approach's poses follow.
struct EpisodeHead {
  std::int64_t grasp_id;
  Outcome outcome;
  FailureReason reason;
  double epsilon, interference, slip;
  bool has_end;
  PoseRecord end;
  std::uint64_t note_size, approach_size;
};

}  // namespace

std::string EncodeEpisode(const EpisodeRecord& e) {
  const EpisodeHead head{e.grasp_id,
                         e.outcome,
                         e.reason,
                         e.epsilon,
                         e.interference,
                         e.slip,
                         e.X_GO_end.has_value(),
                         e.X_GO_end.value_or(PoseRecord{}),
                         e.note.size(),
                         e.approach.size()};
  std::string bytes(reinterpret_cast<const char*>(&head), sizeof head);
  bytes += e.note;
  if (!e.approach.empty()) {
    bytes.append(reinterpret_cast<const char*>(e.approach.data()),
                 e.approach.size() * sizeof(PoseRecord));
  }
  return bytes;
}

EpisodeRecord DecodeEpisode(std::string_view bytes) {
  EpisodeHead head{};
  GE_DEMAND(bytes.size() >= sizeof head);
  std::memcpy(&head, bytes.data(), sizeof head);
  GE_DEMAND(bytes.size() == sizeof head + head.note_size + head.approach_size * sizeof(PoseRecord));
  EpisodeRecord e{head.grasp_id, head.outcome,      head.reason,
                  head.epsilon,  head.interference, head.slip};
  if (head.has_end) e.X_GO_end = head.end;
  e.note.assign(bytes.data() + sizeof head, head.note_size);
  e.approach.resize(head.approach_size);
  if (head.approach_size > 0) {
    std::memcpy(e.approach.data(), bytes.data() + sizeof head + head.note_size,
                head.approach_size * sizeof(PoseRecord));
  }
  return e;
}

}  // namespace ge
