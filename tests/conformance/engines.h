#pragma once

// Both engines' views of one task and gripper, for the conformance suite: FCL as the target
// check and the approach planner use it, and Bullet as an episode builds its world.

#include <Eigen/Geometry>
#include <string>

#include "bullet_shapes.h"  // sim/src: the episode's Bullet shapes
#include "ge/collision/gripper_geometry.h"
#include "ge/core/grasp.h"
#include "ge/core/gripper.h"
#include "ge/core/task_spec.h"
#include "ge/grasp/target_check.h"
#include "ge/planning/approach_planner.h"
#include "ge/sim/grasp_sim.h"

namespace ge::conformance {

class Engines {
 public:
  /// `cache_dir` keeps the convex decompositions ("" for none). The task's map, if it names
  /// one, must be resolved.
  Engines(const TaskSpec& task, const GripperDesign& gripper, const std::string& cache_dir);
  Engines(const Engines&) = delete;
  Engines& operator=(const Engines&) = delete;

  /// The target check's verdict: the gripper opened for `grasp`, at the grasp, touches or is
  /// swallowed by the part or a fixed obstacle.
  bool TargetCheckCollides(const GraspRecord& grasp) const;
  /// The planner's verdict on the same pose: outside the cone, or not clear of everything
  /// (neighbours included).
  bool PlannerRejects(const GraspRecord& grasp) const;
  /// The deepest penetration (m, 0 for none) between the gripper, opened for `grasp` and
  /// placed at X_WG, and any other body of the episode's world as it is built for the first
  /// step: the contacts the episode's monitor reads after that step.
  double BulletDepth(const GraspRecord& grasp, const Eigen::Isometry3d& X_WG) const;

  const TaskSpec& task() const { return task_; }
  const planning::ApproachPlanner& planner() const { return planner_; }
  const sim::SimModel& model() const { return model_; }

 private:
  TaskSpec task_;
  collision::GripperGeometry geometry_;
  grasp::TargetChecker checker_;  // refers to geometry_
  planning::ApproachPlanner planner_;
  sim::SimModel model_;
  sim::internal::WorkspaceShapes shapes_;
};

}  // namespace ge::conformance
