#include "run_options.h"

#include "ge/core/content_cache.h"
#include "ge/core/gripper_file.h"
#include "ge/core/parallel.h"
#include "ge/scene_capture/scene_capture.h"

namespace ge::app {

void RunOptions::AddTuning(CLI::App* cmd) {
  cmd->add_option("--seed", seed, "random seed (default: the task's)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--samples", samples, "samples wanted (default: the task's sampling.n)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{10'000'000}));
  cmd->add_option("--threads", threads, "worker threads (default: all)")
      ->check(CLI::PositiveNumber);
}

void RunOptions::AddInputs(CLI::App* cmd, bool required) {
  cmd->add_option("--task", task, "task file (YAML)")->required(required);
  cmd->add_option("--gripper", gripper, "gripper file (YAML)")->required(required);
  cmd->add_option("--out", out, "output folder")->required(required);
  AddTuning(cmd);
}

std::uint64_t RunOptions::Seed(const TaskSpec& t) const {
  return seed >= 0 ? static_cast<std::uint64_t>(seed) : t.seed;
}

int RunOptions::Threads() const { return threads > 0 ? threads : HardwareThreads(); }

TaskSpec RunOptions::LoadTask() const {
  TaskSpec t = LoadTaskFile(task);
  if (samples > 0) t.sampling.num_samples = samples;
  ResolveTaskMap(&t);
  return t;
}

void ResolveTaskMap(TaskSpec* task) { scene::ResolveMap(task, DefaultCacheDir()); }

nlohmann::ordered_json MapJson(const OccupancyMap& map) {
  if (map.empty()) return nullptr;
  return {{"source", map.source},
          {"resolution_m", map.resolution},
          {"occupied_voxels", map.VoxelCount()},
          {"cells", map.cells.size()}};
}

nlohmann::ordered_json SamplingSettingsJson(const RunOptions& options, const TaskSpec& task,
                                            std::uint64_t seed) {
  const Eigen::Vector3d& a = task.approach.direction;
  return {{"task", options.task.empty() ? task.source : options.task},
          {"gripper", options.gripper.empty() ? "built-in" : options.gripper},
          {"seed", seed},
          {"num_samples", task.sampling.num_samples},
          {"normal_tolerance_deg", task.sampling.normal_tolerance * 180 / M_PI},
          {"clearance_m", task.sampling.clearance},
          {"approach_direction", {a.x(), a.y(), a.z()}},
          {"cone_deg", task.approach.cone_angle * 180 / M_PI},
          {"filter_distance_m", task.filter.distance},
          {"filter_angle_deg", task.filter.angle * 180 / M_PI},
          {"map", MapJson(task.environment.map)}};
}

nlohmann::ordered_json ObjectJson(const ObjectModel& object) {
  const MeshReport& r = object.mesh_report;
  return {{"name", object.name},
          {"mesh", object.mesh_file.empty() ? "built-in" : object.mesh_file},
          {"triangles", object.mesh.triangles.size()},
          {"volume_m3", object.mass_properties.volume},
          {"mass_kg", object.mass},
          {"mesh_report",
           {{"input_triangles", r.input_triangles},
            {"degenerate_removed", r.degenerate_removed},
            {"boundary_edges", r.boundary_edges},
            {"holes_capped", r.holes_capped},
            {"flipped_inside_out", r.flipped_inside_out}}}};
}

nlohmann::ordered_json CountsJson(const pipeline::GraspDatabases& db) {
  const grasp::SamplerCounts& c = db.sampler;
  return {{"draws", c.draws},
          {"rejected_no_exit", c.no_exit},
          {"rejected_not_opposed", c.not_opposed},
          {"rejected_too_wide", c.too_wide},
          {"cone_rejected", c.outside_cone},
          {"samples", db.samples.size()},
          {"targets", db.targets.size()},
          {"filtered_samples", db.filtered_samples.size()},
          {"filtered_targets", db.filtered_targets.size()}};
}

nlohmann::ordered_json SimulationJson(const SimParams& p, const metrics::WrenchParams& w) {
  return {{"engine", "Bullet 3.24, single precision"},
          {"time_step_s", p.time_step},
          {"solver_iterations", p.solver_iterations},
          {"approach_distance_m", p.approach_distance},
          {"approach_speed_m_s", p.approach_speed},
          {"settle_time_s", p.settle_time},
          {"lift_height_m", p.lift_height},
          {"hold_time_s", p.hold_time},
          {"shake", p.shake},
          {"max_time_s", p.max_time},
          {"slip_limit_m", p.slip_limit},
          {"friction_model", "geometric mean of the jaw's and the part's coefficients"},
          {"contact_threshold_m", p.contact_threshold},
          {"jaws", "held by their guides: they slide, never turn"},
          {"convergence_check",
           "the 1/240 s step was checked against 1/480 s on the table scene (grippers a and "
           "c, 140 targets each): 130 and 133 of 140 verdicts the same, successes 99/100 and "
           "105/109"},
          {"wrench_model",
           "Ferrari-Canny epsilon (L1), up to 4 spread contact points per jaw patch (over the "
           "hold's last 0.1 s), " +
               std::to_string(w.cone_edges) +
               "-edge friction cones, torques scaled by 1/r (r: largest com-to-surface "
               "distance)"}};
}

nlohmann::ordered_json ApproachJson(const pipeline::ApproachSummary& a) {
  return {{"straight", a.straight},
          {"planned", a.planned},
          {"unreachable", a.unreachable},
          {"planning_time_per_target_s", {{"median", a.median_seconds}, {"p90", a.p90_seconds}}},
          {"planning_share_of_time", a.share}};
}

nlohmann::ordered_json RunSummaryJson(const pipeline::Evaluation& e) {
  nlohmann::ordered_json counts = CountsJson(e.databases);
  counts["sampler_exhausted"] = e.databases.sampler_exhausted;
  counts["straight"] = e.approach.straight;
  counts["planned"] = e.approach.planned;
  return {{"counts", counts},
          {"approach", ApproachJson(e.approach)},
          {"collision_geometry", e.object_geometry},
          {"map_geometry", e.map_geometry},
          {"resumed_episodes", e.resumed_episodes},
          {"simulated_steps", e.simulated_steps},
          {"timings_s", e.seconds}};
}

}  // namespace ge::app
