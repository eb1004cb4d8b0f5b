#pragma once

#include <memory>

#include "ge/collision/gripper_geometry.h"
#include "ge/core/grasp.h"
#include "ge/core/object_model.h"
#include "ge/core/task_spec.h"

namespace ge::grasp {

/// Checks placements of the open gripper (SPEC §2.2) against the part and every fixed
/// obstacle of the cell: planes, boxes, fixed meshes and the scanned map. Movable neighbours
/// are left out, as in the original implementation: touching them is what interference
/// measures, and the planner still refuses a goal inside one.
class TargetChecker {
 public:
  TargetChecker(const ObjectModel& object, const Eigen::Isometry3d& X_WO,
                const Environment& environment, const collision::GripperGeometry& gripper,
                double clearance);
  /// The task's part, pose, fixed obstacles and clearance.
  TargetChecker(const TaskSpec& task, const collision::GripperGeometry& gripper);
  ~TargetChecker();

  /// True when the open gripper at the grasp (in the part's frame) touches or is swallowed
  /// by the part or a fixed obstacle.
  bool Collides(const GraspRecord& grasp) const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ge::grasp
