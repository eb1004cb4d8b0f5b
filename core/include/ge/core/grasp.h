#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ge {

/// One grasp of the ideal (infinitely thin, never colliding) parallel gripper.
/// Gripper frame G (see ge/core/gripper.h): origin at the TCP midway between the
/// contacts, +y from contact 2 to contact 1 (the closing axis), +z the approach direction.
struct GraspRecord {
  std::int64_t id{0};    // the sampler draw that made it: stable for a seed
  Eigen::Vector3d p_O1;  // contact on the +y jaw, object frame (m)
  Eigen::Vector3d n_O1;  // outward surface normal there (unit)
  Eigen::Vector3d p_O2;  // contact on the -y jaw (m)
  Eigen::Vector3d n_O2;  // outward surface normal there (unit)
  double width{0};       // |p_O1 - p_O2| (m)
  Eigen::Isometry3d X_OG{Eigen::Isometry3d::Identity()};
};

/// One point contact on the object, in the object frame O: what the simulation reports and
/// the wrench quality consumes.
struct Contact {
  Eigen::Vector3d p{Eigen::Vector3d::Zero()};  // contact point (m)
  Eigen::Vector3d n{Eigen::Vector3d::Zero()};  // unit normal into the object (finger push)
  double mu{0};                                // Coulomb friction coefficient, >= 0
};

/// How a simulated grasp ended (SPEC §2.5).
enum class Outcome { kSuccess, kInterference, kFailure, kUnstable };

/// Why, for every outcome other than success.
enum class FailureReason {
  kNone,            // success, or interference (the only failed criterion is i_max)
  kMissed,          // the jaws closed without holding the object
  kDropped,         // lost during the lift
  kSlipped,         // still touched but moved more than the slip limit
  kLowWrench,       // held, but epsilon below w_min
  kFixedCollision,  // the gripper touched a fixed obstacle
  kBlocked,         // the approaching gripper rammed a body it could not push aside
  kUnreachable,     // no approach path
  kUnstable,        // the physics blew up (NaN, energy jump, deep penetration)
};

/// Every value, in declaration order: keep in step with the enums.
inline constexpr std::array<Outcome, 4> kAllOutcomes{Outcome::kSuccess, Outcome::kInterference,
                                                     Outcome::kFailure, Outcome::kUnstable};
inline constexpr std::array<FailureReason, 9> kAllFailureReasons{
    FailureReason::kNone,    FailureReason::kMissed,      FailureReason::kDropped,
    FailureReason::kSlipped, FailureReason::kLowWrench,   FailureReason::kFixedCollision,
    FailureReason::kBlocked, FailureReason::kUnreachable, FailureReason::kUnstable};

std::string_view ToString(Outcome outcome);
std::string_view ToString(FailureReason reason);

/// A rigid pose as plain numbers (worker processes send them as their bytes).
struct PoseRecord {
  std::array<double, 3> t{0, 0, 0};     // translation (m)
  std::array<double, 4> q{1, 0, 0, 0};  // unit quaternion w, x, y, z

  static PoseRecord Of(const Eigen::Isometry3d& X);
  Eigen::Isometry3d Isometry() const;
};

/// Simulated time between two frames of a recorded episode: 30 frames a second.
inline constexpr double kTrajectoryInterval = 1.0 / 30;

/// The bodies of one episode along its course, for a replay: a frame every
/// kTrajectoryInterval, and one at the end.
struct EpisodeTrajectory {
  /// The bodies of each frame, in order: "part" (frame O), "gripper" (G), "jaw 1", "jaw 2"
  /// (J), then "neighbour 1", ... (their object frames).
  std::vector<std::string> bodies;
  std::vector<double> times;                           // s from the episode's start
  std::vector<std::vector<Eigen::Isometry3d>> frames;  // per time, a world pose per body
};

/// The verdict on one filtered target and the figures behind it.
struct EpisodeRecord {
  std::int64_t grasp_id{0};
  Outcome outcome{Outcome::kFailure};
  FailureReason reason{FailureReason::kMissed};
  double epsilon{0};       // Ferrari-Canny quality of the final contacts
  double interference{0};  // weighted pose change of the movable neighbours
  double slip{0};          // object motion relative to the jaws during the lift (m)
  /// The part in the gripper frame (origin at the TCP) at the episode's end (after the
  /// lift, when it got that far); none for a target that was never simulated.
  std::optional<PoseRecord> X_GO_end{};
  std::string note{};  // what ended the episode early, with its figures ("" if nothing did)
  /// The planned approach it came in along (X_WG, the last pose the grasp's); empty when it
  /// came straight along its approach axis.
  std::vector<PoseRecord> approach{};
};

/// An episode as bytes, for a worker process's pipe; DecodeEpisode reads them back whole.
std::string EncodeEpisode(const EpisodeRecord& e);
EpisodeRecord DecodeEpisode(std::string_view bytes);

}  // namespace ge
