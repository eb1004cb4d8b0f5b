#include "ge/pipeline/evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_map>

#include "episode_writer.h"
#include "ge/core/error.h"
#include "ge/core/process_pool.h"
#include "ge/core/random.h"
#include "ge/grasp/se3_filter.h"
#include "ge/metrics/combined_quality.h"
#include "ge/pipeline/run_json.h"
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
      ThrowInputError({store.path()}, "run " + std::to_string(run) +
                                          " of the store has an episode for grasp " +
                                          std::to_string(e.grasp_id) +
                                          ", which is not a filtered target now: the store was "
                                          "written with other settings or by another build");
    }
    episodes[it->second] = e;
  }
  return episodes;
}

// The q-quantile (0..1) of `values` by the nearest rank; 0 for none.
double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  const std::size_t k =
      std::max<std::size_t>(
          1, static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())))) -
      1;
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

bool Reachable(planning::PlanStatus s) {
  return s == planning::PlanStatus::kStraight || s == planning::PlanStatus::kPlanned;
}

// What one target cost: its plan (empty when never planned, as after a stop) and the time
// and steps of planning and simulating it.
struct TargetCost {
  std::optional<planning::PlanStatus> plan;
  double plan_seconds{0};
  double sim_seconds{0};
  std::int64_t steps{0};
};

// A worker's result as bytes: its fixed-size `head`, then its episode's.
template <typename Head>
std::string EncodeResult(const Head& head, const EpisodeRecord& episode) {
  static_assert(std::is_trivially_copyable_v<Head>);
  return std::string(reinterpret_cast<const char*>(&head), sizeof head) + EncodeEpisode(episode);
}
template <typename Head>
Head DecodeHead(std::string_view bytes, EpisodeRecord* episode) {
  Head head;
  std::memcpy(&head, bytes.data(), sizeof head);
  *episode = DecodeEpisode(bytes.substr(sizeof head));
  return head;
}

// The task's approach planner; none when every target goes straight along its axis.
std::optional<planning::ApproachPlanner> MakePlanner(const TaskSpec& task,
                                                     const GripperDesign& gripper) {
  if (!task.planning.enabled) return std::nullopt;
  return std::optional<planning::ApproachPlanner>(std::in_place, task, gripper, task.planning);
}

// What a worker sends back for one target: its cost, and its episode unless resumed.
struct TargetResult {
  struct Head {
    TargetCost cost;
    bool simulated{false};
  } head;
  EpisodeRecord episode;

  std::string Encode() const { return EncodeResult(head, episode); }
  static TargetResult Decode(std::string_view bytes) {
    TargetResult r;
    r.head = DecodeHead<Head>(bytes, &r.episode);
    return r;
  }
};

// The constant part of simulating the targets of one evaluation.
struct EpisodeRunner {
  const TaskSpec& task;
  const EvaluationOptions& options;
  const sim::SimModel& model;
  const planning::ApproachPlanner* planner;  // null: every target straight along its axis

  planning::PlanResult Plan(const GraspRecord& target) const {
    if (!planner) return {planning::PlanStatus::kStraight, "", {}, 0};
    return planner->Plan(target, options.seed);
  }

  sim::EpisodeVerdict Judge(const sim::EpisodeFigures& figures) const {
    return sim::Verdict(figures, task.thresholds, task.simulation.slip_limit);
  }

  // A target without an approach: a failure, never simulated.
  EpisodeRecord Unreachable(const GraspRecord& target) const {
    sim::EpisodeFigures figures;
    figures.unreachable = true;
    const sim::EpisodeVerdict verdict = Judge(figures);
    return {target.id, verdict.outcome, verdict.reason};
  }

