#include "ge/store/store.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <thread>

#include "ge/core/error.h"
#include "read_only_files.h"

namespace ge::store {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::ThrowsMessage;

constexpr double kPoseTolerance = 1e-12;

const RunInfo kRun{"evaluate", "tasks/belt.yaml", "grippers/a.yaml", 42, R"({"n": 10000})"};

// n grasps with ids 1, 3, 5, …; random contacts and rotations, plus the identity and a
// half turn (quaternion w = 0) so that both ends of the w >= 0 convention are covered.
std::vector<GraspRecord> MakeGrasps(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  const auto random_vector = [&] { return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)); };
  std::vector<GraspRecord> grasps(n);
  for (int i = 0; i < n; ++i) {
    GraspRecord& g = grasps[i];
    g.id = 2 * i + 1;
    g.p_O1 = 0.05 * random_vector();
    g.p_O2 = 0.05 * random_vector();
    g.n_O1 = random_vector().normalized();
    g.n_O2 = random_vector().normalized();
    g.width = (g.p_O1 - g.p_O2).norm();
    Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
    if (i == 0) q = Eigen::Quaterniond::Identity();
    if (i == 1) q = Eigen::AngleAxisd(EIGEN_PI, Eigen::Vector3d(1, 2, 3).normalized());
    g.X_OG.linear() = q.normalized().toRotationMatrix();
    g.X_OG.translation() = 0.1 * random_vector();
  }
  return grasps;
}

void ExpectSameGrasps(const std::vector<GraspRecord>& actual,
                      const std::vector<GraspRecord>& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < actual.size(); ++i) {
    const GraspRecord& a = actual[i];
    const GraspRecord& e = expected[i];
    SCOPED_TRACE("grasp " + std::to_string(e.id));
    EXPECT_EQ(a.id, e.id);
    EXPECT_EQ(a.p_O1, e.p_O1);
    EXPECT_EQ(a.n_O1, e.n_O1);
    EXPECT_EQ(a.p_O2, e.p_O2);
    EXPECT_EQ(a.n_O2, e.n_O2);
    EXPECT_EQ(a.width, e.width);
    EXPECT_LE((a.X_OG.matrix() - e.X_OG.matrix()).cwiseAbs().maxCoeff(), kPoseTolerance);
  }
}

MATCHER_P2(IsStage, name, count, "") { return arg.name == name && arg.count == count; }

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Overwrites a big-endian 32-bit field of the SQLite header (user_version is at byte 60,
// application_id at 68), making the file look like another application's or version's.
void PatchHeader(const std::string& path, int offset, std::uint32_t value) {
  std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
  file.seekp(offset);
  for (int shift = 24; shift >= 0; shift -= 8) file.put(static_cast<char>(value >> shift));
  ASSERT_TRUE(file.good());
}

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string dir = ::testing::TempDir() + "ge_store_XXXXXX";
    ASSERT_NE(mkdtemp(dir.data()), nullptr);
    dir_ = dir;
    path_ = (dir_ / "study.sqlite").string();
  }
  void TearDown() override {
    std::filesystem::remove_all(dir_);
    std::filesystem::remove_all(dir_.string() + "_copy");
  }

  // A store of one run with one episode, then taken back to an older layout by `sql`, run
  // by SQLite itself; the test then opens it as that version's store.
  void WriteOldStore(const std::string& sql) {
    {
      auto store = Store::Open(path_);
      const std::int64_t run = store->BeginRun(kRun);
      store->AppendEpisodes(run, {{4, Outcome::kSuccess, FailureReason::kNone, 0.1, 0, 0, {}}});
    }
    std::unique_ptr<sqlite3, decltype(&sqlite3_close)> db(nullptr, sqlite3_close);
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(path_.c_str(), &raw), SQLITE_OK);
    db.reset(raw);
    ASSERT_EQ(sqlite3_exec(db.get(), sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
        << sqlite3_errmsg(db.get());
  }

  std::filesystem::path dir_;
  std::string path_;
};

