#pragma once

#include <string>

#include "ge/core/params.h"

namespace ge {

/// SE(3) un-biasing filter: no two kept grasps within `distance` and `angle` of each other.
/// A task's `filter:` section (the prefilter of the episodes) and `coverage_filter:` (C's).
struct FilterParams {
  double distance{0.005};  // m
  double angle{0.2618};    // rad (15 deg)
  // "ball": TCPs within `distance`, orientations within `angle` with the jaws' swap counted
  // as the same grasp; "box": the original's 7-D box (each TCP axis within `distance`, each
  // axis-angle axis component within 2 sin(angle / 4), the angle within `angle`).
  std::string shape{"ball"};

  /// The coverage filter's defaults: the original's 10 mm and 15 deg.
  static FilterParams Coverage() { return {0.01, 0.2618, "ball"}; }

  /// The fields as a task file names them, with their checks.
  static const ParamSpec<FilterParams>& Spec();
  /// The same fields, named as the `coverage_filter` section.
  static const ParamSpec<FilterParams>& CoverageSpec();
  bool IsValid() const { return FirstInvalidField(Spec(), *this) == nullptr; }
  /// Throws InputError naming the first bad field and its value.
  void ValidateOrThrow() const { ValidateParamsOrThrow(Spec(), *this); }
};

}  // namespace ge
