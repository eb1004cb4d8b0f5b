#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

#include "commands.h"
#include "ge/core/content_cache.h"
#include "ge/core/error.h"
#include "ge/core/parallel.h"
#include "ge/pipeline/bin_pick.h"
#include "ge/pipeline/study.h"
#include "ge/scene_capture/scene_capture.h"
#include "optimize_report.h"
#include "output.h"
#include "progress.h"
#include "run_options.h"
#include "stop_signal.h"
#include "stored_run.h"
#include "study_report.h"

namespace ge::app {
namespace {

namespace fs = std::filesystem;

std::string StorePath(const fs::path& dir) { return (dir / "study.sqlite").string(); }

struct StudyOptions {
  std::string study_file;
  std::string out;
  int threads{0};
  std::string shard{"1/1"};
  bool quiet{false};
  int replays{kDefaultReplaysPerVerdict};
};

using Json = nlohmann::ordered_json;

// The runs of the study's first seed that the viewer shows, by task name: from `study` when
// it is at hand, else loaded again from the files their settings name (those that cannot be
// are left out, with the reason printed).
std::map<std::string, std::vector<ViewedRun>> ViewedRuns(const store::Store& db,
                                                         const StudySpec* study) {
  std::map<std::string, std::vector<ViewedRun>> viewed;
  const std::vector<store::RunRecord> records = db.Runs();
  auto complete = [&](const store::RunInfo& info) -> const store::RunRecord* {
    for (const store::RunRecord& r : records) {
      if (r.status == store::RunStatus::kComplete && pipeline::SameEvaluation(r.info, info)) {
        return &r;
      }
    }
    return nullptr;
  };
  if (study) {
    for (const pipeline::StudyItem& item : pipeline::StudyItems(*study)) {
      if (item.seed != study->seeds.front()) continue;
      const store::RunInfo info = pipeline::StudyRunInfo(*study, item, 1);
      const store::RunRecord* record = complete(info);
      if (!record) continue;
      ViewedRun v;
      v.options.seed = item.seed;
      v.options.bin_part = item.bin_part;
      v.options.cache_dir = DefaultCacheDir();
      v.options.threads = HardwareThreads();
      v.task = pipeline::SimulatedTask(study->tasks[item.task], item.seed, item.bin_part,
                                       v.options.cache_dir);
      v.gripper = study->grippers[item.gripper];
      v.run = record->id;
      viewed[info.task_file].push_back(std::move(v));
    }
    return viewed;
  }
  const std::vector<std::uint64_t> seeds =
      Json::parse(db.Meta("study").value_or("{}")).value("seeds", std::vector<std::uint64_t>{});
  for (const store::RunRecord& r : records) {
    if (r.info.kind != "study" || r.status != store::RunStatus::kComplete) continue;
    if (seeds.empty() || r.info.seed != seeds.front()) continue;
    try {
      viewed[r.info.task_file].push_back(LoadStoredRun(db, r));
    } catch (const InputError& e) {
      std::printf("no 3-D view of %s x %s: %s\n", r.info.task_file.c_str(),
                  r.info.gripper_file.c_str(), e.what());
    }
  }
  return viewed;
}

// Writes the study's reports; `study`, when at hand, gives report.html's scenes.
void Report(const store::Store& db, const fs::path& dir, int replays_per_verdict,
            const StudySpec* study = nullptr) {
  const StudyReport report = WriteStudyReports(db, StorePath(dir), dir);
  PrintStudyTable(report);
  std::map<std::string, std::vector<ViewedRun>> viewed = ViewedRuns(db, study);
  Json tasks = Json::array();
  for (const Json& summary : report.json.at("tasks")) {
    tasks.push_back(PageTask(summary, viewed[summary.at("task")], db, replays_per_verdict));
  }
  WriteHtmlReport(dir, "gripper-eval study " + report.json.at("study").get<std::string>(), "study",
                  tasks, report.json.at("failed_tasks"));
  std::printf("%lld of %lld evaluations in the store -> %s\n-> %s\n",
              static_cast<long long>(report.present), static_cast<long long>(report.expected),
              (dir / "report.json").c_str(), (dir / "report.html").c_str());
}

void RunStudyCommand(const StudyOptions& options) {
  const pipeline::Shard shard = ParseShard(options.shard);
  StudySpec study = LoadStudyFile(options.study_file);
  for (TaskSpec& task : study.tasks) {
    // A recording whose part is not found is one failed row; the study goes on.
    try {
      ResolveTaskMap(&task);
    } catch (const scene::PartNotFound& e) {
      task.locate_failure = e.what();
      std::printf("%s: not evaluated: %s\n", task.name.c_str(), e.what());
      std::fflush(stdout);
    }
  }
  const int threads = options.threads > 0 ? options.threads : HardwareThreads();
  for (const TaskSpec& task : study.tasks) FillBins(task, study.seeds, threads);
  const nlohmann::ordered_json identity = pipeline::StudyIdentity(study);
  const fs::path dir = MakeOutputDir(options.out);
  std::unique_ptr<store::Store> db = store::Store::Open(StorePath(dir));
  pipeline::ClaimStore(db.get(), StorePath(dir), identity);

  InstallStopHandlers();
  pipeline::StudyRunOptions run;
  run.threads = threads;
  run.shard = shard;
  run.stop = &StopRequested();
  run.cache_dir = DefaultCacheDir();
  pipeline::StudyRunOutcome outcome;
  {
    ProgressDisplay progress(ProgressDisplay::ModeFor(stderr, options.quiet), stderr);
    run.progress = &progress;
    outcome = pipeline::RunStudy(study, db.get(), run);
  }
  if (outcome.interrupted) {
    std::fprintf(stderr,
                 "stopped: %lld of %lld evaluations of shard %d/%d complete; every finished "
                 "episode is in %s.\nto resume, run the same command again\n",
                 static_cast<long long>(outcome.already_complete) + outcome.completed,
                 static_cast<long long>(outcome.evaluations), shard.index, shard.count,
                 StorePath(dir).c_str());
    throw ExitRequest(StopExitCode());
  }
  std::printf("%s, shard %d/%d: %lld evaluations (%lld already complete), %d threads\n",
              study.name.c_str(), shard.index, shard.count,
              static_cast<long long>(outcome.evaluations),
              static_cast<long long>(outcome.already_complete), run.threads);
  Report(*db, dir, options.replays, &study);
}

struct MergeOptions {
  std::vector<std::string> inputs;
  std::string out;
  int replays{kDefaultReplaysPerVerdict};
};

struct ReportOptions {
  std::string dir;
  int replays{kDefaultReplaysPerVerdict};
};

void RunMerge(const MergeOptions& options) {
  // Every input is checked before anything is written.
  std::optional<std::string> identity;
  std::vector<std::pair<std::string, store::RunRecord>> runs;  // (store path, run)
  for (const std::string& input : options.inputs) {
    const std::string path = StorePath(input);
    const std::unique_ptr<store::Store> shard =
        store::Store::Open(path, store::Store::Access::kReadOnly);
    const std::optional<std::string> held = shard->Meta("study");
    if (!held) ThrowInputError({path}, "holds no study");
    if (identity && *held != *identity) {
      ThrowInputError({path}, "holds another study than " + StorePath(options.inputs[0]));
    }
    identity = held;
    for (const store::RunRecord& r : shard->Runs()) {
      if (r.info.kind != "study") continue;
      if (r.status != store::RunStatus::kComplete) {
        ThrowInputError({path}, "evaluation " + r.info.task_file + " x " + r.info.gripper_file +
                                    ", seed " + std::to_string(r.info.seed) +
                                    " is unfinished; resume that shard first");
      }
      runs.emplace_back(path, r);
    }
  }
  const fs::path dir = MakeOutputDir(options.out);
  std::unique_ptr<store::Store> db = store::Store::Open(StorePath(dir));
  pipeline::ClaimStore(db.get(), StorePath(dir), nlohmann::ordered_json::parse(*identity));
  std::vector<store::RunInfo> present;
  for (const store::RunRecord& r : db->Runs()) {
    if (r.status == store::RunStatus::kComplete) present.push_back(r.info);
  }
  int copied = 0;
  for (const auto& [path, r] : runs) {
    const store::RunInfo& info = r.info;  // a lambda may not capture a structured binding
    const bool have = std::any_of(present.begin(), present.end(), [&](const store::RunInfo& p) {
      return pipeline::SameEvaluation(p, info);
    });
    if (have) continue;
    db->CopyRun(path, r.id);
    present.push_back(r.info);
    ++copied;
  }
  std::printf("merged %d evaluations from %zu stores\n", copied, options.inputs.size());
  Report(*db, dir, options.replays);
}

}  // namespace

void AddStudyCommands(CLI::App* app) {
  auto study = std::make_shared<StudyOptions>();
  CLI::App* cmd = app->add_subcommand(
      "study",
      "Run grippers x tasks x seeds: resumable (run it again after a stop), shardable, "
      "with reports and plots");
  cmd->add_option("study", study->study_file, "study file (YAML)")->required();
  cmd->add_option("--out", study->out, "output folder (holds study.sqlite)")->required();
  cmd->add_option("--threads", study->threads,
                  "workers: sampling threads, episode processes (default: all cores)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--shard", study->shard, "run shard K of N of the evaluations (K/N)");
  cmd->add_flag("--quiet", study->quiet, "no progress display");
  AddReplaysOption(cmd, &study->replays);
  cmd->callback([study] { RunStudyCommand(*study); });

  auto merge = std::make_shared<MergeOptions>();
  CLI::App* merge_cmd = app->add_subcommand(
      "merge", "Merge the stores of a study's shards into one folder and write its reports");
  merge_cmd->add_option("dirs", merge->inputs, "shard output folders")->required();
  merge_cmd->add_option("--out", merge->out, "output folder")->required();
  AddReplaysOption(merge_cmd, &merge->replays);
  merge_cmd->callback([merge] { RunMerge(*merge); });

  auto report = std::make_shared<ReportOptions>();
  CLI::App* report_cmd = app->add_subcommand(
      "report",
      "Regenerate a study's or a design search's reports and plots from its store, and a "
      "study's report.html (its 3-D views load the runs' task and gripper files again: run it "
      "from the folder the study ran in)");
  report_cmd->add_option("dir", report->dir, "study output folder")->required();
  AddReplaysOption(report_cmd, &report->replays);
  report_cmd->callback([report] {
    const std::unique_ptr<store::Store> db =
        store::Store::Open(StorePath(report->dir), store::Store::Access::kReadOnly);
    if (HoldsSearch(*db)) {
      WriteSearchReports(*db, report->dir);
      std::printf("-> %s\n", (fs::path(report->dir) / "report.json").c_str());
      return;
    }
    Report(*db, report->dir, report->replays);
  });
}

}  // namespace ge::app