  // The episode of a reachable target, its verdict completed with epsilon.
  // With `trajectory`, the bodies' poses go there too.
  EpisodeRecord Simulate(const GraspRecord& target, const planning::PlanResult& plan,
                         std::unique_ptr<sim::SimWorkspace>* workspace, TargetCost* cost,
                         EpisodeTrajectory* trajectory = nullptr) const {
    if (!*workspace) *workspace = std::make_unique<sim::SimWorkspace>(model);
    const internal::Stopwatch clock;
    sim::EpisodeOutcome out = (*workspace)->Run(target, plan.path, trajectory);
    cost->sim_seconds = clock.Seconds();
    cost->steps = out.steps;
    EpisodeRecord& rec = out.record;
    rec.note = std::move(out.note);
    if (plan.status == planning::PlanStatus::kPlanned) {
      for (const Eigen::Isometry3d& X_WG : plan.path) rec.approach.push_back(PoseRecord::Of(X_WG));
    }
    if (rec.outcome == Outcome::kSuccess || rec.outcome == Outcome::kInterference) {
      rec.epsilon = metrics::FerrariCannyEpsilon(out.contacts, task.object.mass_properties.com,
                                                 task.object.torque_radius, options.wrench);
      out.figures.epsilon = rec.epsilon;
      const sim::EpisodeVerdict verdict = Judge(out.figures);
      rec.outcome = verdict.outcome;
      rec.reason = verdict.reason;
    }
    return rec;
  }
};

// Plans every target, resumed ones too (it is cheap and deterministic, and the counts then
// cover the whole evaluation), and simulates the others into `episodes`, each committed as it
// ends. The episodes run in worker processes, each with its own workspace; the results come
// back here, into the one writer. Returns each target's cost.
std::vector<TargetCost> RunTargets(const EpisodeRunner& runner,
                                   const std::vector<GraspRecord>& targets,
                                   const EvaluationOptions& options, store::Store* store,
                                   std::int64_t run,
                                   std::vector<std::optional<EpisodeRecord>>* episodes) {
  std::vector<TargetCost> costs(targets.size());
  internal::EpisodeWriter<EpisodeRecord> writer(
      store ? [store,
               run](const std::vector<EpisodeRecord>& batch) { store->AppendEpisodes(run, batch); }
            : internal::EpisodeWriter<EpisodeRecord>::Commit());
  std::unique_ptr<sim::SimWorkspace> workspace;
  const std::function<TargetResult(std::int64_t)> compute = [&](std::int64_t i) {
    TargetResult r;
    const planning::PlanResult plan = runner.Plan(targets[i]);
    r.head.cost.plan = plan.status;
    r.head.cost.plan_seconds = plan.seconds;
    if ((*episodes)[i]) return r;
    r.head.simulated = true;
    r.episode = Reachable(plan.status) ? runner.Simulate(targets[i], plan, &workspace, &r.head.cost)
                                       : runner.Unreachable(targets[i]);
    return r;
  };
  const std::function<void(std::int64_t, const TargetResult&)> consume =
      [&](std::int64_t i, const TargetResult& r) {
        costs[i] = r.head.cost;
        if (!r.head.simulated) return;
        (*episodes)[i] = r.episode;
        writer.Add(r.episode);
        if (options.progress) ++options.progress->episodes_done;
      };
  ForkedFor(0, static_cast<std::int64_t>(targets.size()), options.threads, compute, consume,
            [&] { return (options.stop && *options.stop) || writer.failed(); });
  writer.Finish();
  return costs;
}

// The pose error of perturbed copy `copy`, in the gripper frame: Gaussian on each axis and on
// each axis-angle component, from the seed and the copy number alone.
Eigen::Isometry3d Perturbation(std::uint64_t seed, std::int64_t copy, const RobustnessParams& p) {
  // Its own seed, so that no copy shares a stream with a sampler draw.
  Rng rng(seed ^ 0x726f627573746e65ULL, static_cast<std::uint64_t>(copy));
  Eigen::Vector3d t, w;
  for (int i = 0; i < 3; ++i) t[i] = p.position_sigma * rng.Gaussian();
  for (int i = 0; i < 3; ++i) w[i] = p.angle_sigma * rng.Gaussian();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (w.norm() > 0) X.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  X.translation() = t;
  return X;
}

// A copy's result from a worker.
struct CopyResult {
  std::int64_t steps{0};
  EpisodeRecord episode;

