#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "ge/metrics/gripper_metrics.h"
#include "ge/metrics/wrench_quality.h"
#include "ge/pipeline/sampling.h"
#include "ge/sim/grasp_sim.h"

namespace ge::pipeline {

struct EvaluationOptions {
  std::uint64_t seed{0};
  int threads{1};
  /// Epsilon from the simulated contacts: <= 3 points per jaw patch with 6-edge cones.
  metrics::WrenchParams wrench{6};
  std::string cache_dir;  // convex decompositions; "" for none
};

/// One gripper on one task, sampled, simulated and scored (SPEC §2).
struct Evaluation {
  GraspDatabases databases;
  std::vector<EpisodeRecord> episodes;  // one per filtered target, in target order
  metrics::GripperMetrics metrics;
  std::int64_t simulated_steps{0};
  std::string object_geometry;            // how the part's collision geometry was built
  std::map<std::string, double> seconds;  // wall time per stage
};

/// Runs every stage; each is written to `store` (when not null) as soon as it is done.
/// Episodes run on options.threads threads, each with its own Bullet workspace; the result
/// does not depend on the thread count.
Evaluation Evaluate(const TaskSpec& task, const GripperDesign& gripper,
                    const EvaluationOptions& options, store::Store* store, std::int64_t run);

}  // namespace ge::pipeline
