#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <memory>

#include "commands.h"
#include "ge/core/content_cache.h"
#include "ge/core/gripper_file.h"
#include "ge/core/reference.h"
#include "ge/pipeline/bin_pick.h"
#include "ge/pipeline/evaluation.h"
#include "ge/pipeline/run_json.h"
#include "ge/store/store.h"
#include "html_report.h"
#include "output.h"
#include "run_options.h"
#include "run_report.h"

namespace ge::app {
namespace {

// The built-in scanned example reads the shared table scan, from the project's root.
constexpr char kExampleScan[] = "../shared/data/clouds/pcl_table_scene_mug_stereo_textured.pcd";
// The recorded example: the project's recorded-box task (its first frame) and wide jaws.
constexpr char kExampleRecorded[] = "data/tasks/recorded_box.yaml";
constexpr std::int64_t kExampleRecordedSamples = 100;  // seven jaws in under a minute
constexpr char kExampleWideJaws[] = "data/grippers_wide";

struct EvaluateOptions : RunOptions {
  bool example{false};
  bool example_scan{false};
  bool example_recorded{false};
  std::string approach;  // "" : the task's planning.enabled
  int replays{kDefaultReplaysPerVerdict};
};

struct Scored {
  pipeline::Evaluation evaluation;
  RunRow row;  // names the gripper
  GripperDesign gripper;
  std::int64_t run{0};  // in the store
};

// The per-run object of every report, with what only evaluate knows: the part, the
// settings, the thresholds, the approach and the timings.
nlohmann::ordered_json ReportJson(const TaskSpec& task, const Scored& s,
                                  const nlohmann::ordered_json& settings) {
  const pipeline::Evaluation& e = s.evaluation;
  nlohmann::ordered_json report = RunJson(s.row);
  report["object"] = ObjectJson(task.object);
  report["object"]["collision_geometry"] = e.object_geometry;
  report["settings"] = settings;  // with how the map was simulated
  if (!e.map_geometry.empty()) report["settings"]["map"]["simulated_as"] = e.map_geometry;
  report["settling"] = e.settling;
  report["jaw"] = pipeline::JawJson(e.jaw);
  if (e.bin) report["bin"] = pipeline::BinPickJson(*e.bin);
  report["thresholds"] = {{"w_min", task.thresholds.w_min},
                          {"i_max", task.thresholds.i_max},
                          {"translation_weight", task.thresholds.translation_weight},
                          {"rotation_weight", task.thresholds.rotation_weight}};
  const double episodes = static_cast<double>(e.episodes.size());
  report["unstable_share"] =
      episodes > 0 ? static_cast<double>(e.metrics.counts.num_unstable) / episodes : 0.0;
  report["simulated_steps"] = e.simulated_steps;
  report["approach"] = pipeline::ApproachJson(e.approach);
  report["timings_s"] = e.seconds;
  return report;
}

std::string Cell(const std::optional<double>& x, const char* format) {
  if (!x) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, format, *x);
  return buffer;
}

void PrintTable(const TaskSpec& task, const std::vector<Scored>& scored, std::uint64_t seed) {
  std::printf("%s, seed %llu, N = %lld %s per gripper\n", task.name.c_str(),
              static_cast<unsigned long long>(seed), static_cast<long long>(task.sampling.n),
              task.sampling.count.c_str());
  if (const OccupancyMap& map = task.environment.map; !map.empty()) {
    std::printf("scanned map %s: %g mm cells, %lld occupied voxels (simulated: %s)\n",
                map.source.c_str(), 1e3 * map.resolution, static_cast<long long>(map.VoxelCount()),
                scored.front().evaluation.map_geometry.c_str());
  }
  std::printf("%-20s %6s %6s %8s %8s %6s %6s %6s %8s %8s %8s %8s %8s\n", "gripper", "S", "C", "W",
              "W20", "R", "A", "Q", "targets", "success", "interf.", "failure", "unstable");
  for (const Scored& s : scored) {
    const metrics::GripperMetrics& m = s.evaluation.metrics;
    const metrics::MetricCounts& c = m.counts;
    const metrics::RobustnessIndices& r = s.evaluation.robustness;
    std::printf("%-20s %6s %6s %8s %8s %6s %6s %6s %8lld %8lld %8lld %8lld %8lld\n",
                s.row.gripper.c_str(), Cell(m.success_ratio, "%.3f").c_str(),
                Cell(m.coverage, "%.3f").c_str(), Cell(m.wrench, "%.4f").c_str(),
                Cell(m.wrench_top20, "%.4f").c_str(), Cell(r.robustness, "%.3f").c_str(),
                Cell(r.alignment, "%.3f").c_str(), Cell(s.evaluation.quality, "%.3f").c_str(),
                static_cast<long long>(c.num_filtered_targets),
                static_cast<long long>(c.num_success), static_cast<long long>(c.num_interference),
                static_cast<long long>(c.num_failure), static_cast<long long>(c.num_unstable));
  }
  for (const Scored& s : scored) {
    const pipeline::ApproachSummary& a = s.evaluation.approach;
    std::printf(
        "%-20s approach: %lld straight, %lld planned, %lld unreachable; planning %.2f ms "
        "median, %.2f ms p90 per target, %.1f %% of the time\n",
        s.row.gripper.c_str(), static_cast<long long>(a.straight),
        static_cast<long long>(a.planned), static_cast<long long>(a.unreachable),
        1e3 * a.median_seconds, 1e3 * a.p90_seconds, 100 * a.share);
  }
  for (const Scored& s : scored) {
    const pipeline::GraspDatabases& db = s.evaluation.databases;
    if (!db.sampler_exhausted) continue;
    std::printf("%-20s note: the draw budget (%lld draws) ran out at %zu of %lld %s\n",
                s.row.gripper.c_str(), static_cast<long long>(db.sampler.draws),
                task.sampling.CountsTargets() ? db.targets.size() : db.samples.size(),
                static_cast<long long>(task.sampling.n), task.sampling.count.c_str());
  }
}

// The task the options name, with --samples and --approach applied. Throws InputError for
// options that do not go together.
TaskSpec LoadEvaluateTask(const EvaluateOptions& options) {
  const int examples = options.example + options.example_scan + options.example_recorded;
  const bool example = examples > 0;
  if (examples > 1) {
    ThrowInputError({"command line"},
                    "give one of --example, --example-scan and --example-recorded");
  }
  if (example && (!options.task.empty() || !options.gripper.empty())) {
    ThrowInputError({"command line"},
                    "--example, --example-scan and --example-recorded take no --task or --gripper");
  }
  if (!example && (options.task.empty() || options.gripper.empty() || options.out.empty())) {
    ThrowInputError({"command line"}, "evaluate needs --task, --gripper and --out (or --example)");
  }
  const std::int64_t example_samples = options.samples > 0 ? options.samples : 500;
  TaskSpec task;
  if (options.example) {
    task = ExampleTableTask(example_samples);
  } else if (options.example_scan) {
    if (!std::filesystem::is_regular_file(kExampleScan)) {
      ThrowInputError({kExampleScan},
                      "--example-scan reads this scan: run it from the project's root, beside "
                      "../shared");
    }
    task = ExampleScanTask(example_samples, kExampleScan);
    ResolveTaskMap(&task);
  } else if (options.example_recorded) {
    if (!std::filesystem::is_regular_file(kExampleRecorded)) {
      ThrowInputError({kExampleRecorded},
                      "--example-recorded reads this task: run it from the project's root");
    }
    task = ExpandRecordings(LoadTaskFile(kExampleRecorded)).front();
    task.sampling.n = options.samples > 0 ? options.samples : kExampleRecordedSamples;
    ResolveTaskMap(&task);
  } else {
    task = options.LoadTask();
  }
  // --approach is given: it overrides the task's planning.enabled.
  if (!options.approach.empty()) task.planning.enabled = options.approach == "planned";
  return task;
}

// metrics.csv keeps the few counts it always had; runs.csv has them all.
constexpr const char* kMetricsCsvCounts[] = {"filtered_samples", "filtered_targets", "success",
                                             "interference",     "covered",          "failure",
                                             "unstable"};

// report.html: the summary, and each gripper's grasps in the scene it was evaluated in.
void WriteHtml(const std::filesystem::path& dir, const TaskSpec& task,
               const std::vector<Scored>& scored, const pipeline::EvaluationOptions& options,
               int replays_per_verdict, const store::Store& db) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  std::vector<ViewedRun> viewed;
  const TaskSpec simulated = pipeline::SimulatedTask(task, options.seed, 0, options.cache_dir);
  for (const Scored& s : scored) {
    rows.push_back(RunJson(s.row));
    viewed.push_back({simulated, s.gripper, options, s.run});
  }
  const nlohmann::ordered_json page =
      PageTask(SingleRunTaskSummary(task.name, rows), viewed, db, replays_per_verdict);
  WriteHtmlReport(dir, "gripper-eval evaluate " + task.name, "evaluate",
                  nlohmann::ordered_json::array({page}), nlohmann::ordered_json::array());
}