TEST_F(StoreTest, RoundTripsGraspsInIdOrder) {
  const std::vector<GraspRecord> grasps = MakeGrasps(200, 1);
  std::vector<GraspRecord> shuffled = grasps;
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937_64(2));
  auto store = Store::Open(path_);
  const std::int64_t run = store->BeginRun(kRun);
  store->WriteGraspStage(run, "samples", shuffled, 1.5);

  ExpectSameGrasps(store->ReadGrasps(run, "samples"), grasps);
  EXPECT_THAT(store->ReadGrasps(run, "targets"), IsEmpty());
  const std::vector<StageInfo> stages = store->Stages(run);
  ASSERT_THAT(stages, ElementsAre(IsStage("samples", 200)));
  EXPECT_EQ(stages[0].seconds, 1.5);
}

TEST_F(StoreTest, RoundTripsEveryOutcomeAndReason) {
  // Every value the core types define, so that a new outcome or reason is round-tripped too.
  std::vector<EpisodeRecord> episodes;
  for (Outcome outcome : kAllOutcomes) {
    for (FailureReason reason : kAllFailureReasons) {
      const auto id = static_cast<std::int64_t>(episodes.size());
      const auto x = static_cast<double>(id);
      // Every other one with an end pose: a never-simulated target has none.
      std::optional<PoseRecord> end;
      if (id % 2 == 1) end = PoseRecord{{x, -x, 0.5}, {0.5, 0.5, -0.5, 0.5}};
      episodes.push_back({id, outcome, reason, 0.01 * x, 0.5 + x, 1e-3 * x, end});
    }
  }
  episodes[3].epsilon = std::numeric_limits<double>::quiet_NaN();  // blown-up physics
  auto store = Store::Open(path_);
  const std::int64_t run = store->BeginRun(kRun);
  store->AppendEpisodes(run, std::vector<EpisodeRecord>(episodes.begin(), episodes.begin() + 5));
  store->AppendEpisodes(run, std::vector<EpisodeRecord>(episodes.begin() + 5, episodes.end()));
  EXPECT_THAT(store->Stages(run), IsEmpty());
  store->FinishEpisodes(run, 2.0);

  const std::vector<EpisodeRecord> read = store->ReadEpisodes(run);
  ASSERT_EQ(read.size(), episodes.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    SCOPED_TRACE("episode " + std::to_string(i));
    EXPECT_EQ(read[i].grasp_id, episodes[i].grasp_id);
    EXPECT_EQ(read[i].outcome, episodes[i].outcome);
    EXPECT_EQ(read[i].reason, episodes[i].reason);
    if (i == 3) {
      EXPECT_TRUE(std::isnan(read[i].epsilon));
    } else {
      EXPECT_EQ(read[i].epsilon, episodes[i].epsilon);
    }
    EXPECT_EQ(read[i].interference, episodes[i].interference);
    EXPECT_EQ(read[i].slip, episodes[i].slip);
    ASSERT_EQ(read[i].X_GO_end.has_value(), episodes[i].X_GO_end.has_value());
    if (read[i].X_GO_end) {
      EXPECT_EQ(read[i].X_GO_end->t, episodes[i].X_GO_end->t);
      EXPECT_EQ(read[i].X_GO_end->q, episodes[i].X_GO_end->q);
    }
  }
  EXPECT_THAT(store->Stages(run), ElementsAre(IsStage("episodes", 36)));  // 4 outcomes x 9 reasons
}

