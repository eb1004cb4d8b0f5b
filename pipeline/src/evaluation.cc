#include "ge/pipeline/evaluation.h"

#include <optional>
#include <stdexcept>
#include <unordered_map>

#include "episode_writer.h"
#include "ge/core/parallel.h"
#include "ge/store/store.h"
#include "stopwatch.h"

namespace ge::pipeline {
namespace {

// The run's stored episodes, placed at their targets' indices.
std::vector<std::optional<EpisodeRecord>> StoredEpisodes(const store::Store& store,
                                                         std::int64_t run,
                                                         const std::vector<GraspRecord>& targets) {
  std::unordered_map<std::int64_t, std::size_t> index;
  for (std::size_t i = 0; i < targets.size(); ++i) index[targets[i].id] = i;
  std::vector<std::optional<EpisodeRecord>> episodes(targets.size());
  for (const EpisodeRecord& e : store.ReadEpisodes(run)) {
    const auto it = index.find(e.grasp_id);
    if (it == index.end()) {
      throw std::runtime_error("run " + std::to_string(run) + " of the store has an episode for " +
                               "grasp " + std::to_string(e.grasp_id) +
                               ", which is not a filtered target now: the store was written "
                               "with other settings or by another build");
    }
    episodes[it->second] = e;
  }
  return episodes;
}

}  // namespace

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
  const auto n = static_cast<std::int64_t>(targets.size());
  std::vector<std::optional<EpisodeRecord>> episodes =
      store ? StoredEpisodes(*store, run, targets) : std::vector<std::optional<EpisodeRecord>>(n);
  for (const auto& episode : episodes) e.resumed_episodes += episode.has_value();
  if (options.progress) {
    options.progress->episodes_done = e.resumed_episodes;
    options.progress->episodes_resumed = e.resumed_episodes;
    options.progress->episodes_total = n;
  }

  internal::EpisodeWriter writer(store, run);
  std::vector<std::int64_t> steps(n);
  std::vector<std::unique_ptr<sim::SimWorkspace>> workspaces(std::max(1, options.threads));
  const Eigen::Vector3d& com = task.object.mass_properties.com;
  ParallelFor(0, n, options.threads, [&](int worker, std::int64_t i) {
    if (episodes[i] || (options.stop && *options.stop) || writer.failed()) return;
    if (!workspaces[worker]) workspaces[worker] = std::make_unique<sim::SimWorkspace>(model);
    sim::EpisodeOutcome out = workspaces[worker]->Run(targets[i]);
    EpisodeRecord& rec = out.record;
    if (rec.outcome == Outcome::kSuccess || rec.outcome == Outcome::kInterference) {
      rec.epsilon = metrics::FerrariCannyEpsilon(out.contacts, com, task.object.torque_radius,
                                                 options.wrench);
      if (rec.epsilon < task.thresholds.w_min) {
        rec.outcome = Outcome::kFailure;
        rec.reason = FailureReason::kLowWrench;
      }
    }
    steps[i] = out.steps;
    episodes[i] = rec;
    writer.Add(rec);
    if (options.progress) ++options.progress->episodes_done;
  });
  writer.Finish();

  for (std::int64_t s : steps) e.simulated_steps += s;
  for (const auto& episode : episodes) {
    if (episode) {
      e.episodes.push_back(*episode);
    } else {
      e.complete = false;
    }
  }
  e.seconds["episodes"] = clock.Seconds();
  // A run interrupted just after closing its episodes has the stage already.
  const auto closed = [&] {
    for (const store::StageInfo& s : store->Stages(run)) {
      if (s.name == store::kEpisodesStage) return true;
    }
    return false;
  };
  if (store && e.complete && !closed()) store->FinishEpisodes(run, e.seconds["episodes"]);
  e.metrics = metrics::ComputeGripperMetrics(
      e.episodes, n, static_cast<std::int64_t>(e.databases.filtered_samples.size()));
  return e;
}

}  // namespace ge::pipeline
