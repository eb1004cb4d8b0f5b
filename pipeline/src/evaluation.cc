#include "ge/pipeline/evaluation.h"

#include "ge/core/parallel.h"
#include "ge/store/store.h"
#include "stopwatch.h"

namespace ge::pipeline {

Evaluation Evaluate(const TaskSpec& task, const GripperDesign& gripper,
                    const EvaluationOptions& options, store::Store* store, std::int64_t run) {
  Evaluation e;
  e.databases = BuildGraspDatabases(task, gripper, options.seed, options.threads, store, run);
  e.seconds = e.databases.seconds;

  const internal::Stopwatch clock;
  const sim::SimModel model(task, gripper, task.simulation, task.sampling.clearance,
                            options.cache_dir);
  e.object_geometry = model.ObjectGeometryReport();
  const std::vector<GraspRecord>& targets = e.databases.filtered_targets;
  e.episodes.resize(targets.size());
  std::vector<std::int64_t> steps(targets.size());
  std::vector<std::unique_ptr<sim::SimWorkspace>> workspaces(std::max(1, options.threads));
  const Eigen::Vector3d& com = task.object.mass_properties.com;
  ParallelFor(0, static_cast<std::int64_t>(targets.size()), options.threads,
              [&](int worker, std::int64_t i) {
                if (!workspaces[worker]) {
                  workspaces[worker] = std::make_unique<sim::SimWorkspace>(model);
                }
                sim::EpisodeOutcome out = workspaces[worker]->Run(targets[i]);
                EpisodeRecord& rec = out.record;
                if (rec.outcome == Outcome::kSuccess || rec.outcome == Outcome::kInterference) {
                  rec.epsilon = metrics::FerrariCannyEpsilon(
                      out.contacts, com, task.object.torque_radius, options.wrench);
                  if (rec.epsilon < task.thresholds.w_min) {
                    rec.outcome = Outcome::kFailure;
                    rec.reason = FailureReason::kLowWrench;
                  }
                }
                steps[i] = out.steps;
                e.episodes[i] = rec;
              });
  for (std::int64_t s : steps) e.simulated_steps += s;
  e.seconds["episodes"] = clock.Seconds();
  if (store) store->WriteEpisodes(run, e.episodes, e.seconds["episodes"]);
  e.metrics = metrics::ComputeGripperMetrics(
      e.episodes, static_cast<std::int64_t>(targets.size()),
      static_cast<std::int64_t>(e.databases.filtered_samples.size()));
  return e;
}

}  // namespace ge::pipeline