  std::string Encode() const { return EncodeResult(steps, episode); }
  static CopyResult Decode(std::string_view bytes) {
    CopyResult r;
    r.steps = DecodeHead<std::int64_t>(bytes, &r.episode);
    return r;
  }
};

// Simulates the perturbed copies of the successes (`bases`, in target order) that `copies`
// lacks, each committed as it ends: copy k moves the grasp of bases[k mod size] by its
// Perturbation, and its whole approach with it. Returns the steps simulated.
std::int64_t RunCopies(const EpisodeRunner& runner, const std::vector<GraspRecord>& bases,
                       const EvaluationOptions& options, store::Store* store, std::int64_t run,
                       std::vector<std::optional<EpisodeRecord>>* copies) {
  const RobustnessParams& noise = runner.task.robustness;
  std::int64_t steps = 0;
  internal::EpisodeWriter<store::PerturbedEpisode> writer(
      store ? [store, run](const std::vector<store::PerturbedEpisode>&
                               batch) { store->AppendPerturbed(run, batch); }
            : internal::EpisodeWriter<store::PerturbedEpisode>::Commit());
  std::vector<std::int64_t> missing;
  for (std::size_t k = 0; k < copies->size(); ++k) {
    if (!(*copies)[k]) missing.push_back(static_cast<std::int64_t>(k));
  }
  std::unique_ptr<sim::SimWorkspace> workspace;
  const std::function<CopyResult(std::int64_t)> compute = [&](std::int64_t i) {
    const std::int64_t k = missing[static_cast<std::size_t>(i)];
    CopyResult r;
    const GraspRecord& base = bases[static_cast<std::size_t>(k) % bases.size()];
    const Eigen::Isometry3d error = Perturbation(options.seed, k, noise);
    planning::PlanResult plan = runner.Plan(base);
    for (Eigen::Isometry3d& X_WG : plan.path) X_WG = X_WG * error;
    GraspRecord moved = base;
    moved.X_OG = base.X_OG * error;
    TargetCost cost;
    // The base was reached once; its plan is the same again (it depends on the seed only).
    r.episode = Reachable(plan.status) ? runner.Simulate(moved, plan, &workspace, &cost)
                                       : runner.Unreachable(moved);
    r.steps = cost.steps;
    return r;
  };
  const std::function<void(std::int64_t, const CopyResult&)> consume = [&](std::int64_t i,
                                                                           const CopyResult& r) {
    const std::int64_t k = missing[static_cast<std::size_t>(i)];
    steps += r.steps;
    (*copies)[static_cast<std::size_t>(k)] = r.episode;
    writer.Add({k, r.episode});
    if (options.progress) ++options.progress->episodes_done;
  };
  ForkedFor(0, static_cast<std::int64_t>(missing.size()), options.threads, compute, consume,
            [&] { return (options.stop && *options.stop) || writer.failed(); });
  writer.Finish();
  return steps;
}

// The run's stored copies at their numbers, checked against the successes they perturb.
std::vector<std::optional<EpisodeRecord>> StoredCopies(const store::Store& store, std::int64_t run,
                                                       std::int64_t n,
                                                       const std::vector<GraspRecord>& bases) {
  std::vector<std::optional<EpisodeRecord>> copies(static_cast<std::size_t>(n));
  for (const store::PerturbedEpisode& c : store.ReadPerturbed(run)) {
    const bool fits = c.copy < n && c.episode.grasp_id ==
                                        bases[static_cast<std::size_t>(c.copy) % bases.size()].id;
    if (!fits) {
      ThrowInputError({store.path()}, "run " + std::to_string(run) +
                                          " of the store has perturbed copy " +
                                          std::to_string(c.copy) + " of grasp " +
                                          std::to_string(c.episode.grasp_id) +
                                          ", which this evaluation does not make: the store "
                                          "was written with other settings or by another build");
    }
    copies[static_cast<std::size_t>(c.copy)] = c.episode;
  }
  return copies;
}

