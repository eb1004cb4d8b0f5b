#include <cstdio>
#include <memory>

#include "commands.h"
#include "ge/core/content_cache.h"
#include "ge/core/gripper_file.h"
#include "ge/pipeline/bin_pick.h"
#include "ge/pipeline/run_json.h"
#include "ge/pipeline/sampling.h"
#include "ge/store/store.h"
#include "output.h"
#include "run_options.h"

namespace ge::app {
namespace {

void RunSample(const RunOptions& options) {
  const TaskSpec loaded = options.LoadTask();
  const std::uint64_t seed = options.Seed(loaded);
  // A bin is filled with the seed, and its top part sampled.
  pipeline::BinPick pick;
  const TaskSpec task =
      loaded.bin ? pipeline::PickFromBin(loaded, seed, 0, DefaultCacheDir(), &pick) : loaded;
  const GripperDesign gripper = LoadGripperFile(options.gripper);
  const std::filesystem::path dir(options.out);
  PrepareOutputDir(dir, "summary.json");

  const nlohmann::ordered_json settings = SamplingSettingsJson(options, task, seed);
  std::unique_ptr<store::Store> db = store::Store::Open((dir / "study.sqlite").string());
  const std::int64_t run =
      db->BeginRun({"sample", options.task, options.gripper, seed, settings.dump()});
  const pipeline::GraspDatabases grasps =
      pipeline::BuildGraspDatabases(task, gripper, seed, options.Threads(), db.get(), run);
  db->FinishRun(run, nlohmann::ordered_json{{"counts", pipeline::CountsJson(grasps)}}.dump());

  nlohmann::ordered_json summary;
  summary["task"] = task.name;
  summary["gripper"] = gripper.name;
  summary["object"] = ObjectJson(task.object);
  summary["settings"] = settings;
  if (task.bin) summary["bin"] = pipeline::BinPickJson(pick);
  summary["counts"] = pipeline::CountsJson(grasps);
  summary["sampler_exhausted"] = grasps.sampler_exhausted;
  summary["digests"] = {
      {"samples", pipeline::Hex64(pipeline::Digest(grasps.samples))},
      {"targets", pipeline::Hex64(pipeline::Digest(grasps.targets))},
      {"filtered_samples", pipeline::Hex64(pipeline::Digest(grasps.filtered_samples))},
      {"filtered_targets", pipeline::Hex64(pipeline::Digest(grasps.filtered_targets))}};
  // Timings go last and alone: everything above is a pure function of inputs and seed.
  summary["timings_s"] = grasps.seconds;
  WriteFileAtomically(dir / "summary.json", summary.dump(2) + "\n");

  const grasp::SamplerCounts& c = grasps.sampler;
  std::printf(
      "%s x %s, seed %llu: %zu samples (%lld draws, %lld outside the cone), %zu "
      "targets, %zu filtered samples, %zu filtered targets -> %s\n",
      gripper.name.c_str(), task.name.c_str(), static_cast<unsigned long long>(seed),
      grasps.samples.size(), static_cast<long long>(c.draws),
      static_cast<long long>(c.outside_cone), grasps.targets.size(), grasps.filtered_samples.size(),
      grasps.filtered_targets.size(), (dir / "summary.json").c_str());
  if (grasps.sampler_exhausted) {
    std::printf("note: the draw budget ran out before %lld %s were found\n",
                static_cast<long long>(task.sampling.n), task.sampling.count.c_str());
  }
}

}  // namespace

void AddSampleCommand(CLI::App* app) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* cmd = app->add_subcommand(
      "sample", "Build the ideal-gripper samples, the targets and their SE(3)-filtered subsets");
  options->AddInputs(cmd, /*required=*/true);
  cmd->callback([options] { RunSample(*options); });
}

}  // namespace ge::app
