#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ge/core/grasp.h"
#include "ge/core/gripper.h"
#include "ge/core/task_spec.h"

namespace ge::planning {

/// The planner's settings live in the task (its `planning:` section).
using PlannerParams = PlanningParams;

enum class PlanStatus { kStraight, kPlanned, kNoPathInTime, kInvalidStart, kInvalidGoal };

std::string_view ToString(PlanStatus status);

struct PlanResult {
  PlanStatus status{PlanStatus::kNoPathInTime};
  std::string message;
  std::vector<Eigen::Isometry3d> path;  // X_WG from start to goal; empty unless found
  double seconds{0};                    // wall time of Plan()
};

/// Plans the open gripper's approach to a grasp: from a pre-approach pose
/// `task.simulation.approach_distance` back along the gripper's +z to the grasp pose, keeping
/// the approach axis (+z of G) within the task's cone and the gripper, opened for the grasp,
/// clear of the environment, the neighbours and the object. With planning.push_depth > 0 the
/// poses within push_depth of the grasp pose's TCP may touch the neighbours: they are
/// movable, and the episode simulates the push.
///
/// The nominal start is the pre-approach pose on the grasp's own axis; when it is invalid the
/// start is the first valid one of a fixed set of directions in the cone (nearest to the
/// grasp's axis first) at the same distance, with the roll kept. A direct segment from the
/// start is tried before the sampling planner.
///
/// Threads: build once per (task, gripper) and call Plan() from any number of threads at
/// once; every call builds its own OMPL objects. The result depends only on the target and
/// the seed (the planner's budget is counted in iterations), unless the time guard stops it.
class ApproachPlanner {
 public:
  /// Keeps references to nothing: `task` and `gripper` are copied into collision geometry.
  /// Demands params.IsValid(): the task loader has checked them.
  ApproachPlanner(const TaskSpec& task, const GripperDesign& gripper, const PlannerParams& params);
  ~ApproachPlanner();
  ApproachPlanner(ApproachPlanner&&) noexcept;
  ApproachPlanner& operator=(ApproachPlanner&&) noexcept;

  /// `target.X_OG` is the grasp in the object frame; the goal is task.X_WO * target.X_OG.
  PlanResult Plan(const GraspRecord& target, std::uint64_t seed) const;

  /// True when every pose of `path`, and the poses interpolated between consecutive ones so
  /// that no gripper point moves more than `resolution` (m) between checks, is valid.
  bool PathIsValid(const GraspRecord& target, const std::vector<Eigen::Isometry3d>& path,
                   double resolution) const;

  /// True when the gripper opened for `target` at X_WG is clear (a push allowed) and inside
  /// the cone.
  bool PoseIsValid(const GraspRecord& target, const Eigen::Isometry3d& X_WG) const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ge::planning
