#pragma once

#include <cstdint>
#include <vector>

#include "ge/core/grasp.h"
#include "ge/core/object_model.h"
#include "ge/core/task_spec.h"

namespace ge::grasp {

/// Where the sampler's draws went: each draw either becomes a sample or is rejected for
/// exactly one reason.
struct SamplerCounts {
  std::int64_t draws{0};
  std::int64_t no_exit{0};       // the ray through the part found no exit point
  std::int64_t not_opposed{0};   // exit normal not anti-parallel within the tolerance
  std::int64_t too_wide{0};      // width above the gripper's opening
  std::int64_t outside_cone{0};  // approach axis outside the task's cone
  std::int64_t accepted{0};
};

struct SampleSet {
  std::vector<GraspRecord> grasps;  // in draw order; id = draw index
  SamplerCounts counts;
  bool exhausted{false};  // true when the draw budget ran out before num_samples
};

/// The ideal-gripper sampler of SPEC §2.1. Each draw: a point on the surface, uniform by
/// area, and its normal n1; a ray from it along -n1 to the first exit point, with normal
/// n2; accepted when angle(n2, -n1) <= tolerance and the width fits `max_opening`; the
/// approach axis is a uniform roll about the grasp axis, kept when it lies inside the
/// task's cone (X_WO maps it to the world). Draw k uses random stream (seed, k), so the
/// result is the same for any thread count.
SampleSet SampleGrasps(const ObjectModel& object, const Eigen::Isometry3d& X_WO,
                       const ApproachSpec& approach, const SamplerParams& params,
                       double max_opening, std::uint64_t seed, int threads);

}  // namespace ge::grasp
