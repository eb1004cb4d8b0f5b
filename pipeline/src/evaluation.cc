#include "ge/pipeline/evaluation.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <unordered_map>

#include "episode_writer.h"
#include "ge/core/parallel.h"
#include "ge/planning/approach_planner.h"
#include "ge/sim/grasp_sim.h"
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

// The q-quantile (0..1) of `values` by the nearest rank; 0 for none.
double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  const std::size_t k =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(q * values.size()))) - 1;
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

bool Reachable(planning::PlanStatus s) {
  return s == planning::PlanStatus::kStraight || s == planning::PlanStatus::kPlanned;
}

}  // namespace

Evaluation Evaluate(const TaskSpec& task, const GripperDesign& gripper,
                    const EvaluationOptions& options, store::Store* store, std::int64_t run) {
  Evaluation e;
  e.databases = BuildGraspDatabases(task, gripper, options.seed, options.threads, store, run);
  e.seconds = e.databases.seconds;

  const internal::Stopwatch clock;
  const sim::SimModel model(task, gripper, options.cache_dir);
  e.object_geometry = model.ObjectGeometryReport();
  e.map_geometry = model.MapGeometryReport();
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

  // With task.planning disabled, every target goes straight along its own axis.
  const std::optional<planning::ApproachPlanner> planner =
      task.planning.enabled
          ? std::optional<planning::ApproachPlanner>(std::in_place, task, gripper, task.planning)
          : std::nullopt;
  // Every target is planned, resumed ones too (it is cheap and deterministic), so that the
  // counts cover the whole evaluation.
  std::vector<std::optional<planning::PlanStatus>> plans(n);
  std::vector<double> plan_seconds(n), sim_seconds(n);

  internal::EpisodeWriter writer(store, run);
  std::vector<std::int64_t> steps(n);
  std::vector<std::unique_ptr<sim::SimWorkspace>> workspaces(std::max(1, options.threads));
  const Eigen::Vector3d& com = task.object.mass_properties.com;
  auto record = [&](std::int64_t i, const EpisodeRecord& rec) {
    episodes[i] = rec;
    writer.Add(rec);
    if (options.progress) ++options.progress->episodes_done;
  };
  ParallelFor(0, n, options.threads, [&](int worker, std::int64_t i) {
    if ((options.stop && *options.stop) || writer.failed()) return;
    planning::PlanResult plan{planning::PlanStatus::kStraight, "", {}, 0};
    if (planner) plan = planner->Plan(targets[i], options.seed);
    plans[i] = plan.status;
    plan_seconds[i] = plan.seconds;
    if (episodes[i]) return;
    if (!Reachable(plan.status)) {
      sim::EpisodeFigures figures;
      figures.unreachable = true;
      const sim::EpisodeVerdict verdict =
          sim::Verdict(figures, task.thresholds, task.simulation.slip_limit);
      record(i, {targets[i].id, verdict.outcome, verdict.reason});
      return;
    }
    if (!workspaces[worker]) workspaces[worker] = std::make_unique<sim::SimWorkspace>(model);
    const internal::Stopwatch episode_clock;
    sim::EpisodeOutcome out = workspaces[worker]->Run(targets[i], plan.path);
    sim_seconds[i] = episode_clock.Seconds();
    EpisodeRecord& rec = out.record;
    if (rec.outcome == Outcome::kSuccess || rec.outcome == Outcome::kInterference) {
      rec.epsilon = metrics::FerrariCannyEpsilon(out.contacts, com, task.object.torque_radius,
                                                 options.wrench);
      out.figures.epsilon = rec.epsilon;
      const sim::EpisodeVerdict verdict =
          sim::Verdict(out.figures, task.thresholds, task.simulation.slip_limit);
      rec.outcome = verdict.outcome;
      rec.reason = verdict.reason;
    }
    steps[i] = out.steps;
    record(i, rec);
  });
  writer.Finish();

  for (std::int64_t s : steps) e.simulated_steps += s;
  std::vector<double> planned_seconds;
  double plan_total = 0, sim_total = 0;
  for (std::int64_t i = 0; i < n; ++i) {
    if (!plans[i]) continue;
    const planning::PlanStatus status = *plans[i];
    ++(status == planning::PlanStatus::kStraight ? e.approach.straight
       : Reachable(status)                       ? e.approach.planned
                                                 : e.approach.unreachable);
    planned_seconds.push_back(plan_seconds[i]);
    plan_total += plan_seconds[i];
    sim_total += sim_seconds[i];
  }
  e.approach.median_seconds = Quantile(planned_seconds, 0.5);
  e.approach.p90_seconds = Quantile(planned_seconds, 0.9);
  e.approach.share = plan_total + sim_total > 0 ? plan_total / (plan_total + sim_total) : 0;
  for (const auto& episode : episodes) {
    if (episode) {
      e.episodes.push_back(*episode);
    } else {
      e.complete = false;
    }
  }
  e.seconds["episodes"] = clock.Seconds();
  // A run interrupted just after closing its episodes has the stage already.
  if (store && e.complete && !store::FindStage(store->Stages(run), store::kEpisodesStage)) {
    store->FinishEpisodes(run, e.seconds["episodes"]);
  }
  e.metrics = metrics::ComputeGripperMetrics(
      e.episodes, n, static_cast<std::int64_t>(e.databases.filtered_samples.size()));
  return e;
}

}  // namespace ge::pipeline
