#include "run_options.h"

#include <cmath>
#include <cstdio>

#include "ge/core/content_cache.h"
#include "ge/core/error.h"
#include "ge/core/gripper_file.h"
#include "ge/core/parallel.h"
#include "ge/pipeline/bin_pick.h"
#include "ge/pipeline/run_json.h"
#include "ge/scene_capture/scene_capture.h"
#include "html_report.h"

namespace ge::app {

void RunOptions::AddTuning(CLI::App* cmd) {
  cmd->add_option("--seed", seed, "random seed (default: the task's)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--samples", samples, "samples wanted (default: the task's sampling.n)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{10'000'000}));
  cmd->add_option("--threads", threads,
                  "workers: sampling threads, episode processes (default: all cores)")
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

namespace {

void PrintTaskLocated(const TaskSpec& task) {
  if (task.located.empty()) return;
  std::printf("%s:\n", task.name.c_str());
  PrintLocated(task.located);
  std::fflush(stdout);  // before the progress lines on stderr
}

}  // namespace

void AddReplaysOption(CLI::App* cmd, int* replays) {
  cmd->add_option("--replays", *replays,
                  "replays per verdict in each 3-D view of report.html (default " +
                      std::to_string(kDefaultReplaysPerVerdict) + "; 0 for none)")
      ->check(CLI::NonNegativeNumber);
}

TaskSpec RunOptions::LoadTask() const {
  TaskSpec t = scene::LoadSingleTask(task, DefaultCacheDir());
  if (samples > 0) t.sampling.n = samples;
  PrintTaskLocated(t);
  return t;
}

void ResolveTaskMap(TaskSpec* task) {
  scene::ResolveMap(task, DefaultCacheDir());
  PrintTaskLocated(*task);
}

void PrintLocated(const std::vector<LocatedPart>& located) {
  for (std::size_t i = 0; i < located.size(); ++i) {
    const LocatedPart& p = located[i];
    const Eigen::Vector3d t = 1e3 * p.X_WO.translation();
    const Eigen::Vector3d x = p.X_WO.linear().col(0);
    std::printf("located %s %s at (%.0f, %.0f, %.0f) mm, yaw %.1f deg", i ? "neighbour" : "target",
                p.shape.c_str(), t.x(), t.y(), t.z(), std::atan2(x.y(), x.x()) * 180 / M_PI);
    if (p.shape == "box") {
      std::printf(": %.0f x %.0f x %.0f mm from %lld points, RMS %.1f mm\n", 1e3 * p.size.x(),
                  1e3 * p.size.y(), 1e3 * p.size.z(), static_cast<long long>(p.points),
                  1e3 * p.rms);
    } else {
      std::printf(": %lld inliers, RMS %.1f mm, fitness %.2f\n", static_cast<long long>(p.points),
                  1e3 * p.rms, p.fitness);
    }
  }
}

void FillBins(const TaskSpec& task, const std::vector<std::uint64_t>& seeds, int threads) {
  if (!task.bin) return;
  const std::string cache = DefaultCacheDir();
  // Decomposed once, before the threads share it from the cache.
  pipeline::PickFromBin(task, seeds.front(), 0, cache, nullptr);
  ParallelFor(1, static_cast<std::int64_t>(seeds.size()), threads, [&](std::int64_t i) {
    pipeline::PickFromBin(task, seeds[static_cast<std::size_t>(i)], 0, cache, nullptr);
  });
}

nlohmann::ordered_json SamplingSettingsJson(const RunOptions& options, const TaskSpec& task,
                                            std::uint64_t seed) {
  const Eigen::Vector3d& a = task.approach.direction;
  nlohmann::ordered_json settings = {
      {"task", options.task.empty() ? task.source : options.task},
      {"gripper", options.gripper.empty() ? "built-in" : options.gripper},
      {"seed", seed},
      {"approach_direction", {a.x(), a.y(), a.z()}},
      {"cone_deg", task.approach.cone_angle * 180 / M_PI}};
  settings.update(pipeline::GraspSettingsJson(task));
  settings["map"] = pipeline::MapJson(task);
  return settings;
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

pipeline::Shard ParseShard(const std::string& text) {
  pipeline::Shard shard;
  char slash = 0;
  char rest = 0;
  const int read = std::sscanf(text.c_str(), "%d%c%d%c", &shard.index, &slash, &shard.count, &rest);
  if (read != 3 || slash != '/' || shard.count < 1 || shard.index < 1 ||
      shard.index > shard.count) {
    ThrowInputError({"command line"},
                    "--shard (" + text + ") must be K/N with 1 <= K <= N, e.g. 1/4");
  }
  return shard;
}

}  // namespace ge::app