TEST_F(StoreTest, WritesTenThousandGrasps) {
  const std::vector<GraspRecord> grasps = MakeGrasps(10'000, 3);
  auto store = Store::Open(path_);
  const std::int64_t run = store->BeginRun(kRun);
  const std::clock_t cpu_start = std::clock();
  const auto start = std::chrono::steady_clock::now();
  store->WriteGraspStage(run, "samples", grasps, 0);
  const std::chrono::duration<double, std::milli> elapsed =
      std::chrono::steady_clock::now() - start;
  const double cpu_ms = 1000.0 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  // Reported, not asserted: wall time depends on the machine and its load.
  std::cout << "[ timing ] 10000 grasps written in " << elapsed.count() << " ms (" << cpu_ms
            << " ms CPU)\n";
  RecordProperty("write_10000_grasps_ms", std::to_string(elapsed.count()));
  EXPECT_EQ(store->ReadGrasps(run, "samples").size(), 10'000u);
}

TEST_F(StoreTest, SecondWriteOfAStageThrowsAndKeepsTheFirst) {
  const std::vector<GraspRecord> first = MakeGrasps(100, 4);
  auto store = Store::Open(path_);
  const std::int64_t run = store->BeginRun(kRun);
  store->WriteGraspStage(run, "targets", first, 1.0);

  EXPECT_THAT([&] { store->WriteGraspStage(run, "targets", MakeGrasps(300, 5), 2.0); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr(path_ + ": writing stage 'targets' of run 1: "),
                        HasSubstr("UNIQUE constraint failed: stages.run_id, stages.name"))));
  ExpectSameGrasps(store->ReadGrasps(run, "targets"), first);
  EXPECT_THAT(store->Stages(run), ElementsAre(IsStage("targets", 100)));
}

TEST_F(StoreTest, WriteFailingHalfwayLeavesNoTrace) {
  std::vector<GraspRecord> grasps = MakeGrasps(1000, 6);
  grasps.push_back(grasps[500]);  // a duplicate id fails the insert after 1000 rows
  auto store = Store::Open(path_);
  const std::int64_t run = store->BeginRun(kRun);

  EXPECT_THAT([&] { store->WriteGraspStage(run, "samples", grasps, 1.0); },
              ThrowsMessage<std::runtime_error>(HasSubstr("UNIQUE constraint failed: grasps")));
  EXPECT_THAT(store->Stages(run), IsEmpty());
  EXPECT_THAT(store->ReadGrasps(run, "samples"), IsEmpty());

  grasps.pop_back();
  store->WriteGraspStage(run, "samples", grasps, 1.0);
  EXPECT_THAT(store->Stages(run), ElementsAre(IsStage("samples", 1000)));
}

// A writer killed with SIGKILL in the middle of a large stage: after reopening, the stage
// it had committed is whole and the one it was writing is absent.
TEST_F(StoreTest, KilledWriterLeavesNoPartialStage) {
  int pipe_fds[2];
  ASSERT_EQ(pipe(pipe_fds), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(pipe_fds[0]);
    try {
      auto store = Store::Open(path_);
      const std::int64_t run = store->BeginRun(kRun);
      store->WriteGraspStage(run, "samples", MakeGrasps(1000, 7), 1.0);
      const std::vector<GraspRecord> big = MakeGrasps(200'000, 8);  // ~1 s to write
      if (write(pipe_fds[1], &run, sizeof(run)) != sizeof(run)) _exit(2);
      store->WriteGraspStage(run, "targets", big, 1.0);
    } catch (...) {
      _exit(3);
    }
    _exit(0);  // finished before the kill: the test did not interrupt a write
  }
  close(pipe_fds[1]);
  std::int64_t run = 0;
  ASSERT_EQ(read(pipe_fds[0], &run, sizeof(run)), static_cast<ssize_t>(sizeof(run)));
  close(pipe_fds[0]);
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;

  auto store = Store::Open(path_);
  EXPECT_EQ(store->Status(run), RunStatus::kRunning);
  EXPECT_THAT(store->Stages(run), ElementsAre(IsStage("samples", 1000)));
  ExpectSameGrasps(store->ReadGrasps(run, "samples"), MakeGrasps(1000, 7));
  EXPECT_THAT(store->ReadGrasps(run, "targets"), IsEmpty());
  // The run resumes where it stopped.
  store->WriteGraspStage(run, "targets", MakeGrasps(10, 9), 1.0);
  EXPECT_THAT(store->Stages(run), ElementsAre(IsStage("samples", 1000), IsStage("targets", 10)));
}

TEST_F(StoreTest, ReopenKeepsData) {
  const std::vector<GraspRecord> grasps = MakeGrasps(50, 10);
  std::int64_t run = 0;
  {
    auto store = Store::Open(path_);
    run = store->BeginRun(kRun);
    store->WriteGraspStage(run, "filtered_samples", grasps, 3.0);
    store->FinishRun(run);
  }
  auto store = Store::Open(path_);
  EXPECT_EQ(store->Status(run), RunStatus::kComplete);
  ExpectSameGrasps(store->ReadGrasps(run, "filtered_samples"), grasps);
  EXPECT_EQ(store->BeginRun(kRun), run + 1);
}

TEST_F(StoreTest, RunGoesFromRunningToComplete) {
  auto store = Store::Open(path_);
  const std::int64_t run = store->BeginRun(kRun);
  EXPECT_EQ(store->Status(run), RunStatus::kRunning);
  store->FinishRun(run);
  EXPECT_EQ(store->Status(run), RunStatus::kComplete);

  EXPECT_THAT([&] { store->FinishRun(run); },
              ThrowsMessage<std::runtime_error>(
                  HasSubstr(path_ + ": finishing run 1: no running run with that id")));
  EXPECT_THAT([&] { store->FinishEpisodes(run, 0); },
              ThrowsMessage<std::runtime_error>(HasSubstr("the run is missing or not running")));
  EXPECT_THAT([&] { store->AppendEpisodes(run, {EpisodeRecord{}}); },
              ThrowsMessage<std::runtime_error>(HasSubstr("the run is missing, not running")));
  EXPECT_THAT([&] { store->Status(99); },
              ThrowsMessage<std::runtime_error>(HasSubstr(": no run with that id")));
}

TEST_F(StoreTest, EpisodesCloseWithTheirStage) {
  auto store = Store::Open(path_);
  const std::int64_t run = store->BeginRun(kRun);
  const EpisodeRecord first{5, Outcome::kSuccess, FailureReason::kNone, 0.2, 0.01, 0.001, {}};
  store->AppendEpisodes(run, {first});
  EXPECT_THAT([&] { store->AppendEpisodes(run, {first}); },
              ThrowsMessage<std::runtime_error>(HasSubstr("UNIQUE constraint failed")));
  // The failed batch left nothing behind.
  EXPECT_EQ(store->ReadEpisodes(run).size(), 1u);
  store->FinishEpisodes(run, 1.5);
  EXPECT_THAT(store->Stages(run), ElementsAre(IsStage("episodes", 1)));
  EXPECT_THAT(
      [&] {
        store->AppendEpisodes(run, {EpisodeRecord{6, {}, {}, 0, 0, 0, {}}});
      },
      ThrowsMessage<std::runtime_error>(HasSubstr("its episodes are complete")));
}

TEST_F(StoreTest, PerturbedCopiesFollowTheEpisodesUntilTheRunFinishes) {
  auto store = Store::Open(path_);
  const std::int64_t run = store->BeginRun(kRun);
  store->FinishEpisodes(run, 1.0);
  const PoseRecord end{{0.001, 0, 0.02}, {1, 0, 0, 0}};
  store->AppendPerturbed(run,
                         {{1, {7, Outcome::kFailure, FailureReason::kDropped, 0, 0, 0.01, end}},
                          {0, {7, Outcome::kSuccess, FailureReason::kNone, 0.05, 0, 0.001, end}}});
  EXPECT_THAT(
      [&] {
        store->AppendPerturbed(run, {{1, {}}});
      },
      ThrowsMessage<std::runtime_error>(HasSubstr("UNIQUE constraint failed")));
  const std::vector<PerturbedEpisode> read = store->ReadPerturbed(run);
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].copy, 0);
  EXPECT_EQ(read[0].episode.grasp_id, 7);
  EXPECT_EQ(read[0].episode.epsilon, 0.05);
  EXPECT_EQ(read[1].episode.reason, FailureReason::kDropped);
  ASSERT_TRUE(read[1].episode.X_GO_end);
  EXPECT_EQ(read[1].episode.X_GO_end->t, end.t);
  store->FinishRun(run);
  EXPECT_THAT(
      [&] {
        store->AppendPerturbed(run, {{2, {}}});
      },
      ThrowsMessage<std::runtime_error>(HasSubstr("the run is missing or not running")));
}

