// `gripper-eval optimize`: the best parametric jaw for a task, searched with NLopt from a
// start design over a design space; resumable, with the jaw to print at the end.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "chart.h"
#include "commands.h"
#include "ge/core/content_cache.h"
#include "ge/core/design_space.h"
#include "ge/core/gripper_file.h"
#include "ge/core/mesh_io.h"
#include "ge/core/parallel.h"
#include "ge/pipeline/optimize.h"
#include "ge/store/store.h"
#include "jaw_picture.h"
#include "optimize_report.h"
#include "output.h"
#include "run_options.h"
#include "stop_signal.h"

namespace ge::app {
namespace {

namespace fs = std::filesystem;

struct OptimizeCliOptions {
  std::string task;
  std::string start;
  std::string space;
  std::string out;
  int budget{0};  // 0: the space file's
  std::string algorithm;
  std::int64_t seed{0};
  int threads{0};
};

// One line per candidate: its number, Q or why it is out, the best so far.
void PrintCandidate(const pipeline::Candidate& c, const DesignSpace& space, double* best) {
  std::string x;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    char value[64];
    std::snprintf(value, sizeof value, "%s%s %.4g", i ? ", " : "", space.parameters[i].name.c_str(),
                  c.x[i]);
    x += value;
  }
  std::string verdict;
  if (!c.problem.empty()) {
    verdict = "invalid: " + c.problem;
  } else if (!c.violated.empty()) {
    verdict = "misses " + c.violated.front();
  } else {
    char q[48];
    std::snprintf(q, sizeof q, "Q %.4f", c.objective);
    verdict = q;
    *best = std::max(*best, c.objective);
  }
  std::printf("%4d  %-40s best %.4f%s  [%s]\n", c.index, verdict.c_str(), *best,
              c.resumed ? "  (stored)" : "", x.c_str());
  std::fflush(stdout);
}

void RunOptimize(const OptimizeCliOptions& options) {
  RunOptions run;
  run.task = options.task;
  const TaskSpec task = run.LoadTask();
  const GripperDesign start = LoadGripperFile(options.start);
  DesignSpace space = LoadDesignSpace(options.space);
  if (options.budget > 0) space.budget = options.budget;
  if (!options.algorithm.empty()) space.algorithm = options.algorithm;
  const int threads = options.threads > 0 ? options.threads : HardwareThreads();
  FillBins(task, space.seeds, threads);
  const fs::path dir = MakeOutputDir(options.out);
  const std::unique_ptr<store::Store> db = store::Store::Open((dir / "study.sqlite").string());

  std::printf("%s from %s: %zu parameters, %s, budget %d, N = %lld on %zu seeds\n",
              task.name.c_str(), start.name.c_str(), space.parameters.size(),
              space.algorithm.c_str(), space.budget,
              static_cast<long long>(space.samples.value_or(task.sampling.n)), space.seeds.size());
  InstallStopHandlers();
  double best = 0;
  pipeline::OptimizeOptions search;
  search.threads = threads;
  search.cache_dir = DefaultCacheDir();
  search.seed = static_cast<std::uint64_t>(options.seed);
  search.stop = &StopRequested();
  search.on_candidate = [&](const pipeline::Candidate& c) { PrintCandidate(c, space, &best); };
  const pipeline::OptimizeResult result = pipeline::Optimize(task, start, space, search, db.get());
  if (!result.complete) {
    std::fprintf(stderr,
                 "stopped after %zu evaluations; every finished one is in %s.\nto resume, run "
                 "the same command again\n",
                 result.candidates.size(), (dir / "study.sqlite").c_str());
    throw ExitRequest(StopExitCode());
  }
  WriteSearchReports(*db, dir);
  std::printf("%s after %zu evaluations\n", result.ended.c_str(), result.candidates.size());
  if (!result.best) {
    std::printf("no design met the constraints: no best.yaml -> %s\n",
                (dir / "report.json").c_str());
    return;
  }
  const pipeline::Candidate& c = result.candidates[*result.best];
  for (const pipeline::Compared& other : result.compared) {
    char q[32] = "-";
    if (other.quality) std::snprintf(q, sizeof q, "%.4f", *other.quality);
    std::printf("  against %-20s Q %s%s\n", other.name.c_str(), q,
                other.resumed ? "  (stored)" : "");
  }
  const TriangleMesh jaw = JawMesh(c.design);
  WriteFileAtomically(dir / "best_jaw.stl", BinaryStl(jaw, 1000));
  chart::SavePng(JawPicture(jaw, "jaw of " + c.design.name), dir / "best_jaw.png");
  WriteFileAtomically(dir / "best.yaml", GripperFileText(c.design));
  std::printf("best: evaluation %d, Q %.4f -> %s, %s (and .png), %s\n", c.index, c.objective,
              (dir / "best.yaml").c_str(), (dir / "best_jaw.stl").c_str(),
              (dir / "report.json").c_str());
}

}  // namespace

void AddOptimizeCommand(CLI::App* app) {
  auto options = std::make_shared<OptimizeCliOptions>();
  CLI::App* cmd = app->add_subcommand(
      "optimize",
      "Search the parametric jaw for the best Q on a task (NLopt; resumable: run it again after "
      "a stop)");
  cmd->add_option("--task", options->task, "task file (YAML)")->required();
  cmd->add_option("--start", options->start, "the gripper to start from (YAML)")->required();
  cmd->add_option("--space", options->space, "design space file (YAML)")->required();
  cmd->add_option("--out", options->out, "output folder (holds study.sqlite)")->required();
  cmd->add_option("--budget", options->budget, "evaluations (default: the space file's)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--algorithm", options->algorithm, "the space file's, unless given")
      ->check(CLI::IsMember({"bobyqa", "neldermead", "cobyla", "direct", "crs"}));
  cmd->add_option("--seed", options->seed, "the global algorithms' random draws (default 0)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", options->threads,
                  "workers: sampling threads, episode processes (default: all cores)")
      ->check(CLI::PositiveNumber);
  cmd->callback([options] { RunOptimize(*options); });
}

}  // namespace ge::app
