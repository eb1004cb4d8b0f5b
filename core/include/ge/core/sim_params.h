#pragma once

#include "ge/core/params.h"

namespace ge {

/// Settings of one simulated grasp (SPEC §2.5): a task's `simulation:` section, every field
/// under its own name. Times in s, lengths in m (or `_mm` in the file), speeds in m/s.
struct SimParams {
  double time_step{1.0 / 240};
  int solver_iterations{20};
  double approach_distance{0.3};  // the pre-approach pose lies this far back along +z of G
  double approach_speed{1.0};
  double close_timeout{2.0};  // give up closing after this long
  double rest_speed{0.001};   // the object is at rest below this speed...
  double rest_time{0.02};     // ...for longer than this (5 steps at 240 Hz)
  double settle_time{1.5};    // then the squeeze goes on this long before the lift
  double lift_height{0.1};    // along world +z
  double lift_speed{0.2};
  // Speeding up to lift_speed and slowing to a stop: a robot's linear move (a UR arm's
  // default tool acceleration), not a jump to full speed that the grip must absorb at once.
  double lift_acceleration{1.2};     // m/s^2
  double hold_time{0.5};             // held after the lift before the verdict
  bool shake{false};                 // shake about the lifted pose during the hold
  double max_time{8.0};              // simulated time budget of the whole episode
  double slip_limit{0.01};           // object motion relative to the jaws during the lift
  double max_body_speed{10.0};       // faster is a physics blow-up
  double max_penetration{0.005};     // deeper for penetration_time is a blow-up or a jam
  double penetration_time{0.0125};   // 3 steps at 240 Hz: a jaw overshooting an edge is shorter
  double crash_time{0.05};           // after the approach, a crash still shows in the contacts
  double touch_distance{0.002};      // contact points closer than this touch
  double contact_threshold{0.0025};  // contact points are made within, and kept up to, this
  double patch_time{0.1};            // the hold's last stretch, over which the patches gather
  double shake_amplitude{0.02};      // along world x, when shaking
  double shake_frequency{2.0};       // Hz
  double collision_margin{0.001};    // Bullet's margin; its 4 cm default inflates small parts
  double jaw_mass{0.1};              // kg per jaw
  // The part's and its neighbours' rolling resistance: the lever (m) of the torque that
  // resists rolling at a contact, times the other body's friction. Bullet's contacts have
  // none, so a cap on its side rolls on for as long as it is simulated; parts in a bin need it.
  double rolling_friction{0};
  // A bin's resting parts sleep through an episode, fixed where they lie and costing
  // nothing, until the gripper, or a body that has moved by 1 mm, touches them.
  bool sleep{true};

  /// The fields as a task file names them, with their checks.
  static const ParamSpec<SimParams>& Spec();
  bool IsValid() const { return FirstInvalidField(Spec(), *this) == nullptr; }
  /// Throws InputError naming the first bad field and its value.
  void ValidateOrThrow() const { ValidateParamsOrThrow(Spec(), *this); }
  /// The whole number of steps nearest to `seconds`, at least 1.
  int Steps(double seconds) const;
};

}  // namespace ge