// A store of schema version 3 (before end poses and perturbed copies) is upgraded in place
// by the first writer and keeps its rows; read-only, it is refused with the way out.
TEST_F(StoreTest, AVersionThreeStoreIsUpgradedByItsFirstWriter) {
  std::string sql = "DROP TABLE perturbed;";
  for (const char* c : {"end_t_x", "end_t_y", "end_t_z", "end_q_w", "end_q_x", "end_q_y", "end_q_z",
                        "note", "approach"}) {
    sql += std::string("ALTER TABLE episodes DROP COLUMN ") + c + ";";
  }
  WriteOldStore(sql + "PRAGMA user_version = 3;");
  EXPECT_THAT(
      [&] { Store::Open(path_, Store::Access::kReadOnly); },
      ThrowsMessage<InputError>(HasSubstr("store schema version 3: a command that writes")));
  auto store = Store::Open(path_);
  const std::vector<EpisodeRecord> kept = store->ReadEpisodes(1);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].epsilon, 0.1);
  EXPECT_FALSE(kept[0].X_GO_end);
  store->AppendPerturbed(1, {{0, {4, Outcome::kSuccess, FailureReason::kNone, 0.1, 0, 0, {}}}});
  EXPECT_EQ(store->ReadPerturbed(1).size(), 1u);
  store.reset();
  EXPECT_NO_THROW(Store::Open(path_, Store::Access::kReadOnly));
}

