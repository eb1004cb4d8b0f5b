// End-to-end: `gripper-eval study`, `merge` and `report` on a small study (2 grippers x 1
// task x 2 seeds, small N): run whole, as 2 shards merged, and killed then resumed.

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "background_tool.h"
#include "gtest/gtest.h"
#include "read_only_files.h"
#include "temp_files.h"
#include "tool_runner.h"

namespace ge {
namespace {

using testing::ExitCode;
using testing::ProcessesLeft;
using testing::ReadFile;
using testing::RunTool;
using testing::StartTool;
using testing::StoredEpisodes;
using testing::WaitForEpisodes;
namespace fs = std::filesystem;

// 2 grippers x 1 task x 2 seeds, 5 perturbed copies a run, no replays in report.html (the
// runs are what is checked; report_e2e_test.cc checks the page).
std::string SmallStudy(const testing::TempDir& dir, int samples) {
  const std::string data = std::string(GE_SOURCE_DIR) + "/data";
  return dir.Write("small.yaml",
                   "name: small\ngrippers: [" + data + "/grippers/a_standard.yaml, " + data +
                       "/grippers/c_flat.yaml]\ntasks: [" + data +
                       "/tasks/table_cylinders.yaml]\nseeds: 2\noverrides: {samples: " +
                       std::to_string(samples) + ", robustness: 5}\n");
}

TEST(StudyE2E, WholeShardedAndResumedGiveTheSameMetrics) {
  const testing::TempDir dir;
  const std::string study = SmallStudy(dir, 60);
  const testing::RunResult whole =
      RunTool("study " + study + " --replays 0 --out " + dir.Path("whole"));
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  EXPECT_NE(whole.output.find("4 of 4 evaluations in the store"), std::string::npos);
  const std::string metrics = ReadFile(dir.Path("whole/metrics.csv"));
  ASSERT_EQ(std::count(metrics.begin(), metrics.end(), '\n'), 3);  // header + 2 grippers
  for (const char* plot : {"plots/table_cylinders.png", "plots/table_cylinders_repeats.png"}) {
    EXPECT_GT(fs::file_size(dir.Path(std::string("whole/") + plot)), 10'000u) << plot;
  }

  // Two shards at once, one thread each, as on two cluster nodes.
  const pid_t first =
      StartTool("study " + study + " --replays 0 --threads 1 --shard 1/2 --out " + dir.Path("s1"),
                dir.Path("s1.log"));
  const pid_t second =
      StartTool("study " + study + " --replays 0 --threads 1 --shard 2/2 --out " + dir.Path("s2"),
                dir.Path("s2.log"));
  ASSERT_EQ(ExitCode(first), 0) << ReadFile(dir.Path("s1.log"));
  ASSERT_EQ(ExitCode(second), 0) << ReadFile(dir.Path("s2.log"));
  EXPECT_NE(ReadFile(dir.Path("s1.log")).find("2 of 4 evaluations in the store"),
            std::string::npos);
  // Merged from read-only shards (as from another user's folders), which stay as they were.
  const std::string shard_bytes = ReadFile(dir.Path("s1/study.sqlite"));
  testing::RunResult merged;
  {
    const testing::ReadOnlyFiles frozen(
        {dir.Path("s1/study.sqlite"), dir.Path("s1"), dir.Path("s2/study.sqlite"), dir.Path("s2")});
    if (!frozen.ok()) std::printf("(the shards stay writable: this user ignores file modes)\n");
    merged = RunTool("merge --replays 0 " + dir.Path("s1") + " " + dir.Path("s2") + " --out " +
                     dir.Path("merged"));
  }
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  EXPECT_EQ(ReadFile(dir.Path("s1/study.sqlite")), shard_bytes);
  EXPECT_FALSE(fs::exists(dir.Path("s1/study.sqlite-shm")));
  EXPECT_EQ(ReadFile(dir.Path("merged/metrics.csv")), metrics);
  EXPECT_EQ(ReadFile(dir.Path("merged/runs.csv")), ReadFile(dir.Path("whole/runs.csv")));

  // Killed without warning once some episodes are stored, then run again.
  const std::string resumed = dir.Path("resumed");
  const pid_t victim =
      StartTool("study " + study + " --replays 0 --out " + resumed, dir.Path("r.log"));
  ASSERT_TRUE(WaitForEpisodes(victim, resumed + "/study.sqlite", 60))
      << "the study ended before it could be killed";
  kill(victim, SIGKILL);
  EXPECT_EQ(ExitCode(victim), -SIGKILL);
  EXPECT_EQ(ProcessesLeft(resumed), 0) << "its worker processes outlived it";
  // Provably mid-study: fewer episodes committed than the whole study has.
  ASSERT_LT(StoredEpisodes(resumed + "/study.sqlite"),
            StoredEpisodes(dir.Path("whole/study.sqlite")))
      << "the kill landed after the last episode";
  EXPECT_FALSE(fs::exists(resumed + "/report.json"));
  const testing::RunResult again = RunTool("study " + study + " --replays 0 --out " + resumed);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(ReadFile(resumed + "/metrics.csv"), metrics);

  // The reports come back from the store alone.
  fs::remove_all(resumed + "/plots");
  fs::remove(resumed + "/metrics.csv");
  fs::remove(resumed + "/report.json");
  const testing::RunResult report = RunTool("report --replays 0 " + resumed);
  ASSERT_EQ(report.exit_code, 0) << report.output;
  EXPECT_EQ(ReadFile(resumed + "/metrics.csv"), metrics);
  EXPECT_TRUE(fs::exists(resumed + "/plots/table_cylinders.png"));
  EXPECT_TRUE(fs::exists(resumed + "/report.json"));

  // A complete study run again redoes nothing.
  const testing::RunResult done =
      RunTool("study " + study + " --replays 0 --quiet --out " + resumed);
  ASSERT_EQ(done.exit_code, 0) << done.output;
  EXPECT_NE(done.output.find("4 evaluations (4 already complete)"), std::string::npos)
      << done.output;
}

TEST(StudyE2E, SigtermStopsWithinASecondAndSaysHowToResume) {
  const testing::TempDir dir;
  const std::string store = dir.Path("out/study.sqlite");
  const pid_t pid = StartTool(
      "study " + SmallStudy(dir, 200) + " --replays 0 --out " + dir.Path("out"), dir.Path("log"));
  ASSERT_TRUE(WaitForEpisodes(pid, store, 5));
  const auto sent = std::chrono::steady_clock::now();
  kill(pid, SIGTERM);
  EXPECT_EQ(ExitCode(pid), 128 + SIGTERM);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  EXPECT_LT(seconds, 1.0);
  EXPECT_EQ(ProcessesLeft(dir.Path("out")), 0) << "its worker processes outlived it";
  EXPECT_NE(ReadFile(dir.Path("log")).find("to resume, run the same command again"),
            std::string::npos)
      << ReadFile(dir.Path("log"));
  EXPECT_FALSE(fs::exists(dir.Path("out/report.json")));
  EXPECT_GE(StoredEpisodes(store), 5);
}

struct BadStudyCase {
  const char* name;
  const char* study_body;  // $DATA is the project's data folder
  const char* options;
  const char* message;
};

TEST(StudyE2E, BadStudiesExitTwoAndTouchNothing) {
  const testing::TempDir dir;
  const std::string data = std::string(GE_SOURCE_DIR) + "/data";
  const BadStudyCase cases[] = {
      {"unknown gripper",
       "grippers: [$DATA/grippers/nope.yaml]\ntasks: [$DATA/tasks/table_cylinders.yaml]\nseeds: "
       "1\n",
       "", "grippers[0] ($DATA/grippers/nope.yaml) must name an existing file"},
      {"zero seeds",
       "grippers: [$DATA/grippers/a_standard.yaml]\ntasks: "
       "[$DATA/tasks/table_cylinders.yaml]\nseeds: 0\n",
       "", ":3:8: seeds (0) must be a count from 1 to 100000"},
      {"shard 3/2",
       "grippers: [$DATA/grippers/a_standard.yaml]\ntasks: "
       "[$DATA/tasks/table_cylinders.yaml]\nseeds: 1\n",
       "--shard 3/2", "--shard (3/2) must be K/N with 1 <= K <= N"}};
  for (const BadStudyCase& c : cases) {
    SCOPED_TRACE(c.name);
    std::string body = c.study_body, message = c.message;
    for (std::string* text : {&body, &message}) {
      for (std::size_t at = text->find("$DATA"); at != std::string::npos;
           at = text->find("$DATA")) {
        text->replace(at, 5, data);
      }
    }
    const std::string study = dir.Write("bad.yaml", body);
    const testing::RunResult r =
        RunTool("study " + study + " --replays 0 " + c.options + " --out " + dir.Path("out"));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir.Path("out")));
  }

  // A store of another study is refused, and left as it was.
  const std::string small = SmallStudy(dir, 20);
  const testing::RunResult first =
      RunTool("study " + small + " --replays 0 --quiet --out " + dir.Path("s"));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::string bytes = ReadFile(dir.Path("s/study.sqlite"));
  const std::string report = ReadFile(dir.Path("s/report.json"));
  std::string text = ReadFile(small);
  text.replace(text.find("seeds: 2"), 8, "seeds: 3");
  const std::string more_seeds = dir.Write("more.yaml", text);
  const testing::RunResult r =
      RunTool("study " + more_seeds + " --replays 0 --out " + dir.Path("s"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(dir.Path("s/study.sqlite") +
                          ": holds another study ('small'; differs in: seeds)"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(ReadFile(dir.Path("s/study.sqlite")), bytes);
  EXPECT_EQ(ReadFile(dir.Path("s/report.json")), report);
}

}  // namespace
}  // namespace ge