void WriteReports(const std::filesystem::path& dir, const TaskSpec& task,
                  const std::vector<Scored>& scored, const nlohmann::ordered_json& settings,
                  const pipeline::EvaluationOptions& options, int replays_per_verdict,
                  const store::Store& db) {
  nlohmann::ordered_json reports = nlohmann::ordered_json::array();
  std::vector<RunRow> rows;
  for (const Scored& s : scored) {
    reports.push_back(ReportJson(task, s, settings));
    rows.push_back(s.row);
  }
  WriteFileAtomically(dir / "metrics.csv",
                      RunsCsv(rows, {std::begin(kMetricsCsvCounts), std::end(kMetricsCsvCounts)}));
  WriteFileAtomically(dir / "runs.csv", RunsCsv(rows));
  WriteHtml(dir, task, scored, options, replays_per_verdict, db);
  std::printf("-> %s\n", (dir / "report.html").c_str());
  // The report goes last: its presence says the run is complete.
  WriteFileAtomically(dir / "report.json",
                      (scored.size() == 1 ? reports[0] : reports).dump(2) + "\n");
  std::printf("-> %s\n", (dir / "report.json").c_str());
}

// The seven reference jaws on the wide-stroke gripper, as the project's files give them.
std::vector<GripperDesign> WideReferenceGrippers() {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(kExampleWideJaws, ec)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  }
  if (files.empty()) {
    ThrowInputError({kExampleWideJaws},
                    "--example-recorded reads its jaws here: run it from the project's root");
  }
  std::sort(files.begin(), files.end());
  std::vector<GripperDesign> grippers;
  for (const std::string& file : files) grippers.push_back(LoadGripperFile(file));
  return grippers;
}

