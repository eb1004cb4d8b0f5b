#include "ge/pipeline/run_json.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

namespace ge::pipeline {
namespace {

// "0.1 s": a duration as the reports name it.
std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%g s", s);
  return text;
}

nlohmann::ordered_json FilterJson(const FilterParams& f) {
  return {{"distance_m", f.distance}, {"angle_deg", f.angle * 180 / M_PI}, {"shape", f.shape}};
}

}  // namespace

std::string Hex64(std::uint64_t value) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

nlohmann::ordered_json MapJson(const TaskSpec& task) {
  const OccupancyMap& map = task.environment.map;
  if (map.empty()) return nullptr;
  nlohmann::ordered_json json = {{"source", map.source},
                                 {"resolution_m", map.resolution},
                                 {"occupied_voxels", map.VoxelCount()},
                                 {"cells", map.cells.size()}};
  if (!task.located.empty()) json["located"] = LocatedJson(task.located);
  return json;
}

nlohmann::ordered_json LocatedJson(const std::vector<LocatedPart>& located) {
  nlohmann::ordered_json parts = nlohmann::ordered_json::array();
  for (const LocatedPart& p : located) {
    const Eigen::Vector3d t = p.X_WO.translation();
    const Eigen::Quaterniond q(p.X_WO.linear());
    const Eigen::Vector3d x = p.X_WO.linear().col(0);
    nlohmann::ordered_json part = {{"shape", p.shape},
                                   {"position_m", {t.x(), t.y(), t.z()}},
                                   {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                                   {"yaw_deg", std::atan2(x.y(), x.x()) * 180 / M_PI}};
    if (p.shape == "box") part["size_m"] = {p.size.x(), p.size.y(), p.size.z()};
    part["points"] = p.points;
    part["rms_m"] = p.rms;
    if (p.shape != "box") part["fitness"] = p.fitness;
    parts.push_back(std::move(part));
  }
  return parts;
}

nlohmann::ordered_json GraspSettingsJson(const TaskSpec& task) {
  const SamplerParams& s = task.sampling;
  return {{"sampling",
           {{"n", s.n},
            {"count", s.count},
            {"normal_tolerance_deg", s.normal_tolerance * 180 / M_PI},
            {"clearance_m", s.clearance},
            {"max_draws_per_sample", s.max_draws_per_sample}}},
          {"target_check",
           "the open gripper against the part and every fixed obstacle (planes, boxes, fixed "
           "meshes, the scanned map); movable neighbours are left to the planner and the "
           "interference measure"},
          {"filter", FilterJson(task.filter)},
          {"coverage_filter", FilterJson(task.coverage_filter)}};
}

nlohmann::ordered_json CountsJson(const GraspDatabases& db) {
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
          {"lift_speed_m_s", p.lift_speed},
          {"lift_acceleration_m_s2", p.lift_acceleration},
          {"hold_time_s", p.hold_time},
          {"shake", p.shake},
          {"max_time_s", p.max_time},
          {"slip_limit_m", p.slip_limit},
          {"friction_model", "geometric mean of the jaw's and the part's coefficients"},
          {"contact_threshold_m", p.contact_threshold},
          {"rolling_friction_m", p.rolling_friction},
          {"sleep", p.sleep},
          {"jaws", "held by their guides: they slide, never turn"},
          {"convergence_check",
           "the 1/240 s step was checked against 1/480 s on the table scene (N = 500, grippers "
           "a and c, 163 and 191 simulated targets): 161 of 163 and 188 of 191 verdicts the "
           "same, successes 161/161 and 189/190"},
          {"wrench_model",
           "Ferrari-Canny epsilon (L1), up to 4 spread contact points per jaw patch (over the "
           "hold's last " +
               Seconds(p.patch_time) + "), " + std::to_string(w.cone_edges) +
               "-edge friction cones, torques scaled by 1/r (r: largest com-to-surface "
               "distance)"}};
}

