#pragma once

#include "ge/core/params.h"

namespace ge {

/// Limits a simulated grasp must respect to count as a success (SPEC §2.5): a task's
/// `thresholds:` section.
struct Thresholds {
  double w_min{0};               // least epsilon
  double i_max{0.1};             // most interference (weighted m + rad)
  double translation_weight{1};  // per m of neighbour translation
  double rotation_weight{1};     // per rad of neighbour rotation

  /// The fields as a task file names them, with their checks.
  static const ParamSpec<Thresholds>& Spec();
  bool IsValid() const { return FirstInvalidField(Spec(), *this) == nullptr; }
  /// Throws InputError naming the first bad field and its value.
  void ValidateOrThrow() const { ValidateParamsOrThrow(Spec(), *this); }
};

}  // namespace ge