TEST_F(StoreTest, AVersionFourStoreGainsNotesAndApproachesFromItsFirstWriter) {
  std::string sql;
  for (const char* table : {"episodes", "perturbed"}) {
    for (const char* c : {"note", "approach"}) {
      sql += std::string("ALTER TABLE ") + table + " DROP COLUMN " + c + ";";
    }
  }
  WriteOldStore(sql + "PRAGMA user_version = 4;");
  EXPECT_THAT(
      [&] { Store::Open(path_, Store::Access::kReadOnly); },
      ThrowsMessage<InputError>(HasSubstr("store schema version 4: a command that writes")));
  auto store = Store::Open(path_);
  const std::vector<EpisodeRecord> kept = store->ReadEpisodes(1);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_TRUE(kept[0].note.empty());
  EXPECT_TRUE(kept[0].approach.empty());
  EpisodeRecord blocked{5, Outcome::kFailure, FailureReason::kBlocked, 0, 0, 0, {}};
  blocked.note = "penetration of 4 mm between jaw 1 and a fixed obstacle during the approach";
  blocked.approach = {PoseRecord{{0, 0, 0.3}, {1, 0, 0, 0}},
                      PoseRecord{{0.1, 0, 0.2}, {0, 0, 1, 0}}};
  store->AppendEpisodes(1, {blocked});
  store->AppendPerturbed(1, {{0, blocked}});
  for (const EpisodeRecord& back :
       {store->ReadEpisodes(1)[1], store->ReadPerturbed(1)[0].episode}) {
    EXPECT_EQ(back.note, blocked.note);
    ASSERT_EQ(back.approach.size(), 2u);
    EXPECT_EQ(back.approach[1].t, blocked.approach[1].t);
    EXPECT_EQ(back.approach[1].q, blocked.approach[1].q);
  }
}

