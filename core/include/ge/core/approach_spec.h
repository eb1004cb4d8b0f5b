#pragma once

#include <Eigen/Core>

#include "ge/core/params.h"

namespace ge {

/// Allowed approach: the gripper's +z axis, in the world, within `cone_angle` of `direction`.
/// A task's `approach:` section.
struct ApproachSpec {
  Eigen::Vector3d direction{0, 0, -1};  // world: the way the gripper moves in; unit once loaded
  double cone_angle{0.7854};            // rad (45 deg), `cone_deg` in the file

  /// The fields as a task file names them, with their checks.
  static const ParamSpec<ApproachSpec>& Spec();
  bool IsValid() const { return FirstInvalidField(Spec(), *this) == nullptr; }
  /// Throws InputError naming the first bad field and its value.
  void ValidateOrThrow() const { ValidateParamsOrThrow(Spec(), *this); }
};

}  // namespace ge
