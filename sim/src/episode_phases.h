#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "bullet_shapes.h"
#include "episode_monitor.h"
#include "episode_world.h"
#include "ge/core/grasp.h"
#include "ge/sim/grasp_sim.h"
#include "ge/sim/verdict.h"
#include "model_data.h"

namespace ge::sim::internal {

// One episode in progress: its world, its watchdog, and what one phase hands to the next.
struct Episode {
  Episode(const SimModel::Data& model, const WorkspaceShapes& shapes, const GraspRecord& grasp,
          const std::vector<Eigen::Isometry3d>& approach);

  // One time step with the base at X_WG_cmd and the jaws driven at `jaw_speed` (m/s,
  // outwards); false when the monitor stops the episode.
  bool Step(const Eigen::Isometry3d& X_WG_cmd, double jaw_speed);
  // Step, then false also once max_time is used up (out of time).
  bool StepInTime(const Eigen::Isometry3d& X_WG_cmd, double jaw_speed);

  const SimModel::Data& m;
  const SimParams& p;
  const std::int64_t grasp_id;
  const Eigen::Isometry3d X_WG;  // the gripper at the grasp
  // One pose per step from the pre-approach pose to X_WG.
  const std::vector<Eigen::Isometry3d> approach_poses;
  EpisodeWorld world;
  EpisodeMonitor monitor;
  const int max_steps;
  int steps{0};
  Eigen::Isometry3d X_WGt{Eigen::Isometry3d::Identity()};      // the base's last commanded pose
  Eigen::Isometry3d X_GP_lift{Eigen::Isometry3d::Identity()};  // part in the jaws at lift
  std::vector<Contact> patches[2];         // each jaw's contacts over the hold's last patch_time
  std::vector<Contact> contacts;           // the patches spread, <= 4 per jaw
  EpisodeFigures figures;                  // the monitor's flags join them in Finish
  EpisodeTrajectory* trajectory{nullptr};  // recorded into when not null
  // Adds the bodies' poses now to `trajectory`; at most one frame per step.
  void Record();
};

// The phases, in order. Each returns false when the episode has to stop there.
// Along the approach path with the jaws held open.
bool Approach(Episode* e);
// Closes until the jaws stall; missed unless both then touch the part.
bool Close(Episode* e);
// Squeezes until the part rests, then settle_time longer.
bool Squeeze(Episode* e);
// Lifts along world +z by lift_height: up to lift_speed at lift_acceleration, and to a stop.
bool Lift(Episode* e);
// Holds the lifted pose (shaking if asked) and gathers the contact patches.
bool Hold(Episode* e);

// After a complete hold: slip, interference, whether the part is held, the contacts.
void Measure(Episode* e);
// The outcome of the episode from its figures, whichever phase it ended in.
EpisodeOutcome Finish(Episode* e);

}  // namespace ge::sim::internal