// The held targets (success or interference) left by the coverage filter: C's numerator.
std::vector<GraspRecord> Covered(const std::vector<GraspRecord>& targets,
                                 const std::vector<std::optional<EpisodeRecord>>& episodes,
                                 const FilterParams& coverage) {
  std::vector<GraspRecord> held;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const bool success_or_interference =
        episodes[i] && (episodes[i]->outcome == Outcome::kSuccess ||
                        episodes[i]->outcome == Outcome::kInterference);
    if (success_or_interference) held.push_back(targets[i]);
  }
  return grasp::FilterSe3(held, coverage);
}

ApproachSummary SummarizeApproaches(const std::vector<TargetCost>& costs) {
  ApproachSummary a;
  std::vector<double> planned_seconds;
  double plan_total = 0, sim_total = 0;
  for (const TargetCost& cost : costs) {
    if (!cost.plan) continue;
    const planning::PlanStatus status = *cost.plan;
    ++(status == planning::PlanStatus::kStraight ? a.straight
       : Reachable(status)                       ? a.planned
                                                 : a.unreachable);
    planned_seconds.push_back(cost.plan_seconds);
    plan_total += cost.plan_seconds;
    sim_total += cost.sim_seconds;
  }
  a.median_seconds = Quantile(planned_seconds, 0.5);
  a.p90_seconds = Quantile(planned_seconds, 0.9);
  a.share = plan_total + sim_total > 0 ? plan_total / (plan_total + sim_total) : 0;
  return a;
}

// The successes' perturbed copies, resumed from the store where it holds them, and the
// robustness and alignment indices over them. Returns the steps simulated; *complete is
// false when a stop left some copy undone.
std::int64_t PerturbSuccesses(const EpisodeRunner& runner, const std::vector<GraspRecord>& targets,
                              const std::vector<std::optional<EpisodeRecord>>& episodes,
                              const EvaluationOptions& options, store::Store* store,
                              std::int64_t run, Evaluation* e) {
  std::vector<GraspRecord> bases;
  std::vector<EpisodeRecord> base_episodes;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    if (episodes[i]->outcome != Outcome::kSuccess) continue;
    bases.push_back(targets[i]);
    base_episodes.push_back(*episodes[i]);
  }
  const std::int64_t n = bases.empty() ? 0 : runner.task.robustness.n;
  std::vector<std::optional<EpisodeRecord>> copies =
      store ? StoredCopies(*store, run, n, bases)
            : std::vector<std::optional<EpisodeRecord>>(static_cast<std::size_t>(n));
  if (options.progress) options.progress->episodes_total += n;
  for (const auto& copy : copies) {
    if (copy && options.progress) ++options.progress->episodes_done;
  }
  const std::int64_t steps = n > 0 ? RunCopies(runner, bases, options, store, run, &copies) : 0;
  std::vector<EpisodeRecord> done, done_bases;
  for (std::size_t k = 0; k < copies.size(); ++k) {
    if (!copies[k]) {
      e->complete = false;
      continue;
    }
    done.push_back(*copies[k]);
    done_bases.push_back(base_episodes[k % base_episodes.size()]);
  }
  e->robustness = metrics::ComputeRobustness(done_bases, done, runner.task.robustness);
  return steps;
}

}  // namespace

