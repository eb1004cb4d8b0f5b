#pragma once

#include <cmath>
#include <string>

#include "ge/core/params.h"

namespace ge {

/// How the quality indices combine into one figure of merit Q: a task's `quality:` section.
/// Each weight is >= 0 (0 leaves the index out) and they sum to more than 0.
struct QualityParams {
  std::string combine{"geometric"};  // "geometric" (weighted geometric mean) or "sum"
  double success{1};                 // S
  double coverage{1};                // C
  double wrench{1};                  // W, as min(1, W / wrench_full)
  double wrench_top20{0};            // W20, likewise
  double robustness{1};
  // Out by default: on round parts it lies near 0 (a part that turns about its own axis
  // counts as misaligned), and a geometric mean would then follow it alone.
  double alignment{0};
  double stress{1};
  double volume{1};
  /// The epsilon that counts as full marks: the reference jaws' W lies at 0.06-0.09.
  double wrench_full{0.1};

  static const ParamSpec<QualityParams>& Spec();
  bool IsValid() const { return FirstInvalidField(Spec(), *this) == nullptr; }
  void ValidateOrThrow() const { ValidateParamsOrThrow(Spec(), *this); }
};

/// How the robustness and alignment indices perturb the successful grasps: a task's
/// `robustness:` section. Copy k of n re-simulates success k mod (number of successes)
/// with its pose moved by Gaussian noise drawn from the seed.
struct RobustnessParams {
  int n{50};                           // perturbed copies; 0 computes neither index
  double position_sigma{0.003};        // per axis of the gripper frame (m)
  double angle_sigma{8 * M_PI / 180};  // per axis-angle component (rad)

  static const ParamSpec<RobustnessParams>& Spec();
  bool IsValid() const { return FirstInvalidField(Spec(), *this) == nullptr; }
  void ValidateOrThrow() const { ValidateParamsOrThrow(Spec(), *this); }
};

}  // namespace ge