TEST_F(StoreTest, ListsRunsWithTheirSummaries) {
  auto store = Store::Open(path_);
  const std::int64_t first = store->BeginRun(kRun);
  RunInfo other = kRun;
  other.kind = "study";
  other.seed = std::numeric_limits<std::uint64_t>::max();
  const std::int64_t second = store->BeginRun(other);
  store->FinishRun(first, R"({"draws": 7})");
  const std::vector<RunRecord> runs = store->Runs();
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].id, first);
  EXPECT_EQ(runs[0].status, RunStatus::kComplete);
  EXPECT_EQ(runs[0].summary_json, R"({"draws": 7})");
  EXPECT_EQ(runs[0].info.task_file, kRun.task_file);
  EXPECT_EQ(runs[0].info.settings_json, kRun.settings_json);
  EXPECT_EQ(runs[1].id, second);
  EXPECT_EQ(runs[1].info.kind, "study");
  EXPECT_EQ(runs[1].info.seed, other.seed);
  EXPECT_EQ(runs[1].status, RunStatus::kRunning);
  EXPECT_EQ(runs[1].summary_json, "");
  EXPECT_THAT([&] { store->FinishRun(second, "{oops"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("json_valid(summary_json)")));
}

TEST_F(StoreTest, MetaIsSetReplacedAndRead) {
  auto store = Store::Open(path_);
  EXPECT_EQ(store->Meta("study"), std::nullopt);
  store->SetMeta("study", "a");
  store->SetMeta("study", "b");
  EXPECT_EQ(Store::Open(path_)->Meta("study"), "b");
}

TEST_F(StoreTest, CopiesACompleteRunBitForBit) {
  const std::string source_path = (dir_ / "shard.sqlite").string();
  const std::vector<GraspRecord> grasps = MakeGrasps(30, 11);
  std::int64_t source_run = 0;
  std::int64_t unfinished = 0;
  {
    auto source = Store::Open(source_path);
    source->BeginRun(kRun);  // ids differ between the files
    source_run = source->BeginRun(kRun);
    source->WriteGraspStage(source_run, "samples", grasps, 0.5);
    source->WriteGraspStage(source_run, "filtered_targets", MakeGrasps(3, 12), 0.25);
    source->AppendEpisodes(source_run,
                           {{1, Outcome::kFailure, FailureReason::kDropped, 0, 0.5, 0.02, {}},
                            {3, Outcome::kSuccess, FailureReason::kNone, 0.125, 0, 0, {}}});
    source->FinishEpisodes(source_run, 4.0);
    source->AppendPerturbed(source_run, {{0,
                                          {3, Outcome::kSuccess, FailureReason::kNone, 0.25, 0, 0,
                                           PoseRecord{{0, 0.001, 0.03}, {1, 0, 0, 0}}}}});
    source->FinishRun(source_run, R"({"x": 1})");
    unfinished = source->BeginRun(kRun);
  }
  auto store = Store::Open(path_);
  const std::int64_t run = store->CopyRun(source_path, source_run);
  EXPECT_EQ(run, 1);
  auto source = Store::Open(source_path);
  EXPECT_EQ(store->Status(run), RunStatus::kComplete);
  EXPECT_EQ(store->Runs()[0].summary_json, R"({"x": 1})");
  const std::vector<StageInfo> stages = store->Stages(run);
  ASSERT_THAT(stages, ElementsAre(IsStage("samples", 30), IsStage("filtered_targets", 3),
                                  IsStage("episodes", 2)));
  EXPECT_EQ(stages[2].seconds, 4.0);
  const std::vector<GraspRecord> copied = store->ReadGrasps(run, "samples");
  const std::vector<GraspRecord> original = source->ReadGrasps(source_run, "samples");
  ASSERT_EQ(copied.size(), original.size());
  for (std::size_t i = 0; i < copied.size(); ++i) {
    EXPECT_EQ(copied[i].X_OG.matrix(), original[i].X_OG.matrix());
  }
  const std::vector<EpisodeRecord> episodes = store->ReadEpisodes(run);
  ASSERT_EQ(episodes.size(), 2u);
  EXPECT_EQ(episodes[1].epsilon, 0.125);
  EXPECT_EQ(episodes[0].reason, FailureReason::kDropped);
  const std::vector<PerturbedEpisode> copies = store->ReadPerturbed(run);
  ASSERT_EQ(copies.size(), 1u);
  EXPECT_EQ(copies[0].episode.epsilon, 0.25);
  EXPECT_EQ(copies[0].episode.X_GO_end->t[1], 0.001);

  EXPECT_THAT([&] { store->CopyRun(source_path, unfinished); },
              ThrowsMessage<InputError>(HasSubstr(source_path + ": has no complete run 3")));
  EXPECT_EQ(store->Runs().size(), 1u);
  const std::string missing = (dir_ / "missing.sqlite").string();
  EXPECT_THAT([&] { store->CopyRun(missing, 1); },
              ThrowsMessage<InputError>(HasSubstr(missing + ": no such store")));
  EXPECT_FALSE(std::filesystem::exists(missing));
}

