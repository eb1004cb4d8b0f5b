// End-to-end: `gripper-eval evaluate` on the built-in table scene and on a belt scene with
// a real part, on small N.

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "background_tool.h"
#include "gtest/gtest.h"
#include "temp_files.h"
#include "tool_runner.h"

namespace ge {
namespace {

using testing::ReadFile;
namespace fs = std::filesystem;

int RunCli(const std::string& args, std::string* output) {
  const testing::RunResult result = testing::RunTool(args);
  *output = result.output;
  return result.exit_code;
}

// gripper -> the columns of its metrics.csv row
std::map<std::string, std::vector<std::string>> ReadCsv(const std::string& path) {
  std::map<std::string, std::vector<std::string>> rows;
  std::istringstream in(ReadFile(path));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    rows[cells.at(1)] = cells;
  }
  return rows;
}

TEST(EvaluateExample, PrintsTheTableAndClumsyLosesToFlat) {
  testing::TempDir dir;
  std::string out;
  ASSERT_EQ(RunCli("evaluate --example --samples 100 --out " + dir.Path("ex"), &out), 0) << out;
  EXPECT_NE(out.find("g_clumsy"), std::string::npos);  // the table is printed
  const auto rows = ReadCsv(dir.Path("ex/metrics.csv"));
  ASSERT_EQ(rows.size(), 7u);
  const int kSuccess = 9;  // column of the success count
  EXPECT_LT(std::stoi(rows.at("g_clumsy")[kSuccess]), std::stoi(rows.at("c_flat")[kSuccess]));
  // The page's replays, one per verdict and jaw, each reproduces its stored verdict.
  const std::string page = ReadFile(dir.Path("ex/report.html"));
  EXPECT_NE(page.find("\"matches\":true"), std::string::npos);
  EXPECT_EQ(page.find("\"matches\":false"), std::string::npos);
  const nlohmann::json report = nlohmann::json::parse(ReadFile(dir.Path("ex/report.json")));
  ASSERT_EQ(report.size(), 7u);
  std::map<std::string, nlohmann::json> by_gripper;
  for (const auto& r : report) {
    EXPECT_GT(r["counts"]["episodes"].get<int>(), 0) << r["gripper"];
    EXPECT_TRUE(r.contains("W20"));
    by_gripper[r["gripper"]] = r;
  }
  // The jaws' own indices: flat jaw c (5 mm thick) bends past the 25 MPa limit at 50 N and
  // takes a quarter of the material of jaw a (25 mm).
  EXPECT_EQ(by_gripper.at("c_flat")["stress_index"], 0.0);
  EXPECT_GT(by_gripper.at("a_standard")["stress_index"].get<double>(), 0.9);
  EXPECT_NEAR(by_gripper.at("a_standard")["jaw"]["volume_cm3"].get<double>(), 100, 1e-6);
  EXPECT_NEAR(by_gripper.at("c_flat")["jaw"]["volume_cm3"].get<double>(), 25, 1e-6);
  // Robustness from 50 perturbed copies of the successes; Q by the default weights, 0 for the
  // jaw that breaks.
  for (const auto& [gripper, r] : by_gripper) {
    const double robustness = r["robustness"].get<double>();
    EXPECT_TRUE(robustness >= 0 && robustness <= 1) << gripper;
  }
  EXPECT_EQ(by_gripper.at("c_flat")["Q"], 0.0);
  EXPECT_GT(by_gripper.at("a_standard")["Q"].get<double>(), 0.2);
  // runs.csv: the study's per-run layout, every count, the same metrics as metrics.csv.
  const std::string runs_csv = ReadFile(dir.Path("ex/runs.csv"));
  EXPECT_EQ(runs_csv.rfind("task,gripper,seed,S,C,W,W20,draws,", 0), 0u) << runs_csv;
  EXPECT_NE(runs_csv.find(",stress_index,volume_index,robustness,alignment,Q\n"), std::string::npos)
      << runs_csv;
  const auto runs = ReadCsv(dir.Path("ex/runs.csv"));
  ASSERT_EQ(runs.size(), 7u);
  for (const auto& [gripper, cells] : rows) {
    const std::vector<std::string>& run = runs.at(gripper);
    EXPECT_EQ(std::vector<std::string>(run.begin(), run.begin() + 7),
              std::vector<std::string>(cells.begin(), cells.begin() + 7))
        << gripper;
  }
}

// One worker runs inline; two and four are forked processes, four more than this machine's
// cores. N = 150 gives 81 episodes of every kind (successes, interference, failures, 4
// unreachable), some 20 per worker at four.
TEST(EvaluateBelt, RotorCapSameForOneTwoAndFourWorkers) {
  testing::TempDir dir;
  const std::string args =
      "evaluate --task data/tasks/belt_rotorcap.yaml --gripper data/grippers/a_standard.yaml "
      "--samples 150 --replays 0 --out ";  // the runs are compared, not the pages
  for (const char* workers : {"1", "2", "4"}) {
    std::string out;
    ASSERT_EQ(RunCli(args + dir.Path(workers) + " --threads " + workers, &out), 0) << out;
  }
  EXPECT_EQ(ReadFile(dir.Path("1/metrics.csv")), ReadFile(dir.Path("2/metrics.csv")));
  EXPECT_EQ(ReadFile(dir.Path("1/metrics.csv")), ReadFile(dir.Path("4/metrics.csv")));
  EXPECT_EQ(ReadFile(dir.Path("1/runs.csv")), ReadFile(dir.Path("4/runs.csv")));
  const nlohmann::json report = nlohmann::json::parse(ReadFile(dir.Path("1/report.json")));
  EXPECT_EQ(report["gripper"], "a_standard");
  EXPECT_GT(report["counts"]["episodes"].get<int>(), 0);
  EXPECT_EQ(report["counts"]["episodes"].get<int>(),
            report["counts"]["filtered_targets"].get<int>());
  EXPECT_FALSE(report["S"].is_null());
  // Every target was planned: straight, planned or unreachable.
  const auto& approach = report["approach"];
  EXPECT_EQ(approach["straight"].get<int>() + approach["planned"].get<int>() +
                approach["unreachable"].get<int>(),
            report["counts"]["filtered_targets"].get<int>());
  EXPECT_GT(approach["straight"].get<int>(), 0);
}

// Under the low shelf, straight approaches cross the board; planned ones bend around it.
TEST(EvaluateShelf, PlannedApproachesReachWhatStraightOnesCannot) {
  testing::TempDir dir;
  const std::string args =
      "evaluate --task data/tasks/table_shelf.yaml --gripper data/grippers/c_flat.yaml "
      "--samples 120 --out ";
  std::string straight_out, planned_out;
  ASSERT_EQ(RunCli(args + dir.Path("straight") + " --approach straight", &straight_out), 0)
      << straight_out;
  ASSERT_EQ(RunCli(args + dir.Path("planned"), &planned_out), 0) << planned_out;
  const nlohmann::json straight = nlohmann::json::parse(ReadFile(dir.Path("straight/report.json")));
  const nlohmann::json planned = nlohmann::json::parse(ReadFile(dir.Path("planned/report.json")));
  EXPECT_EQ(straight["approach"]["straight"], straight["counts"]["filtered_targets"]);
  EXPECT_GT(planned["approach"]["planned"].get<int>(), 0);
  EXPECT_GT(planned["counts"]["success"].get<int>(), 2 * straight["counts"]["success"].get<int>());
  EXPECT_GT(planned["S"].get<double>(), straight["S"].get<double>());
}

// Killed without warning part-way through its episodes, then run again into the same
// folder: the interrupted store is replaced, not resumed beside the new one, and the results
// are those of an uninterrupted run. A finished folder is then refused and left alone.
TEST(EvaluateKilled, RerunReplacesTheLeftoversAndAFinishedFolderIsRefused) {
  testing::TempDir dir;
  const std::string args =
      "evaluate --task data/tasks/table_cylinders.yaml --gripper data/grippers/a_standard.yaml "
      "--samples 200 --replays 0 --out ";  // the runs are checked, not the page
  std::string out;
  ASSERT_EQ(RunCli(args + dir.Path("whole") + " --threads 2", &out), 0) << out;
  const std::int64_t episodes = testing::StoredEpisodes(dir.Path("whole/study.sqlite"));
  ASSERT_GT(episodes, 40);

  // One thread, so that the episodes come slowly enough to be caught part-way.
  const std::string killed = dir.Path("killed");
  const pid_t victim = testing::StartTool(args + killed + " --threads 1", dir.Path("k.log"));
  ASSERT_TRUE(testing::WaitForEpisodes(victim, killed + "/study.sqlite", 5))
      << "the evaluation ended before it could be killed";
  kill(victim, SIGKILL);
  ASSERT_EQ(testing::ExitCode(victim), -SIGKILL);
  // Provably mid-evaluation: some episodes are committed, not all, and no report.
  const std::int64_t stored = testing::StoredEpisodes(killed + "/study.sqlite");
  EXPECT_GE(stored, 5);
  ASSERT_LT(stored, episodes) << "the kill landed after the last episode";
  ASSERT_FALSE(fs::exists(killed + "/report.json"));
  // What a kill between the tables and the report would leave beside the store.
  std::ofstream(killed + "/metrics.csv") << "left by the killed run\n";

  ASSERT_EQ(RunCli(args + killed + " --threads 2", &out), 0) << out;
  EXPECT_EQ(ReadFile(killed + "/metrics.csv"), ReadFile(dir.Path("whole/metrics.csv")));
  EXPECT_EQ(ReadFile(killed + "/runs.csv"), ReadFile(dir.Path("whole/runs.csv")));
  // One run with every episode once: the killed run's store did not survive into this one.
  auto db = store::Store::Open(killed + "/study.sqlite");
  ASSERT_EQ(db->Runs().size(), 1u);
  EXPECT_EQ(static_cast<std::int64_t>(db->ReadEpisodes(db->Runs()[0].id).size()), episodes);
  db.reset();

  const std::string store_bytes = ReadFile(killed + "/study.sqlite");
  const std::string report = ReadFile(killed + "/report.json");
  EXPECT_EQ(RunCli(args + killed, &out), 2) << out;
  EXPECT_NE(
      out.find(killed + ": --out already holds a finished run (report.json); choose another folder "
                        "or remove it"),
      std::string::npos)
      << out;
  EXPECT_EQ(ReadFile(killed + "/study.sqlite"), store_bytes);
  EXPECT_EQ(ReadFile(killed + "/report.json"), report);
}

TEST(EvaluateBadInput, ExampleTakesNoFiles) {
  std::string out;
  EXPECT_EQ(RunCli("evaluate --example --task x.yaml", &out), 2);
  EXPECT_NE(out.find("--example"), std::string::npos) << out;
}

}  // namespace
}  // namespace ge
