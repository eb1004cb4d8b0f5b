#pragma once

#include <vector>

#include "ge/collision/gripper_geometry.h"
#include "ge/core/grasp.h"
#include "ge/core/object_model.h"

namespace ge::grasp {

/// Checks placements of the open gripper against one part, in the part's frame.
class TargetChecker {
 public:
  TargetChecker(const ObjectModel& object, const collision::GripperGeometry& gripper,
                double clearance);
  ~TargetChecker();

  /// True when the open gripper at the grasp touches or is swallowed by the part.
  bool Collides(const GraspRecord& grasp) const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

/// The samples where the open gripper misses the part (SPEC §2.2), in input order.
std::vector<GraspRecord> FindTargets(const std::vector<GraspRecord>& samples,
                                     const TargetChecker& checker, int threads);

}  // namespace ge::grasp
