#pragma once

#include <cstdint>
#include <vector>

#include "ge/core/grasp.h"
#include "ge/core/object_model.h"
#include "ge/core/task_spec.h"
#include "ge/grasp/target_check.h"

namespace ge::grasp {

/// Where the sampler's draws went: each draw either becomes a sample or is rejected for
/// exactly one reason.
struct SamplerCounts {
  std::int64_t draws{0};
  std::int64_t no_exit{0};       // the ray through the part found no exit point
  std::int64_t not_opposed{0};   // exit normal not anti-parallel within the tolerance
  std::int64_t too_wide{0};      // width above the gripper's opening
  std::int64_t outside_cone{0};  // approach axis outside the task's cone
  std::int64_t accepted{0};      // samples
  std::int64_t targets{0};       // samples where the open gripper is free
};

struct SampleSet {
  std::vector<GraspRecord> grasps;   // the samples, in draw order; id = draw index
  std::vector<GraspRecord> targets;  // the free samples, in draw order (with a checker)
  SamplerCounts counts;
  bool exhausted{false};  // true when the draw budget ran out before n
};

/// The ideal-gripper sampler of SPEC §2.1. Each draw: a point on the surface, uniform by
/// area, and its normal n1; a ray from it along -n1 to the first exit point, with normal
/// n2; accepted when angle(n2, -n1) <= tolerance and the width fits `max_opening`; the
/// approach axis is a uniform roll about the grasp axis, kept when it lies inside the
/// task's cone (X_WO maps it to the world). With a checker, each sample is also checked for
/// the real gripper (SPEC §2.2) as it is drawn. Draws stop at the n-th sample or, with
/// `count: targets` (which needs a checker), the n-th target, or when n *
/// max_draws_per_sample draws are spent. Draw k uses random stream (seed, k), so the result
/// is the same for any thread count.
SampleSet SampleGrasps(const ObjectModel& object, const Eigen::Isometry3d& X_WO,
                       const ApproachSpec& approach, const SamplerParams& params,
                       double max_opening, std::uint64_t seed, int threads,
                       const TargetChecker* checker = nullptr);

}  // namespace ge::grasp
