#pragma once

#include <string>

#include "ge/core/params.h"

namespace ge {

/// Planning of each target's approach inside the cone (ge::planning): a task's `planning:`
/// section.
struct PlanningParams {
  bool enabled{true};                 // false: every target straight along its own axis
  int max_iterations{5000};           // of the sampling planner per target (~0.1 s here)
  double time_budget{10.0};           // s per target: a guard only, the iterations decide
  std::string planner{"rrtconnect"};  // rrtconnect | rrt
  double resolution{0.002};           // m, largest motion of any gripper point between checks
  double workspace_margin{0.3};       // m, SE(3) position bounds around start and goal
  // m: over this last stretch of its approach the open gripper may push the movable
  // neighbours (a bin's other parts) rather than keep clear of them; the episode simulates
  // the push. 0: the neighbours are obstacles all the way.
  double push_depth{0.0};

  /// The fields as a task file names them, with their checks.
  static const ParamSpec<PlanningParams>& Spec();
  bool IsValid() const { return FirstInvalidField(Spec(), *this) == nullptr; }
  /// Throws InputError naming the first bad field and its value.
  void ValidateOrThrow() const { ValidateParamsOrThrow(Spec(), *this); }
};

}  // namespace ge
