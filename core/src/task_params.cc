// The task file's sections, field by field: the keys, the units and the checks that both
// the task loader and ValidateOrThrow() use.

#include <algorithm>
#include <cmath>
#include <utility>

#include "ge/core/approach_spec.h"
#include "ge/core/capture_settings.h"
#include "ge/core/filter_params.h"
#include "ge/core/locate_settings.h"
#include "ge/core/planning_params.h"
#include "ge/core/quality_params.h"
#include "ge/core/sampling_params.h"
#include "ge/core/sim_params.h"
#include "ge/core/thresholds.h"

namespace ge {

const ParamSpec<SamplerParams>& SamplerParams::Spec() {
  using P = SamplerParams;
  static const ParamSpec<P> spec{
      "sampling",
      {IntegerField(
           "n", &P::n, [](const P& p) { return p.n > 0 && p.n <= 10'000'000; },
           "be between 1 and 10000000"),
       ChoiceField("count", &P::count, {"targets", "samples"}),
       AngleField(
           "normal_tolerance", &P::normal_tolerance,
           [](const P& p) { return p.normal_tolerance >= 0 && p.normal_tolerance < M_PI / 2; },
           "be between 0 and 90 degrees"),
       LengthField(
           "clearance", &P::clearance, [](const P& p) { return p.clearance >= 0; },
           "be zero or more"),
       IntegerField(
           "max_draws_per_sample", &P::max_draws_per_sample,
           [](const P& p) { return p.max_draws_per_sample >= 1; }, "be at least 1")}};
  return spec;
}

namespace {

ParamSpec<FilterParams> FilterSpecNamed(const char* section) {
  using P = FilterParams;
  return {
      section,
      {LengthField(
           "distance", &P::distance, [](const P& p) { return p.distance >= 0; }, "be zero or more"),
       AngleField(
           "angle", &P::angle, [](const P& p) { return p.angle >= 0 && p.angle <= M_PI; },
           "be between 0 and 180 degrees"),
       ChoiceField("shape", &P::shape, {"ball", "box"})}};
}

}  // namespace

const ParamSpec<FilterParams>& FilterParams::Spec() {
  static const ParamSpec<FilterParams> spec = FilterSpecNamed("filter");
  return spec;
}

const ParamSpec<FilterParams>& FilterParams::CoverageSpec() {
  static const ParamSpec<FilterParams> spec = FilterSpecNamed("coverage_filter");
  return spec;
}

const ParamSpec<ApproachSpec>& ApproachSpec::Spec() {
  using P = ApproachSpec;
  static const ParamSpec<P> spec{
      "approach",
      {VectorField(
           "direction", &P::direction, [](const P& p) { return p.direction.norm() > 1e-9; },
           "be a non-zero vector"),
       AngleField(
           "cone", &P::cone_angle,
           [](const P& p) { return p.cone_angle >= 0 && p.cone_angle <= M_PI; },
           "be between 0 and 180 degrees")}};
  return spec;
}

const ParamSpec<Thresholds>& Thresholds::Spec() {
  using P = Thresholds;
  static const ParamSpec<P> spec{
      "thresholds",
      {NumberField(
           "w_min", &P::w_min, [](const P& p) { return p.w_min >= 0; }, "be zero or more"),
       NumberField(
           "i_max", &P::i_max, [](const P& p) { return p.i_max >= 0; }, "be zero or more"),
       NumberField(
           "translation_weight", &P::translation_weight,
           [](const P& p) { return p.translation_weight >= 0; }, "be zero or more"),
       NumberField(
           "rotation_weight", &P::rotation_weight,
           [](const P& p) { return p.rotation_weight >= 0; }, "be zero or more")}};
  return spec;
}

namespace {

constexpr char kPositive[] = "be positive";
constexpr char kZeroOrMore[] = "be zero or more";

// The simulation's fields for its step and phases (approach, close, settle, lift, hold), in
// the order of SimParams.
std::vector<ParamField<SimParams>> PhaseFields() {
  using P = SimParams;
  return {
      NumberField(
          "time_step", &P::time_step,
          [](const P& p) { return p.time_step > 0 && p.time_step <= 0.02; }, "be in (0, 0.02] s"),
      IntegerField(
          "solver_iterations", &P::solver_iterations,
          [](const P& p) { return p.solver_iterations >= 1; }, "be at least 1"),
      LengthField(
          "approach_distance", &P::approach_distance,
          [](const P& p) { return p.approach_distance >= 0; }, kZeroOrMore),
      NumberField(
          "approach_speed", &P::approach_speed, [](const P& p) { return p.approach_speed > 0; },
          kPositive),
      NumberField(
          "close_timeout", &P::close_timeout, [](const P& p) { return p.close_timeout > 0; },
          kPositive),
      NumberField(
          "rest_speed", &P::rest_speed, [](const P& p) { return p.rest_speed > 0; }, kPositive),
      NumberField(
          "rest_time", &P::rest_time, [](const P& p) { return p.rest_time >= 0; }, kZeroOrMore),
      NumberField(
          "settle_time", &P::settle_time, [](const P& p) { return p.settle_time >= 0; },
          kZeroOrMore),
      LengthField(
          "lift_height", &P::lift_height, [](const P& p) { return p.lift_height >= 0; },
          kZeroOrMore),
      NumberField(
          "lift_speed", &P::lift_speed, [](const P& p) { return p.lift_speed > 0; }, kPositive),
      NumberField(
          "lift_acceleration", &P::lift_acceleration,
          [](const P& p) { return p.lift_acceleration > 0; }, kPositive),
      NumberField(
          "hold_time", &P::hold_time, [](const P& p) { return p.hold_time >= 0; }, kZeroOrMore),
      BoolField("shake", &P::shake),
      NumberField(
          "max_time", &P::max_time, [](const P& p) { return p.max_time > 0; }, kPositive),
  };
}

// The rest, in the order of SimParams: the verdict's limits, the contacts and the bodies.
std::vector<ParamField<SimParams>> BodyFields() {
  using P = SimParams;
  return {
      LengthField(
          "slip_limit", &P::slip_limit, [](const P& p) { return p.slip_limit > 0; }, kPositive),
      NumberField(
          "max_body_speed", &P::max_body_speed, [](const P& p) { return p.max_body_speed > 0; },
          kPositive),
      LengthField(
          "max_penetration", &P::max_penetration, [](const P& p) { return p.max_penetration > 0; },
          kPositive),
      NumberField(
          "penetration_time", &P::penetration_time,
          [](const P& p) { return p.penetration_time > 0; }, kPositive),
      NumberField(
          "crash_time", &P::crash_time, [](const P& p) { return p.crash_time >= 0; }, kZeroOrMore),
      LengthField(
          "touch_distance", &P::touch_distance, [](const P& p) { return p.touch_distance > 0; },
          kPositive),
      LengthField(
          "contact_threshold", &P::contact_threshold,
          [](const P& p) { return p.contact_threshold >= p.touch_distance; },
          "be at least touch_distance"),
      NumberField(
          "patch_time", &P::patch_time, [](const P& p) { return p.patch_time > 0; }, kPositive),
      LengthField(
          "shake_amplitude", &P::shake_amplitude, [](const P& p) { return p.shake_amplitude >= 0; },
          kZeroOrMore),
      NumberField(
          "shake_frequency", &P::shake_frequency, [](const P& p) { return p.shake_frequency > 0; },
          kPositive),
      LengthField(
          "collision_margin", &P::collision_margin,
          [](const P& p) { return p.collision_margin > 0 && p.collision_margin < 0.01; },
          "be in (0, 0.01) m"),
      NumberField(
          "jaw_mass", &P::jaw_mass, [](const P& p) { return p.jaw_mass > 0; }, kPositive),
      LengthField(
          "rolling_friction", &P::rolling_friction,
          [](const P& p) { return p.rolling_friction >= 0 && p.rolling_friction < 0.05; },
          "be in [0, 0.05) m"),
      BoolField("sleep", &P::sleep),
  };
}

// Every simulation field, in the order of SimParams; every one can be set in a task file.
std::vector<ParamField<SimParams>> SimFields() {
  std::vector<ParamField<SimParams>> fields = PhaseFields();
  for (ParamField<SimParams>& f : BodyFields()) fields.push_back(std::move(f));
  return fields;
}

}  // namespace

const ParamSpec<SimParams>& SimParams::Spec() {
  static const ParamSpec<SimParams> spec{"simulation", SimFields()};
  return spec;
}

int SimParams::Steps(double seconds) const {
  return std::max(1, static_cast<int>(std::lround(seconds / time_step)));
}

const ParamSpec<PlanningParams>& PlanningParams::Spec() {
  using P = PlanningParams;
  static const ParamSpec<P> spec{
      "planning",
      {BoolField("enabled", &P::enabled),
       ChoiceField("planner", &P::planner, {"rrtconnect", "rrt"}),
       IntegerField(
           "max_iterations", &P::max_iterations, [](const P& p) { return p.max_iterations >= 1; },
           "be at least 1"),
       NumberField(
           "time_budget", &P::time_budget, [](const P& p) { return p.time_budget > 0; },
           "be positive (s)"),
       LengthField(
           "resolution", &P::resolution, [](const P& p) { return p.resolution > 0; },
           "be positive (m)"),
       LengthField(
           "workspace_margin", &P::workspace_margin,
           [](const P& p) { return p.workspace_margin >= 0; }, "be zero or more (m)"),
       LengthField(
           "push_depth", &P::push_depth, [](const P& p) { return p.push_depth >= 0; },
           "be zero or more (m)")}};
  return spec;
}

const ParamSpec<CaptureSettings>& CaptureSettings::Spec() {
  using P = CaptureSettings;
  static const ParamSpec<P> spec{
      "environment.capture",
      {BoxField(
           "crop", &P::crop,
           [](const P& p) {
             return !p.crop || (p.crop->max().array() > p.crop->min().array()).all();
           },
           "have max above min on every axis"),
       LengthField(
           "voxel", &P::voxel_size, [](const P& p) { return p.voxel_size >= 0; },
           "be zero (none) or positive (m)"),
       IntegerField(
           "outlier_neighbours", &P::outlier_neighbours,
           [](const P& p) { return p.outlier_neighbours >= 0; }, "be zero or more"),
       NumberField(
           "outlier_stddev", &P::outlier_stddev, [](const P& p) { return p.outlier_stddev > 0; },
           "be positive"),
       BoolField("level", &P::level),
       LengthField(
           "plane_distance", &P::plane_distance, [](const P& p) { return p.plane_distance > 0; },
           "be positive (m)"),
       LengthField(
           "remove_tolerance", &P::remove_tolerance,
           [](const P& p) { return p.remove_tolerance >= 0; }, "be zero or more (m)"),
       LengthField(
           "resolution", &P::resolution, [](const P& p) { return p.resolution > 0; },
           "be positive (m)"),
       LengthField(
           "max_range", &P::max_range, [](const P& p) { return p.max_range != 0; },
           "be positive (m), or negative for no limit")}};
  return spec;
}

namespace {

// A weight of Q: zero or more, and not every one zero.
template <double QualityParams::*member>
ParamField<QualityParams> WeightField(const char* key) {
  return NumberField(
      key, member,
      [](const QualityParams& p) {
        const double sum = p.success + p.coverage + p.wrench + p.wrench_top20 + p.robustness +
                           p.alignment + p.stress + p.volume;
        return p.*member >= 0 && sum > 0;
      },
      "be zero or more, with some weight above zero");
}

}  // namespace

const ParamSpec<QualityParams>& QualityParams::Spec() {
  using P = QualityParams;
  static const ParamSpec<P> spec{
      "quality",
      {ChoiceField("combine", &P::combine, {"geometric", "sum"}),
       WeightField<&P::success>("success"), WeightField<&P::coverage>("coverage"),
       WeightField<&P::wrench>("wrench"), WeightField<&P::wrench_top20>("wrench_top20"),
       WeightField<&P::robustness>("robustness"), WeightField<&P::alignment>("alignment"),
       WeightField<&P::stress>("stress"), WeightField<&P::volume>("volume"),
       NumberField(
           "wrench_full", &P::wrench_full, [](const P& p) { return p.wrench_full > 0; },
           kPositive)}};
  return spec;
}

const ParamSpec<RobustnessParams>& RobustnessParams::Spec() {
  using P = RobustnessParams;
  static const ParamSpec<P> spec{
      "robustness",
      {IntegerField(
           "n", &P::n, [](const P& p) { return p.n >= 0 && p.n <= 1'000'000; },
           "be between 0 and 1000000"),
       LengthField(
           "position_sigma", &P::position_sigma, [](const P& p) { return p.position_sigma >= 0; },
           "be zero or more (m)"),
       AngleField(
           "angle_sigma", &P::angle_sigma,
           [](const P& p) { return p.angle_sigma >= 0 && p.angle_sigma <= M_PI; },
           "be between 0 and 180 degrees")}};
  return spec;
}

const ParamSpec<LocateSettings>& LocateSettings::Spec() {
  using P = LocateSettings;
  static const ParamSpec<P> spec{
      "locate",
      {ChoiceField("fit", &P::fit, {"box", "mesh"}),
       LengthVectorField(
           "near", &P::near,
           [](const P& p) { return p.near.allFinite() || p.near.array().isNaN().all(); },
           "be a point (m)"),
       BoxField(
           "size", &P::size,
           [](const P& p) {
             return !p.size || ((p.size->max().array() >= p.size->min().array()).all() &&
                                (p.size->min().array() >= 0).all());
           },
           "have max at least min and min at least 0 for each of long, short, height"),
       LengthField(
           "min_height", &P::min_height, [](const P& p) { return p.min_height > 0; },
           "be positive (m)"),
       LengthField(
           "cluster_tolerance", &P::cluster_tolerance,
           [](const P& p) { return p.cluster_tolerance > 0; }, "be positive (m)"),
       IntegerField(
           "min_points", &P::min_points, [](const P& p) { return p.min_points >= 3; },
           "be at least 3"),
       ChoiceField("others", &P::others, {"fixed", "movable"}),
       IntegerField(
           "count", &P::count,
           [](const P& p) {
             return p.count >= 1 && p.count <= 100 && (p.count == 1 || p.fit == "mesh");
           },
           "be between 1 and 100, and 1 unless fit is mesh"),
       LengthField(
           "max_rms", &P::max_rms, [](const P& p) { return p.max_rms > 0; }, "be positive (m)"),
       NumberField(
           "min_fitness", &P::min_fitness,
           [](const P& p) { return p.min_fitness > 0 && p.min_fitness <= 1; },
           "be above 0 and at most 1")}};
  return spec;
}

}  // namespace ge
