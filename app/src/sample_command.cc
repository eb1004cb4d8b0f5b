#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "ge/core/gripper_file.h"
#include "ge/core/parallel.h"
#include "ge/core/task_spec.h"
#include "ge/pipeline/sampling.h"
#include "ge/store/store.h"
#include "output.h"

namespace ge::app {
namespace {

struct SampleOptions {
  std::string task;
  std::string gripper;
  std::string out;
  std::int64_t seed{-1};    // -1: the task's seed
  std::int64_t samples{0};  // 0: the task's sampling.n
  int threads{0};           // 0: every hardware thread
};

nlohmann::ordered_json MeshReportJson(const MeshReport& r) {
  return {{"input_triangles", r.input_triangles},
          {"degenerate_removed", r.degenerate_removed},
          {"boundary_edges", r.boundary_edges},
          {"holes_capped", r.holes_capped},
          {"flipped_inside_out", r.flipped_inside_out}};
}

void RunSample(const SampleOptions& options) {
  TaskSpec task = LoadTaskFile(options.task);
  if (options.samples > 0) task.sampling.num_samples = options.samples;
  const GripperDesign gripper = LoadGripperFile(options.gripper);
  const std::uint64_t seed =
      options.seed >= 0 ? static_cast<std::uint64_t>(options.seed) : task.seed;
  const int threads = options.threads > 0 ? options.threads : HardwareThreads();
  const std::filesystem::path dir(options.out);
  PrepareOutputDir(dir, "summary.json");

  nlohmann::ordered_json settings = {
      {"task", options.task},
      {"gripper", options.gripper},
      {"seed", seed},
      {"num_samples", task.sampling.num_samples},
      {"normal_tolerance_deg", task.sampling.normal_tolerance * 180 / M_PI},
      {"clearance_m", task.sampling.clearance},
      {"approach_direction",
       {task.approach.direction.x(), task.approach.direction.y(), task.approach.direction.z()}},
      {"cone_deg", task.approach.cone_angle * 180 / M_PI},
      {"filter_distance_m", task.filter.distance},
      {"filter_angle_deg", task.filter.angle * 180 / M_PI}};

  std::unique_ptr<store::Store> db = store::Store::Open((dir / "study.sqlite").string());
  const std::int64_t run =
      db->BeginRun({"sample", options.task, options.gripper, seed, settings.dump()});
  const pipeline::GraspDatabases grasps =
      pipeline::BuildGraspDatabases(task, gripper, seed, threads, db.get(), run);
  db->FinishRun(run);

  const grasp::SamplerCounts& c = grasps.sampler;
  nlohmann::ordered_json summary;
  summary["task"] = task.name;
  summary["gripper"] = gripper.name;
  summary["object"] = {{"name", task.object.name},
                       {"mesh", task.object.mesh_file},
                       {"triangles", task.object.mesh.triangles.size()},
                       {"volume_m3", task.object.mass_properties.volume},
                       {"mesh_report", MeshReportJson(task.object.mesh_report)}};
  summary["settings"] = settings;
  summary["counts"] = {{"draws", c.draws},
                       {"rejected_no_exit", c.no_exit},
                       {"rejected_not_opposed", c.not_opposed},
                       {"rejected_too_wide", c.too_wide},
                       {"cone_rejected", c.outside_cone},
                       {"samples", grasps.samples.size()},
                       {"targets", grasps.targets.size()},
                       {"filtered_samples", grasps.filtered_samples.size()},
                       {"filtered_targets", grasps.filtered_targets.size()}};
  summary["sampler_exhausted"] = grasps.sampler_exhausted;
  summary["digests"] = {{"samples", Hex64(pipeline::Digest(grasps.samples))},
                        {"targets", Hex64(pipeline::Digest(grasps.targets))},
                        {"filtered_samples", Hex64(pipeline::Digest(grasps.filtered_samples))},
                        {"filtered_targets", Hex64(pipeline::Digest(grasps.filtered_targets))}};
  // Timings go last and alone: everything above is a pure function of inputs and seed.
  summary["timings_s"] = grasps.seconds;
  WriteFileAtomically(dir / "summary.json", summary.dump(2) + "\n");

  std::printf(
      "%s x %s, seed %llu: %zu samples (%lld draws, %lld outside the cone), %zu "
      "targets, %zu filtered samples, %zu filtered targets -> %s\n",
      gripper.name.c_str(), task.name.c_str(), static_cast<unsigned long long>(seed),
      grasps.samples.size(), static_cast<long long>(c.draws),
      static_cast<long long>(c.outside_cone), grasps.targets.size(), grasps.filtered_samples.size(),
      grasps.filtered_targets.size(), (dir / "summary.json").c_str());
  if (grasps.sampler_exhausted) {
    std::printf("note: the draw budget ran out before %lld samples were found\n",
                static_cast<long long>(task.sampling.num_samples));
  }
}

}  // namespace

void AddSampleCommand(CLI::App* app) {
  auto options = std::make_shared<SampleOptions>();
  CLI::App* cmd = app->add_subcommand(
      "sample", "Build the ideal-gripper samples, the targets and their SE(3)-filtered subsets");
  cmd->add_option("--task", options->task, "task file (YAML)")->required();
  cmd->add_option("--gripper", options->gripper, "gripper file (YAML)")->required();
  cmd->add_option("--out", options->out, "output folder (study.sqlite, summary.json)")->required();
  cmd->add_option("--seed", options->seed, "random seed (default: the task's)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--samples", options->samples, "samples wanted (default: the task's sampling.n)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{10'000'000}));
  cmd->add_option("--threads", options->threads, "worker threads (default: all)")
      ->check(CLI::PositiveNumber);
  cmd->callback([options] { RunSample(*options); });
}

}  // namespace ge::app