// A shard on read-only media, or another user's: read, copied from, and left as it was, with
// nothing created beside it (no -wal or -shm file).
TEST_F(StoreTest, AReadOnlyStoreIsReadAndCopiedFromAndLeftAlone) {
  std::int64_t source_run = 0;
  {
    auto source = Store::Open(path_);
    source_run = source->BeginRun(kRun);
    source->WriteGraspStage(source_run, "samples", MakeGrasps(5, 3), 0.5);
    source->AppendEpisodes(source_run,
                           {{1, Outcome::kSuccess, FailureReason::kNone, 0.25, 0, 0, {}}});
    source->FinishEpisodes(source_run, 1.0);
    source->FinishRun(source_run);
  }
  const std::string bytes = ReadBytes(path_);
  const auto listing = [&] {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) names.push_back(e.path());
    std::sort(names.begin(), names.end());
    return names;
  };
  const std::vector<std::string> files = listing();
  const std::string copy_dir = dir_.string() + "_copy";
  std::filesystem::create_directory(copy_dir);
  {
    const testing::ReadOnlyFiles frozen({path_, dir_.string()});
    if (!frozen.ok()) GTEST_SKIP() << "cannot make a file read-only for this user here";
    EXPECT_THAT([&] { Store::Open(path_); },
                ThrowsMessage<InputError>(HasSubstr(path_ + ": store is read-only")));
    auto store = Store::Open(path_, Store::Access::kReadOnly);
    ASSERT_EQ(store->Runs().size(), 1u);
    EXPECT_EQ(store->ReadEpisodes(source_run)[0].epsilon, 0.25);
    EXPECT_THROW(store->BeginRun(kRun), std::runtime_error);
    auto copy = Store::Open(copy_dir + "/study.sqlite");
    const std::int64_t run = copy->CopyRun(path_, source_run);
    EXPECT_EQ(copy->ReadGrasps(run, "samples").size(), 5u);
  }
  EXPECT_EQ(ReadBytes(path_), bytes);
  EXPECT_EQ(listing(), files);
  const std::string empty = (dir_ / "empty.sqlite").string();
  { std::ofstream file(empty); }
  EXPECT_THAT(
      [&] { Store::Open(empty, Store::Access::kReadOnly); },
      ThrowsMessage<InputError>(HasSubstr(empty + ": empty file: not a gripper-eval store")));
  const std::string missing = (dir_ / "missing.sqlite").string();
  EXPECT_THAT([&] { Store::Open(missing, Store::Access::kReadOnly); },
              ThrowsMessage<InputError>(HasSubstr(missing + ": no such store")));
}

