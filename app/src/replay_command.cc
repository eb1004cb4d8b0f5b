// `gripper-eval replay DIR --run R --grasp G`: one stored episode simulated again, with the
// bodies' poses along it; it must reproduce the stored verdict, or it says that it did not.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "ge/core/error.h"
#include "html_report.h"
#include "output.h"
#include "stored_run.h"

namespace ge::app {
namespace {

// Exit code when a replay does not reproduce its stored verdict.
constexpr int kReplayDiffers = 3;

struct ReplayOptions {
  std::string dir;
  std::int64_t run{0};
  std::vector<std::int64_t> grasps;
  std::int64_t first{0};
  std::string json;
};

std::string Verdict(const EpisodeRecord& e) {
  std::string v(ToString(e.outcome));
  if (e.reason != FailureReason::kNone) v += " (" + std::string(ToString(e.reason)) + ")";
  return v;
}

void RunReplay(const ReplayOptions& options) {
  const std::string path = (std::filesystem::path(options.dir) / "study.sqlite").string();
  const std::unique_ptr<store::Store> db =
      store::Store::Open(path, store::Store::Access::kReadOnly);
  const std::vector<store::RunRecord> runs = db->Runs();
  const auto record = std::find_if(runs.begin(), runs.end(),
                                   [&](const store::RunRecord& r) { return r.id == options.run; });
  if (record == runs.end()) {
    ThrowInputError({path}, "holds no run " + std::to_string(options.run) + " (it has " +
                                std::to_string(runs.size()) + ")");
  }
  std::vector<std::int64_t> grasps = options.grasps;
  if (options.first > 0) {
    for (const EpisodeRecord& e : db->ReadEpisodes(options.run)) {
      if (static_cast<std::int64_t>(grasps.size()) >= options.first) break;
      grasps.push_back(e.grasp_id);
    }
  }
  if (grasps.empty()) throw InputError("replay: give --grasp G (one or more) or --first K");
  const ViewedRun v = LoadStoredRun(*db, *record);
  const std::vector<pipeline::Replay> replays =
      pipeline::ReplayEpisodes(v.task, v.gripper, v.options, *db, v.run, grasps);
  std::printf("run %lld: %s x %s, seed %llu\n", static_cast<long long>(v.run),
              record->info.task_file.c_str(), record->info.gripper_file.c_str(),
              static_cast<unsigned long long>(v.options.seed));
  int differ = 0;
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const pipeline::Replay& r : replays) {
    differ += !r.matches;
    std::printf(
        "grasp %lld: stored %s, replayed %s: %s%s%s\n", static_cast<long long>(r.stored.grasp_id),
        Verdict(r.stored).c_str(), Verdict(r.replayed).c_str(),
        r.matches ? "reproduces the stored verdict" : "DOES NOT reproduce the stored verdict",
        r.replayed.note.empty() ? "" : "; ", r.replayed.note.c_str());
    out.push_back(ReplayJson(r, v.gripper));
  }
  std::printf("%zu of %zu replays reproduce the stored verdict\n", replays.size() - differ,
              replays.size());
  if (!options.json.empty()) {
    WriteFileAtomically(options.json, out.dump() + "\n");
    std::printf("-> %s\n", options.json.c_str());
  }
  if (differ > 0) throw ExitRequest(kReplayDiffers);
}

}  // namespace

void AddReplayCommand(CLI::App* app) {
  auto options = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app->add_subcommand(
      "replay",
      "Simulate stored episodes again (run from the folder the run was started in: its files "
      "are loaded again) and say whether each reproduces its stored verdict; exit 3 if not");
  cmd->add_option("dir", options->dir, "output folder of an evaluate or study (its study.sqlite)")
      ->required();
  cmd->add_option("--run", options->run, "the run's id in the store")->required();
  cmd->add_option("--grasp", options->grasps, "grasp id (repeatable)");
  cmd->add_option("--first", options->first, "the run's first K episodes")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--json", options->json,
                  "write the replays (verdicts, note, approach, the bodies' poses) here");
  cmd->callback([options] { RunReplay(*options); });
}

}  // namespace ge::app
