#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ge/metrics/gripper_metrics.h"
#include "ge/metrics/jaw_indices.h"
#include "ge/metrics/robustness.h"
#include "ge/metrics/wrench_quality.h"
#include "ge/pipeline/bin_pick.h"
#include "ge/pipeline/sampling.h"

namespace ge::pipeline {

/// Live counts for a progress display: the pipeline writes them, anyone may read them.
struct Progress {
  std::atomic<std::int64_t> episodes_done{0};     // of the evaluation, resumed ones included
  std::atomic<std::int64_t> episodes_total{0};    // its filtered targets; 0 while sampling
  std::atomic<std::int64_t> episodes_resumed{0};  // of episodes_done, found in the store
};

struct EvaluationOptions {
  std::uint64_t seed{0};
  /// Workers: sampling runs on this many threads, episodes in this many processes forked
  /// once the model is built (1: inline, in this process).
  int threads{1};
  /// Epsilon from the simulated contacts: <= 3 points per jaw patch with 6-edge cones.
  metrics::WrenchParams wrench{6};
  std::string cache_dir;  // convex decompositions and bin fills; "" for none
  /// A bin task's target: its place in the pile's pick order, 0 the top part (< BinTargets).
  int bin_part{0};
  /// Once it reads true, no further episode starts (those running finish and are kept).
  const std::atomic<bool>* stop{nullptr};
  Progress* progress{nullptr};
};

/// How the targets' approaches were planned, over every filtered target.
struct ApproachSummary {
  std::int64_t straight{0};
  std::int64_t planned{0};
  std::int64_t unreachable{0};
  double median_seconds{0};  // planning time per target
  double p90_seconds{0};
  double share{0};  // of the planning and simulation time of this call, summed over targets
};

/// One gripper on one task, sampled, simulated and scored (SPEC §2). A bin task is filled
/// with options.seed first, and options.bin_part is picked from it (PickFromBin).
struct Evaluation {
  GraspDatabases databases;
  std::vector<EpisodeRecord> episodes;  // one per filtered target, in target order
  /// The held targets (success or interference) left by the coverage filter: C's numerator.
  std::vector<GraspRecord> covered;
  /// False when stopped early: `episodes` then lacks some targets, and the metrics
  /// count those as failures; or the perturbed copies lack some.
  bool complete{true};
  std::int64_t resumed_episodes{0};  // found in the store, not simulated again
  ApproachSummary approach;
  metrics::GripperMetrics metrics;
  metrics::JawIndices jaw;                // the gripper's own: its jaws' stress and volume
  metrics::RobustnessIndices robustness;  // over the successes' perturbed copies
  std::optional<double> quality;          // Q, by the task's `quality:` weights
  std::int64_t simulated_steps{0};        // of the episodes simulated in this call
  std::string object_geometry;            // how the part's collision geometry was built
  std::string map_geometry;               // how the scanned map became boxes; "" for none
  std::string settling;                   // how far the part and its neighbours settled
  std::optional<BinPick> bin;             // a bin task's fill (options.seed) and target
  std::map<std::string, double> seconds;  // wall time per stage
};

/// Runs every stage; each is written to `store` (when not null) as soon as it is done, and
/// each episode is committed as it ends. A run that already holds stages and episodes
/// (an interrupted one) is resumed: its episodes are kept, not simulated again. Episodes
/// run in options.threads worker processes, each with its own Bullet workspace, and come
/// back to this process's one store writer; an episode depends only on its grasp and the
/// scene, so the result does not depend on the worker count or on where a run was
/// interrupted. Once every target has its episode, the successes' perturbed copies
/// (task.robustness) run and are kept the same way. Store failures throw std::runtime_error; a
/// store written with other settings throws InputError naming it.
Evaluation Evaluate(const TaskSpec& task, const GripperDesign& gripper,
                    const EvaluationOptions& options, store::Store* store, std::int64_t run);

/// One stored episode simulated again, with the bodies' poses along it.
struct Replay {
  EpisodeRecord stored;
  EpisodeRecord replayed;        // epsilon, note and approach included, as Evaluate records it
  bool matches{false};           // the same outcome and failure reason
  EpisodeTrajectory trajectory;  // empty for a target without an approach
};

/// Simulates again the episodes of `grasp_ids` in `run` of `store`, its targets sampled again
/// (options.threads threads). `task` is the task as the run simulated it (its sampling.n; for
/// a bin, PickFromBin's of the run's fill and part) and options.seed the run's. An episode depends
/// only on its grasp and the scene, so each should reproduce the stored verdict; `matches` says
/// whether it did. Throws InputError naming the store when the run holds no episode of one of them.
std::vector<Replay> ReplayEpisodes(const TaskSpec& task, const GripperDesign& gripper,
                                   const EvaluationOptions& options, const store::Store& store,
                                   std::int64_t run, const std::vector<std::int64_t>& grasp_ids);

}  // namespace ge::pipeline
