#pragma once

#include <cstdint>

#include "ge/core/params.h"

namespace ge {

/// The ideal-gripper sampler (SPEC §2.1): a task's `sampling:` section.
struct SamplerParams {
  std::int64_t num_samples{10000};         // grasps wanted in the samples database (`n`)
  double normal_tolerance{0.2618};         // rad (15 deg), between n2 and -n1
  double clearance{0.01};                  // m, added to the grasp width to open the real jaws
  std::int64_t max_draws_per_sample{200};  // gives up after num_samples * this many draws

  /// The fields as a task file names them, with their checks.
  static const ParamSpec<SamplerParams>& Spec();
  bool IsValid() const { return FirstInvalidField(Spec(), *this) == nullptr; }
  /// Throws InputError naming the first bad field and its value.
  void ValidateOrThrow() const { ValidateParamsOrThrow(Spec(), *this); }
};

}  // namespace ge
