#pragma once

// The robustness and alignment indices: how the successes fare when the gripper's pose is
// off by the noise of a real cell.

#include <cstdint>
#include <optional>
#include <vector>

#include "ge/core/grasp.h"
#include "ge/core/quality_params.h"

namespace ge::metrics {

struct RobustnessIndices {
  // The successes among the copies, over the copies less the unstable ones; nullopt with no
  // copies (no successes to perturb, or n = 0) or when all were unstable.
  std::optional<double> robustness;
  // 1 - mean_i(rms_i / sigma_i), clipped at 0: rms_i the root mean square over the
  // successful copies of component i (x, y, z, and the axis-angle rotation's three) of where
  // the part ends up in the jaws against where the unperturbed grasp left it, sigma_i the
  // noise put in on that component. 1: the jaws bring the part back to the same place
  // whatever the error; 0: it stays as far off as it was put, or further. Components with
  // sigma 0 take no part; nullopt with no successful copy or both sigmas 0.
  std::optional<double> alignment;
  std::int64_t copies{0};
  std::int64_t success{0};
  std::int64_t unstable{0};
};

/// `copies[k]` re-simulated the success `bases[k]` with its pose perturbed by `noise`; both
/// have end poses (GE_DEMAND), as the same length.
RobustnessIndices ComputeRobustness(const std::vector<EpisodeRecord>& bases,
                                    const std::vector<EpisodeRecord>& copies,
                                    const RobustnessParams& noise);

}  // namespace ge::metrics
