#pragma once

#include <optional>

#include "ge/core/grasp.h"
#include "ge/core/task_spec.h"

namespace ge::sim {

/// What one episode observed: the figures its verdict rests on. An episode that stopped
/// early leaves the later figures at their defaults.
struct EpisodeFigures {
  bool unreachable{false};        // no collision-free approach: no episode ran at all
  bool unstable{false};           // the physics blew up: non-finite state, speed, deep penetration
  bool hit_fixed{false};          // the gripper touched a fixed obstacle
  bool blocked{false};            // the approaching gripper rammed a body it could not push aside
  bool out_of_time{false};        // max_time ran out before the part was held and lifted
  bool missed{false};             // the jaws stalled without both touching the part
  bool held{false};               // both jaws touch the part after the hold
  double slip{0};                 // m, part motion relative to the jaws from the lift's start
  double interference{0};         // weighted pose change of the movable neighbours (m + rad)
  std::optional<double> epsilon;  // Ferrari-Canny quality; unknown until metrics computes it
};

struct EpisodeVerdict {
  Outcome outcome{Outcome::kFailure};
  FailureReason reason{FailureReason::kMissed};
};

/// The outcome of an episode and why, from its figures alone. The first that applies wins:
/// unreachable, unstable, fixed collision, blocked, out of time (slipped), missed, dropped (not
/// held), slipped (slip >= slip_limit, m); then interference above thresholds.i_max, else success;
/// and either turns into a low_wrench failure when epsilon is known and below w_min.
EpisodeVerdict Verdict(const EpisodeFigures& figures, const Thresholds& thresholds,
                       double slip_limit);

}  // namespace ge::sim