std::vector<Replay> ReplayEpisodes(const TaskSpec& task, const GripperDesign& gripper,
                                   const EvaluationOptions& options, const store::Store& store,
                                   std::int64_t run, const std::vector<std::int64_t>& grasp_ids) {
  // The targets as the run made them: the stored ones are rounded (a quaternion for the
  // rotation), and an episode near a verdict's threshold tells the difference.
  std::map<std::int64_t, GraspRecord> targets;
  for (GraspRecord& g :
       BuildGraspDatabases(task, gripper, options.seed, options.threads, nullptr, 0)
           .filtered_targets) {
    targets[g.id] = std::move(g);
  }
  if (targets.size() != store.ReadGrasps(run, "filtered_targets").size()) {
    ThrowInputError({store.path()}, "run " + std::to_string(run) +
                                        " has other targets than its task and gripper make now: "
                                        "it was written with other settings or files");
  }
  std::map<std::int64_t, EpisodeRecord> stored;
  for (const EpisodeRecord& e : store.ReadEpisodes(run)) stored[e.grasp_id] = e;
  const sim::SimModel model(task, gripper, options.cache_dir);
  const std::optional<planning::ApproachPlanner> planner = MakePlanner(task, gripper);
  const EpisodeRunner runner{task, options, model, planner ? &*planner : nullptr};
  std::unique_ptr<sim::SimWorkspace> workspace;
  std::vector<Replay> replays;
  for (const std::int64_t id : grasp_ids) {
    const auto target = targets.find(id);
    const auto episode = stored.find(id);
    if (target == targets.end() || episode == stored.end()) {
      ThrowInputError({store.path()}, "run " + std::to_string(run) + " holds no episode of grasp " +
                                          std::to_string(id));
    }
    Replay r;
    r.stored = episode->second;
    const planning::PlanResult plan = runner.Plan(target->second);
    TargetCost cost;
    r.replayed = Reachable(plan.status)
                     ? runner.Simulate(target->second, plan, &workspace, &cost, &r.trajectory)
                     : runner.Unreachable(target->second);
    r.matches = r.replayed.outcome == r.stored.outcome && r.replayed.reason == r.stored.reason;
    replays.push_back(std::move(r));
  }
  return replays;
}

Evaluation Evaluate(const TaskSpec& given, const GripperDesign& gripper,
                    const EvaluationOptions& options, store::Store* store, std::int64_t run) {
  Evaluation e;
  e.jaw = metrics::JawIndicesOf(gripper);
  std::optional<TaskSpec> picked;
  if (given.bin) {
    e.bin.emplace();
    picked = PickFromBin(given, options.seed, options.bin_part, options.cache_dir, &*e.bin);
    // A part the approach cannot see is no target: its run holds no grasps.
    if (!e.bin->seen) {
      e.metrics = metrics::ComputeGripperMetrics({}, 0, 0, 0);
      e.quality = metrics::Quality(IndicesOf(e), given.quality);
      return e;
    }
  }
  const TaskSpec& task = picked ? *picked : given;
  e.databases = BuildGraspDatabases(task, gripper, options.seed, options.threads, store, run);
  e.seconds = e.databases.seconds;

  const internal::Stopwatch clock;
  const sim::SimModel model(task, gripper, options.cache_dir);
  e.object_geometry = model.ObjectGeometryReport();
  e.map_geometry = model.MapGeometryReport();
  e.settling = model.SettlingReport();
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

  const std::optional<planning::ApproachPlanner> planner = MakePlanner(task, gripper);
  const EpisodeRunner runner{task, options, model, planner ? &*planner : nullptr};
  const std::vector<TargetCost> costs = RunTargets(runner, targets, options, store, run, &episodes);
  for (const TargetCost& cost : costs) e.simulated_steps += cost.steps;
  e.approach = SummarizeApproaches(costs);
  for (const auto& episode : episodes) {
    if (episode) {
      e.episodes.push_back(*episode);
    } else {
      e.complete = false;
    }
  }
  e.covered = Covered(targets, episodes, task.coverage_filter);
  e.seconds["episodes"] = clock.Seconds();
  // A run interrupted just after closing its episodes has these stages already.
  if (store && e.complete) {
    const std::vector<store::StageInfo> stages = store->Stages(run);
    if (!store::FindStage(stages, store::kCoveredDatabase)) {
      store->WriteGraspStage(run, store::kCoveredDatabase, e.covered, 0);
    }
    if (!store::FindStage(stages, store::kEpisodesStage)) {
      store->FinishEpisodes(run, e.seconds["episodes"]);
    }
  }
  e.metrics = metrics::ComputeGripperMetrics(
      e.episodes, n, static_cast<std::int64_t>(e.databases.filtered_samples.size()),
      static_cast<std::int64_t>(e.covered.size()));
  if (e.complete) {
    const internal::Stopwatch perturbing;
    e.simulated_steps += PerturbSuccesses(runner, targets, episodes, options, store, run, &e);
    e.seconds["robustness"] = perturbing.Seconds();
  }
  e.quality = metrics::Quality(IndicesOf(e), task.quality);
  return e;
}

}  // namespace ge::pipeline
