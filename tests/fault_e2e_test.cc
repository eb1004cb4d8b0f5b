// End-to-end faults: a study killed without warning at random points, a disk that fills up
// under it, and a store damaged before a resume. Whatever happens, nothing finished is lost
// and nothing half-written is reported as complete.

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <thread>

#include "background_tool.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "temp_files.h"
#include "tool_runner.h"

namespace ge {
namespace {

using testing::ExitCode;
using testing::ReadFile;
using testing::RunTool;
namespace fs = std::filesystem;

// 2 grippers x 1 task x 2 seeds: four evaluations, each finished (or not) on its own; 5
// perturbed copies a run, and the commands make no replays for report.html, since the store
// and the runs are what is checked here.
std::string SmallStudy(const testing::TempDir& dir) {
  const std::string data = std::string(GE_SOURCE_DIR) + "/data";
  return dir.Write("small.yaml", "name: small\ngrippers: [" + data + "/grippers/a_standard.yaml, " +
                                     data + "/grippers/c_flat.yaml]\ntasks: [" + data +
                                     "/tasks/table_cylinders.yaml]\nseeds: 2\noverrides: "
                                     "{samples: 30, robustness: 5}\n");
}

// The evaluations the store holds as complete (0 while there is no store).
int CompleteRuns(const std::string& store) {
  if (!fs::exists(store)) return 0;
  auto db = store::Store::Open(store, store::Store::Access::kReadOnly);
  int complete = 0;
  for (const store::RunRecord& r : db->Runs()) complete += r.status == store::RunStatus::kComplete;
  return complete;
}

// Runs the study whole into dir/whole: its metrics.csv, or "" if it failed.
std::string RunWhole(const testing::TempDir& dir, const std::string& study) {
  const testing::RunResult whole =
      RunTool("study " + study + " --replays 0 --quiet --out " + dir.Path("whole"));
  EXPECT_EQ(whole.exit_code, 0) << whole.output;
  return whole.exit_code == 0 ? ReadFile(dir.Path("whole/metrics.csv")) : "";
}

// What a finished folder must hold: the whole run's tables, and a report that parses.
void ExpectFinishedAsWhole(const std::string& out, const std::string& metrics) {
  EXPECT_EQ(ReadFile(out + "/metrics.csv"), metrics);
  EXPECT_TRUE(nlohmann::json::accept(ReadFile(out + "/report.json")));
}

TEST(FaultE2E, KilledAtTwelveRandomPointsNothingFinishedIsLost) {
  const testing::TempDir dir;
  const std::string study = SmallStudy(dir);
  const auto start = std::chrono::steady_clock::now();
  const std::string metrics = RunWhole(dir, study);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_FALSE(metrics.empty());

  // Kills at times drawn over half the whole run's length, each run resuming the last; once
  // a folder's study has finished, the next kills go to a fresh one. Twelve, not twenty: each
  // costs half a run on average, and under the sanitizers the test took two minutes.
  constexpr int kKills = 12;
  std::mt19937 rng(18);
  std::uniform_real_distribution<double> when(0.0, seconds / 2);
  int killed = 0, ended_first = 0, folders = 1, previous = 0;
  std::string out = dir.Path("out1"), counts;
  for (int i = 0; i < kKills; ++i) {
    const std::string log = dir.Path("log" + std::to_string(i));
    const pid_t pid =
        testing::StartTool("study " + study + " --replays 0 --quiet --out " + out, log);
    std::this_thread::sleep_for(std::chrono::duration<double>(when(rng)));
    kill(pid, SIGKILL);
    const int code = ExitCode(pid);
    ASSERT_TRUE(code == 0 || code == -SIGKILL) << code << ReadFile(log);
    (code == 0 ? ended_first : killed) += 1;
    EXPECT_EQ(testing::ProcessesLeft(out), 0) << "its worker processes outlived it";
    const int complete = CompleteRuns(out + "/study.sqlite");
    EXPECT_GE(complete, previous) << "kill " << i << " lost a finished evaluation";
    previous = complete;
    counts += " " + std::to_string(complete);
    if (fs::exists(out + "/report.json")) {
      EXPECT_EQ(complete, 4);
      ExpectFinishedAsWhole(out, metrics);
      out = dir.Path("out" + std::to_string(++folders));
      previous = 0;
      counts += " |";
    } else {
      EXPECT_EQ(code, -SIGKILL);
    }
  }
  std::printf(
      "%d kills: %d inside a run, %d after it had ended; %d folders; complete evaluations "
      "after each kill:%s\n",
      kKills, killed, ended_first, folders, counts.c_str());
  EXPECT_GE(killed, 9) << "too few kills landed inside a run to test anything";
  const testing::RunResult last = RunTool("study " + study + " --replays 0 --quiet --out " + out);
  ASSERT_EQ(last.exit_code, 0) << last.output;
  ExpectFinishedAsWhole(out, metrics);
}

// Runs the tool with writes limited to `max_bytes` per file (RLIMIT_FSIZE; the signal it
// would raise ignored, so a write past it fails with EFBIG as on a full quota).
testing::RunResult RunWithFileSizeLimit(const std::string& args, rlim_t max_bytes,
                                        const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{max_bytes, max_bytes};
    setrlimit(RLIMIT_FSIZE, &limit);
    const std::string command = std::string(GE_BINARY) + " " + args + " >" + log + " 2>&1";
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  testing::RunResult result;
  result.exit_code = ExitCode(pid);
  result.output = ReadFile(log);
  return result;
}

// The disk fills up part-way: the tool stops with exit 2 and says why, leaves no report,
// and once there is room again the same command finishes from the evaluations it had.
TEST(FaultE2E, AFullDiskStopsTheStudyWithExitTwoAndTheRerunFinishesIt) {
  const testing::TempDir dir;
  const std::string study = SmallStudy(dir);
  const std::string metrics = RunWhole(dir, study);
  ASSERT_FALSE(metrics.empty());
  const auto store_bytes = static_cast<rlim_t>(fs::file_size(dir.Path("whole/study.sqlite")));

  struct Fill {
    std::string name, out, message;
  };
  std::vector<Fill> fills;
  // Room for 4 times the finished store: its journal outgrows that part-way through.
  const std::string limited = dir.Path("limited");
  const testing::RunResult cut =
      RunWithFileSizeLimit("study " + study + " --replays 0 --quiet --out " + limited,
                           4 * store_bytes, dir.Path("limited.log"));
  fills.push_back({"file size limit", limited, "the store cannot be written or read"});
  EXPECT_EQ(cut.exit_code, 2) << cut.output;
  // A file system that is full (a small tmpfs, where this machine lets us mount one).
  const std::string disk = dir.Path("disk");
  fs::create_directories(disk);
  const std::string size = std::to_string(4 * store_bytes / 4096 * 4096);
  const bool mounted =
      std::system(("mount -t tmpfs -o size=" + size + " tmpfs " + disk + " 2>/dev/null").c_str()) ==
      0;
  if (mounted) {
    const testing::RunResult full =
        RunTool("study " + study + " --replays 0 --quiet --out " + disk + "/out");
    EXPECT_EQ(full.exit_code, 2) << full.output;
    EXPECT_NE(full.output.find("the disk is full"), std::string::npos) << full.output;
    fills.push_back({"full tmpfs", disk + "/out", "the disk is full"});
    ASSERT_EQ(std::system(("mount -o remount,size=64m " + disk).c_str()), 0);
  } else {
    std::printf("(no tmpfs can be mounted here: the full file system case is skipped)\n");
  }
  EXPECT_NE(cut.output.find("the store cannot be written or read"), std::string::npos)
      << cut.output;

  for (const Fill& f : fills) {
    SCOPED_TRACE(f.name);
    EXPECT_FALSE(fs::exists(f.out + "/report.json"));
    EXPECT_FALSE(fs::exists(f.out + "/metrics.csv"));
    const int kept = CompleteRuns(f.out + "/study.sqlite");
    EXPECT_GE(kept, 1) << "the space ran out before any evaluation finished";
    std::printf("%s: %d of 4 evaluations complete when the space ran out\n", f.name.c_str(), kept);
    const testing::RunResult again = RunTool("study " + study + " --replays 0 --out " + f.out);
    ASSERT_EQ(again.exit_code, 0) << again.output;
    EXPECT_NE(again.output.find("(" + std::to_string(kept) + " already complete)"),
              std::string::npos)
        << again.output;
    ExpectFinishedAsWhole(f.out, metrics);
  }
  if (mounted) {
    EXPECT_EQ(std::system(("umount " + disk).c_str()), 0);
  }
}

// A store cut short or overwritten in its middle before a resume: exit 2 naming the file,
// the damaged store left as it was for the user to look at, and no report written.
TEST(FaultE2E, ATruncatedOrCorruptStoreOnResumeIsTheUsersError) {
  const testing::TempDir dir;
  const std::string study = SmallStudy(dir);
  ASSERT_FALSE(RunWhole(dir, study).empty());
  const std::string good = ReadFile(dir.Path("whole/study.sqlite"));
  ASSERT_GT(good.size(), 64u * 1024);
  std::string corrupt = good;
  corrupt.replace(good.size() / 2, 8192, std::string(8192, '\x55'));
  const std::pair<std::string, std::string> damages[] = {
      {"truncated", good.substr(0, good.size() / 2)}, {"corrupt", corrupt}};
  for (const auto& [name, bytes] : damages) {
    SCOPED_TRACE(name);
    const std::string out = dir.Path(name);
    fs::create_directories(out);
    std::ofstream(out + "/study.sqlite", std::ios::binary) << bytes;
    for (const std::string& command :
         {"study " + study + " --replays 0 --quiet --out " + out, "report --replays 0 " + out}) {
      const testing::RunResult r = RunTool(command);
      EXPECT_EQ(r.exit_code, 2) << r.output;
      EXPECT_NE(r.output.find(out + "/study.sqlite: the store is damaged"), std::string::npos)
          << r.output;
      EXPECT_EQ(ReadFile(out + "/study.sqlite"), bytes);
      EXPECT_FALSE(fs::exists(out + "/report.json"));
    }
  }
}

}  // namespace
}  // namespace ge