nlohmann::ordered_json ScoringSettingsJson(const TaskSpec& task) {
  const RobustnessParams& r = task.robustness;
  const QualityParams& q = task.quality;
  return {{"robustness",
           {{"n", r.n},
            {"position_sigma_m", r.position_sigma},
            {"angle_sigma_deg", r.angle_sigma * 180 / M_PI}}},
          {"quality",
           {{"combine", q.combine},
            {"weights",
             {{"success", q.success},
              {"coverage", q.coverage},
              {"wrench", q.wrench},
              {"wrench_top20", q.wrench_top20},
              {"robustness", q.robustness},
              {"alignment", q.alignment},
              {"stress", q.stress},
              {"volume", q.volume}}},
            {"wrench_full", q.wrench_full}}}};
}

nlohmann::ordered_json ApproachJson(const ApproachSummary& a) {
  return {{"straight", a.straight},
          {"planned", a.planned},
          {"unreachable", a.unreachable},
          {"planning_time_per_target_s", {{"median", a.median_seconds}, {"p90", a.p90_seconds}}},
          {"planning_share_of_time", a.share}};
}

nlohmann::ordered_json JawJson(const metrics::JawIndices& jaw) {
  return {{"stress_mpa", jaw.stress.max / 1e6},
          {"stress_at_mm", jaw.stress.at * 1e3},
          {"stress_index", jaw.stress_index},
          {"volume_cm3", jaw.volume * 1e6},
          {"volume_index", jaw.volume_index}};
}

nlohmann::ordered_json IndicesJson(const metrics::QualityIndices& x,
                                   const std::optional<double>& quality) {
  const auto or_null = [](const std::optional<double>& v) {
    return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json();
  };
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const metrics::QualityIndexField& f : metrics::kQualityIndexFields) {
    j[f.name] = or_null(x.*f.member);
  }
  j["Q"] = or_null(quality);
  return j;
}

std::pair<metrics::QualityIndices, std::optional<double>> IndicesFromJson(
    const nlohmann::ordered_json& indices) {
  const auto number = [&](const char* key) {
    const nlohmann::ordered_json& v = indices.at(key);
    return v.is_number() ? std::optional<double>(v.get<double>()) : std::nullopt;
  };
  metrics::QualityIndices x;
  for (const metrics::QualityIndexField& f : metrics::kQualityIndexFields) {
    x.*f.member = number(f.name);
  }
  return {x, number("Q")};
}

metrics::QualityIndices IndicesOf(const Evaluation& e) {
  const metrics::GripperMetrics& m = e.metrics;
  return {m.success_ratio,
          m.coverage,
          m.wrench,
          m.wrench_top20,
          e.robustness.robustness,
          e.robustness.alignment,
          e.jaw.stress_index,
          e.jaw.volume_index};
}

nlohmann::ordered_json RunSummaryJson(const Evaluation& e) {
  nlohmann::ordered_json counts = CountsJson(e.databases);
  counts["sampler_exhausted"] = e.databases.sampler_exhausted;
  counts["straight"] = e.approach.straight;
  counts["planned"] = e.approach.planned;
  nlohmann::ordered_json summary = {{"counts", counts},
                                    {"jaw", JawJson(e.jaw)},
                                    {"approach", ApproachJson(e.approach)},
                                    {"collision_geometry", e.object_geometry},
                                    {"map_geometry", e.map_geometry},
                                    {"settling", e.settling},
                                    {"resumed_episodes", e.resumed_episodes},
                                    {"simulated_steps", e.simulated_steps},
                                    {"timings_s", e.seconds}};
  if (e.bin) summary["bin"] = BinPickJson(*e.bin);
  const metrics::RobustnessIndices& r = e.robustness;
  summary["perturbed"] = {{"copies", r.copies}, {"success", r.success}, {"unstable", r.unstable}};
  summary["indices"] = IndicesJson(IndicesOf(e), e.quality);
  return summary;
}

}  // namespace ge::pipeline