void RunEvaluate(const EvaluateOptions& options) {
  const TaskSpec task = LoadEvaluateTask(options);
  const bool example = options.example || options.example_scan || options.example_recorded;
  const std::vector<GripperDesign> grippers =
      options.example_recorded ? WideReferenceGrippers()
      : example                ? ReferenceGrippers()
                               : std::vector<GripperDesign>{LoadGripperFile(options.gripper)};
  const std::uint64_t seed = options.Seed(task);

  pipeline::EvaluationOptions eval;
  eval.seed = seed;
  eval.threads = options.Threads();
  eval.cache_dir = DefaultCacheDir();
  nlohmann::ordered_json settings = SamplingSettingsJson(options, task, seed);
  settings["threads"] = eval.threads;
  settings["approach"] = task.planning.enabled ? "planned" : "straight";
  settings["simulation"] = pipeline::SimulationJson(task.simulation, eval.wrench);
  settings.update(pipeline::ScoringSettingsJson(task));

  FillBins(task, {seed}, eval.threads);
  std::unique_ptr<store::Store> db;
  const std::filesystem::path dir(options.out);
  if (!options.out.empty()) {
    PrepareOutputDir(dir, "report.json");
    db = store::Store::Open((dir / "study.sqlite").string());
  }
  std::vector<Scored> scored;
  for (const GripperDesign& gripper : grippers) {
    const std::int64_t run =
        db ? db->BeginRun({"evaluate", example ? "built-in" : options.task,
                           example ? "built-in" : options.gripper, seed, settings.dump()})
           : 0;
    pipeline::Evaluation e = pipeline::Evaluate(task, gripper, eval, db.get(), run);
    const nlohmann::ordered_json summary = pipeline::RunSummaryJson(e);
    if (db) db->FinishRun(run, summary.dump());
    RunRow row = MakeRunRow(task.name, gripper.name, seed, e.metrics,
                            static_cast<std::int64_t>(e.episodes.size()), summary);
    scored.push_back({std::move(e), std::move(row), gripper, run});
  }
  PrintTable(task, scored, seed);
  if (db) WriteReports(dir, task, scored, settings, eval, options.replays, *db);
}

}  // namespace

void AddEvaluateCommand(CLI::App* app) {
  auto options = std::make_shared<EvaluateOptions>();
  CLI::App* cmd = app->add_subcommand(
      "evaluate",
      "Sample, simulate and score a gripper on a task: S, C, W, W20 (SPEC §2), or with "
      "--example the seven reference grippers on the built-in table scene");
  options->AddInputs(cmd, /*required=*/false);
  cmd->add_flag("--example", options->example,
                "the built-in table scene (nine cylinders, top approach within 45 deg) with "
                "the seven reference grippers; needs no files (default 500 samples)");
  cmd->add_flag("--example-scan", options->example_scan,
                "the built-in scanned cell (a real stereo scan of a table with a mug, "
                "../shared/data/clouds/, captured into a 5 mm OctoMap) with a cylinder beside "
                "the mug and the seven reference grippers (default 500 samples)");
  cmd->add_flag("--example-recorded", options->example_recorded,
                "one real Kinect frame of a cardboard box beside a laptop (data/tasks/"
                "recorded_box.yaml, run from the project's root): the box found in the scan, "
                "the seven reference jaws on a 250 mm, 100 N gripper (default 100 samples)");
  cmd->add_option("--approach", options->approach,
                  "planned: plan each approach inside the cone, targets without a path are "
                  "unreachable; straight: every target along its own approach axis "
                  "(default: the task's planning.enabled, true unless set)")
      ->check(CLI::IsMember({"planned", "straight"}));
  AddReplaysOption(cmd, &options->replays);
  cmd->callback([options] { RunEvaluate(*options); });
}

}  // namespace ge::app
