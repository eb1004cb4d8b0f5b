#include "study.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "temp_files.h"

namespace ge::app {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const std::string kData = std::string(GE_SOURCE_DIR) + "/data";

StudySpec SmallStudy(const testing::TempDir& dir, const std::string& seeds) {
  return LoadStudyFile(
      dir.Write("study.yaml", "name: small\ngrippers: [" + kData + "/grippers/a_standard.yaml, " +
                                  kData + "/grippers/c_flat.yaml]\ntasks: [" + kData +
                                  "/tasks/table_cylinders.yaml]\nseeds: " + seeds + "\n"));
}

TEST(ParseShardTest, TakesKOfN) {
  const Shard shard = ParseShard("2/5");
  EXPECT_EQ(shard.index, 2);
  EXPECT_EQ(shard.count, 5);
  for (const char* bad : {"3/2", "0/2", "2", "1/0", "1/2x", "a/b", "-1/2"}) {
    EXPECT_THAT([&] { ParseShard(bad); },
                ThrowsMessage<InputError>(HasSubstr(std::string("--shard (") + bad + ")")))
        << bad;
  }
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

}  // namespace
}  // namespace ge::app
