#pragma once

#include <vector>

#include "ge/core/grasp.h"
#include "ge/core/task_spec.h"

namespace ge::grasp {

/// Angle (rad) between two grasp orientations, counting a parallel gripper's symmetry:
/// turning it half a turn about its approach axis swaps the jaws and is the same grasp.
double GraspAngle(const Eigen::Isometry3d& X_OA, const Eigen::Isometry3d& X_OB);

/// True when two grasps are closer than the filter allows: TCPs within `distance` AND
/// orientations within `angle`, in the filter's shape (FilterParams::shape).
bool TooClose(const GraspRecord& a, const GraspRecord& b, const FilterParams& params);

/// SE(3) un-biasing (SPEC §2.3): walks the grasps in order and keeps each one unless a
/// kept grasp is TooClose to it. Deterministic; a KD-tree over the kept TCPs makes it
/// O(n log n) for the usual spacing.
std::vector<GraspRecord> FilterSe3(const std::vector<GraspRecord>& grasps,
                                   const FilterParams& params);

}  // namespace ge::grasp
