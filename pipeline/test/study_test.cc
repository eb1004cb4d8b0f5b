#include "ge/pipeline/study.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "temp_files.h"

namespace ge::pipeline {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using ::testing::ThrowsMessage;

const std::string kData = std::string(GE_SOURCE_DIR) + "/data";

StudySpec SmallStudy(const testing::TempDir& dir, const std::string& seeds) {
  return LoadStudyFile(
      dir.Write("study.yaml", "name: small\ngrippers: [" + kData + "/grippers/a_standard.yaml, " +
                                  kData + "/grippers/c_flat.yaml]\ntasks: [" + kData +
                                  "/tasks/table_cylinders.yaml]\nseeds: " + seeds + "\n"));
}

TEST(StudyTest, ItemsGoTaskByGripperBySeed) {
  const testing::TempDir dir;
  const std::vector<StudyItem> items = StudyItems(SmallStudy(dir, "[4, 2]"));
  ASSERT_EQ(items.size(), 4u);
  EXPECT_EQ(items[0].gripper, 0u);
  EXPECT_EQ(items[0].seed, 4u);
  EXPECT_EQ(items[1].seed, 2u);
  EXPECT_EQ(items[2].gripper, 1u);
}

TEST(StudyTest, AStoreServesOnlyItsOwnStudy) {
  const testing::TempDir dir;
  const std::string path = dir.Path("study.sqlite");
  auto db = store::Store::Open(path);
  ClaimStore(db.get(), path, StudyIdentity(SmallStudy(dir, "2")));
  ClaimStore(db.get(), path, StudyIdentity(SmallStudy(dir, "2")));  // the same one again
  EXPECT_THAT([&] { ClaimStore(db.get(), path, StudyIdentity(SmallStudy(dir, "3"))); },
              ThrowsMessage<InputError>(HasSubstr(
                  path + ": holds another study ('small'; differs in: seeds); give this study")));
}

TEST(StudyTest, TheIdentityFollowsTheFilesContents) {
  const testing::TempDir dir;
  const StudySpec study = SmallStudy(dir, "2");
  StudySpec edited = study;
  edited.gripper_files[1] = kData + "/grippers/d_square.yaml";  // other bytes, same names
  EXPECT_NE(StudyIdentity(study)["grippers"], StudyIdentity(edited)["grippers"]);
  EXPECT_EQ(StudyIdentity(study)["tasks"], StudyIdentity(edited)["tasks"]);
}

// Writes down every call, with the episodes an evaluation reported when it ended.
class RecordingProgress : public StudyProgress {
 public:
  void Begin(std::int64_t evaluations) override {
    calls.push_back("begin " + std::to_string(evaluations));
  }
  void Skip() override { calls.push_back("skip"); }
  Progress* StartEvaluation(const std::string& label) override {
    calls.push_back(label);
    counters.episodes_done = 0;
    return &counters;
  }
  void EndEvaluation() override {
    calls.push_back("end, " + std::to_string(counters.episodes_done.load()) + " episodes");
  }

  std::vector<std::string> calls;
  Progress counters;
};

TEST(RunStudyTest, RunsItsShardOnceAndReportsEachStep) {
  const testing::TempDir dir;
  StudySpec study = SmallStudy(dir, "2");
  study.tasks[0].sampling.n = 30;
  auto db = store::Store::Open(dir.Path("study.sqlite"));
  RecordingProgress progress;
  StudyRunOptions options;
  options.threads = 2;
  options.shard = {2, 2};  // evaluations 1 and 3 of 4: each gripper's seed 2
  options.progress = &progress;
  const StudyRunOutcome first = RunStudy(study, db.get(), options);
  EXPECT_EQ(first.evaluations, 2);
  EXPECT_EQ(first.completed, 2);
  EXPECT_EQ(first.already_complete, 0);
  EXPECT_FALSE(first.interrupted);
  EXPECT_THAT(progress.calls,
              ElementsAre("begin 2", "table_cylinders × a_standard, seed 2", StartsWith("end, "),
                          "table_cylinders × c_flat, seed 2", StartsWith("end, ")));
  EXPECT_NE(progress.calls[2], "end, 0 episodes");
  const std::vector<store::RunRecord> runs = db->Runs();
  ASSERT_EQ(runs.size(), 2u);
  for (const store::RunRecord& r : runs) {
    EXPECT_EQ(r.status, store::RunStatus::kComplete);
    EXPECT_EQ(r.info.seed, 2u);
    EXPECT_TRUE(SameEvaluation(
        r.info, StudyRunInfo(study, {0, r.info.gripper_file == "c_flat", 2}, options.threads)));
  }

  progress.calls.clear();
  const StudyRunOutcome again = RunStudy(study, db.get(), options);
  EXPECT_EQ(again.already_complete, 2);
  EXPECT_EQ(again.completed, 0);
  EXPECT_THAT(progress.calls, ElementsAre("begin 2", "skip", "skip"));
}

TEST(RunStudyTest, AStopBeforeTheFirstEvaluationRunsNothing) {
  const testing::TempDir dir;
  const StudySpec study = SmallStudy(dir, "1");
  auto db = store::Store::Open(dir.Path("study.sqlite"));
  const std::atomic<bool> stop{true};
  StudyRunOptions options;
  options.stop = &stop;
  const StudyRunOutcome outcome = RunStudy(study, db.get(), options);
  EXPECT_EQ(outcome.evaluations, 2);
  EXPECT_EQ(outcome.completed, 0);
  EXPECT_TRUE(outcome.interrupted);
  EXPECT_TRUE(db->Runs().empty());
}

}  // namespace
}  // namespace ge::pipeline
