// End-to-end: `gripper-eval optimize` on the table scene with a small budget, killed and
// resumed, and refusing bad design-space files.

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "background_tool.h"
#include "gtest/gtest.h"
#include "temp_files.h"
#include "tool_runner.h"

namespace ge {
namespace {

using testing::ReadFile;
namespace fs = std::filesystem;

// Two parameters, six evaluations of N = 40 on one seed, then the flat jaw on it: a search
// of some 15 s.
const std::string kSpace =
    "parameters:\n"
    "  jaw.depth: {min_mm: 10, max_mm: 30}\n"
    "  jaw.length: {min_mm: 60, max_mm: 120}\n"
    "samples: 40\n"
    "seeds: 1\n"
    "budget: 6\n"
    "compare: [" GE_SOURCE_DIR "/data/grippers/c_flat.yaml]\n";

// The table's cylinder alone, with 10 perturbed copies instead of 50: the search, not the
// indices, is under test, and this keeps it quick under the sanitizers.
const std::string kTask =
    "name: lone_cylinder\n"
    "object: " GE_SOURCE_DIR
    "/data/objects/cylinder.yaml\n"
    "environment: {planes: [{normal: [0, 0, 1], offset: 0}]}\n"
    "approach: {direction: [0, 0, -1], cone_deg: 45}\n"
    "robustness: {n: 10}\n"
    "seed: 1\n";

std::string Args(const testing::TempDir& dir, const std::string& space, const std::string& out) {
  return "optimize --task " + dir.Write("task.yaml", kTask) +
         " --start data/grippers/a_standard.yaml --space " + space + " --out " + out;
}

// Complete runs in the store so far (0 while it does not exist yet).
std::size_t CompleteRuns(const std::string& path) {
  if (!fs::exists(path)) return 0;
  try {
    auto db = store::Store::Open(path, store::Store::Access::kReadOnly);
    std::size_t n = 0;
    for (const store::RunRecord& r : db->Runs()) n += r.status == store::RunStatus::kComplete;
    return n;
  } catch (const std::exception&) {
    return 0;  // the schema is being created
  }
}

TEST(OptimizeKilled, ARerunEndsWithTheDesignOfAnUninterruptedSearch) {
  testing::TempDir dir;
  const std::string space = dir.Write("space.yaml", kSpace);
  const testing::RunResult whole =
      testing::RunTool(Args(dir, space, dir.Path("whole")) + " --threads 2");
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  EXPECT_NE(whole.output.find("the budget was spent after 6 evaluations"), std::string::npos)
      << whole.output;
  const nlohmann::json report = nlohmann::json::parse(ReadFile(dir.Path("whole/report.json")));
  ASSERT_EQ(report["candidates"].size(), 6u);
  EXPECT_TRUE(report["best"]["feasible"].get<bool>());
  EXPECT_GT(report["best"]["indices"]["Q"].get<double>(), 0);
  EXPECT_TRUE(fs::exists(dir.Path("whole/plots/convergence.png")));
  EXPECT_GT(fs::file_size(dir.Path("whole/best_jaw.stl")), 84u);  // header and count, then facets
  // The flat jaw beside the best design: it breaks (stress index 0), so its Q is 0.
  ASSERT_EQ(report["compared"].size(), 1u);
  EXPECT_EQ(report["compared"][0]["name"], "c_flat");
  EXPECT_EQ(report["compared"][0]["indices"]["Q"], 0.0);
  EXPECT_TRUE(fs::exists(dir.Path("whole/plots/compare.png")));
  // `report` redraws the search's reports from its store alone.
  const std::string csv = ReadFile(dir.Path("whole/optimize.csv"));
  fs::remove(dir.Path("whole/optimize.csv"));
  const testing::RunResult report_run = testing::RunTool("report " + dir.Path("whole"));
  ASSERT_EQ(report_run.exit_code, 0) << report_run.output;
  EXPECT_EQ(ReadFile(dir.Path("whole/optimize.csv")), csv);

  // One thread, killed once some candidates are in and before the last.
  const std::string killed = dir.Path("killed");
  const pid_t victim =
      testing::StartTool(Args(dir, space, killed) + " --threads 1", dir.Path("k.log"));
  bool caught = false;
  for (int i = 0; i < 2400 && !caught; ++i) {
    if (waitpid(victim, nullptr, WNOHANG) == victim) break;
    caught = CompleteRuns(killed + "/study.sqlite") >= 2;
    if (!caught) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(caught) << "the search ended before it could be killed";
  kill(victim, SIGKILL);
  ASSERT_EQ(testing::ExitCode(victim), -SIGKILL);
  ASSERT_FALSE(fs::exists(killed + "/best.yaml"));

  const testing::RunResult resumed = testing::RunTool(Args(dir, space, killed) + " --threads 2");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("(stored)"), std::string::npos) << resumed.output;
  EXPECT_EQ(ReadFile(killed + "/best.yaml"), ReadFile(dir.Path("whole/best.yaml")));
  EXPECT_EQ(ReadFile(killed + "/optimize.csv"), ReadFile(dir.Path("whole/optimize.csv")));
  EXPECT_EQ(ReadFile(killed + "/compare.csv"), ReadFile(dir.Path("whole/compare.csv")));
}

struct BadSpace {
  const char* body;
  const char* message;
};

class OptimizeBadSpace : public ::testing::TestWithParam<BadSpace> {};

TEST_P(OptimizeBadSpace, ExitsTwoNamingTheFileAndTheLine) {
  testing::TempDir dir;
  const std::string space = dir.Write("space.yaml", GetParam().body);
  const testing::RunResult r = testing::RunTool(Args(dir, space, dir.Path("out")));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(space + ":"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(GetParam().message), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.Path("out/study.sqlite")));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, OptimizeBadSpace,
    ::testing::Values(
        BadSpace{"parameters:\n  jaw.lenght: {min_mm: 60, max_mm: 120}\n", "jaw.lenght"},
        BadSpace{"parameters:\n  jaw.length: {min_mm: 60, max_mm: 60}\n", "jaw.length"},
        BadSpace{"parameters:\n  jaw.length: {min_mm: 90, max_mm: 60}\n", "jaw.length"},
        BadSpace{"parameters:\n  jaw.depth: {min_mm: 10, max_mm: 30}\nobjective: {stress: -1}\n",
                 "stress"},
        BadSpace{"parameters:\n  jaw.depth: {min_mm: 10, max_mm: 30}\nalgorithm: simplex\n",
                 "simplex"}));

}  // namespace
}  // namespace ge
