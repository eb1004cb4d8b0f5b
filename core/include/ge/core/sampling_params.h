#pragma once

#include <cstdint>
#include <string>

#include "ge/core/params.h"

namespace ge {

/// The ideal-gripper sampler (SPEC §2.1): a task's `sampling:` section.
struct SamplerParams {
  std::int64_t n{10000};                   // grasps wanted, of the kind `count` names
  std::string count{"targets"};            // "targets" (the paper's N) or "samples"
  double normal_tolerance{0.2618};         // rad (15 deg), between n2 and -n1
  double clearance{0.01};                  // m, added to the grasp width to open the real jaws
  std::int64_t max_draws_per_sample{200};  // gives up after n * this many draws

  bool CountsTargets() const { return count == "targets"; }

  /// The fields as a task file names them, with their checks.
  static const ParamSpec<SamplerParams>& Spec();
  bool IsValid() const { return FirstInvalidField(Spec(), *this) == nullptr; }
  /// Throws InputError naming the first bad field and its value.
  void ValidateOrThrow() const { ValidateParamsOrThrow(Spec(), *this); }
};

}  // namespace ge