TEST_F(StoreTest, SqliteErrorsNameTheFile) {
  auto store = Store::Open(path_);
  RunInfo info = kRun;
  info.settings_json = "{not json";
  EXPECT_THAT([&] { store->BeginRun(info); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr(path_ + ": beginning a run of kind 'evaluate': "),
                        HasSubstr("CHECK constraint failed: json_valid(settings_json)"))));
  EXPECT_THAT(
      [&] { store->WriteGraspStage(7, "samples", {}, 0); },
      ThrowsMessage<std::runtime_error>(HasSubstr(
          path_ + ": writing stage 'samples' of run 7: the run is missing or not running")));
}

// A store whose pages were overwritten, or cut short, is the user's to mend (exit 2), not
// our internal error.
TEST_F(StoreTest, ADamagedOrTruncatedStoreIsTheUsersError) {
  std::int64_t run = 0;
  {
    auto store = Store::Open(path_);
    run = store->BeginRun(kRun);
    store->WriteGraspStage(run, "samples", MakeGrasps(3000, 1), 0);
  }
  const std::uintmax_t size = std::filesystem::file_size(path_);
  ASSERT_GT(size, 16 * 4096u);
  const std::string copy = path_ + ".whole";
  std::filesystem::copy_file(path_, copy);
  const auto read_all = [&] { Store::Open(path_)->ReadGrasps(run, "samples"); };
  {
    std::fstream file(path_, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(static_cast<std::streamoff>(size / 4096 / 2 * 4096));
    file << std::string(4096, '\xff');
  }
  EXPECT_THAT(read_all, ThrowsMessage<InputError>(HasSubstr(path_ + ": the store is damaged (")));
  std::filesystem::copy_file(copy, path_, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(path_, size / 2);
  EXPECT_THAT(read_all, ThrowsMessage<InputError>(HasSubstr(path_ + ": the store is damaged (")));
}

TEST_F(StoreTest, RejectsNonSqliteFile) {
  { std::ofstream(path_) << "solid cube\n  facet normal 0 0 1\n"; }
  const std::string before = ReadBytes(path_);
  EXPECT_THAT([&] { Store::Open(path_); },
              ThrowsMessage<InputError>(
                  HasSubstr(path_ + ": not a gripper-eval store: file is not a database")));
  EXPECT_EQ(ReadBytes(path_), before);
}

TEST_F(StoreTest, RejectsForeignSqliteFile) {
  Store::Open(path_);
  PatchHeader(path_, 68, 0x12345678);
  const std::string before = ReadBytes(path_);
  EXPECT_THAT([&] { Store::Open(path_); },
              ThrowsMessage<InputError>(HasSubstr(
                  path_ + ": not a gripper-eval store: application_id 0x12345678, expected")));
  EXPECT_EQ(ReadBytes(path_), before);
}

TEST_F(StoreTest, RejectsOtherSchemaVersion) {
  Store::Open(path_);
  PatchHeader(path_, 60, 1);
  EXPECT_THAT([&] { Store::Open(path_); },
              ThrowsMessage<InputError>(
                  HasSubstr(path_ + ": store schema version 1, but this build reads version 5")));
}

TEST_F(StoreTest, RejectsMissingDirectory) {
  const std::string path = (dir_ / "no_such_dir" / "study.sqlite").string();
  EXPECT_THAT([&] { Store::Open(path); },
              ThrowsMessage<InputError>(HasSubstr(path + ": cannot open store: ")));
}

using StoreDeathTest = StoreTest;

TEST_F(StoreDeathTest, UnknownDatabaseNameIsABug) {
  auto store = Store::Open(path_);
  const std::int64_t run = store->BeginRun(kRun);
  EXPECT_DEATH(store->WriteGraspStage(run, "successes", {}, 0), "internal invariant failed");
  EXPECT_DEATH(store->ReadGrasps(run, "successes"), "internal invariant failed");
}

}  // namespace
}  // namespace ge::store
