#pragma once

#include <string>

#include "episode_world.h"
#include "ge/core/task_spec.h"

namespace ge::sim::internal {

// The watchdog of an episode: after every step it checks the physics (non-finite states,
// body speeds, penetration depth and how long it lasts) and the gripper touching a fixed
// obstacle, tells a jam from a blow-up, and keeps the first reason to stop as the note.
class EpisodeMonitor {
 public:
  // The approach takes `approach_steps`; a crash at its end shows for crash_time more.
  EpisodeMonitor(const SimParams& p, int approach_steps);

  // Checks `world` after its step number `step`; false once the episode has to stop.
  bool Check(const EpisodeWorld& world, int step);
  // Names the phase the following steps belong to, for the note ("approach", "hold", ...).
  void set_phase(const char* phase) { phase_ = phase; }

  bool unstable() const { return unstable_; }
  bool hit_fixed() const { return hit_fixed_; }
  bool blocked() const { return blocked_; }
  // What ended the episode early, with its figures ("" if nothing did).
  const std::string& note() const { return note_; }

 private:
  void CheckBodies(const EpisodeWorld& world, int step);
  void CheckContacts(const EpisodeWorld& world, int step);
  // Raises `which` and keeps the first reason an episode had to stop, for the report.
  void Flag(bool* which, const std::string& what, int step);
  bool InApproach(int step) const { return step <= approach_steps_ + crash_steps_; }

  const SimParams& p_;
  int approach_steps_{0};
  int crash_steps_{0};       // after the approach, in which a crash still shows
  int deep_limit_{0};        // steps a deep penetration may last
  int deep_steps_{0};        // consecutive steps with a penetration deeper than the limit
  bool deep_is_jam_{false};  // that run of steps is the gripper jamming, not the physics
  bool unstable_{false};
  bool hit_fixed_{false};
  bool blocked_{false};
  const char* phase_{"approach"};
  std::string note_;
};

}  // namespace ge::sim::internal
