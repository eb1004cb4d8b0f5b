#pragma once

#include "ge/core/params.h"

namespace ge {

/// SE(3) un-biasing filter: no two kept grasps within `distance` and `angle` of each other.
/// A task's `filter:` section.
struct FilterParams {
  double distance{0.005};  // m
  double angle{0.2618};    // rad (15 deg)

  /// The fields as a task file names them, with their checks.
  static const ParamSpec<FilterParams>& Spec();
  bool IsValid() const { return FirstInvalidField(Spec(), *this) == nullptr; }
  /// Throws InputError naming the first bad field and its value.
  void ValidateOrThrow() const { ValidateParamsOrThrow(Spec(), *this); }
};

}  // namespace ge
