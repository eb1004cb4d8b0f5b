#include "ge/pipeline/sampling.h"

#include <unistd.h>

#include <filesystem>

#include "ge/store/store.h"
#include "gtest/gtest.h"

namespace ge::pipeline {
namespace {

TaskSpec CubeTask() {
  TaskSpec task;
  task.object = MakeObjectModel("cube", MakeBoxMesh({0.04, 0.04, 0.04}), 1, 0.5);
  task.sampling.n = 400;
  return task;
}

GripperDesign Standard() {
  GripperDesign g;
  return g;
}

TEST(SamplingTest, EveryStageIsStoredWithItsCount) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("ge_sampling_test_" + std::to_string(getpid()) + ".sqlite"))
                               .string();
  std::filesystem::remove(path);
  std::unique_ptr<store::Store> db = store::Store::Open(path);
  const std::int64_t run = db->BeginRun({"sample", "t", "g", 1, "{}"});
  const GraspDatabases out = BuildGraspDatabases(CubeTask(), Standard(), 1, 2, db.get(), run);
  EXPECT_EQ(out.samples.size(), 400u);
  EXPECT_GT(out.targets.size(), 0u);
  EXPECT_LE(out.filtered_targets.size(), out.targets.size());
  EXPECT_LE(out.filtered_samples.size(), out.samples.size());
  const std::vector<store::StageInfo> stages = db->Stages(run);
  ASSERT_EQ(stages.size(), 4u);
  EXPECT_EQ(stages[0].name, "samples");
  EXPECT_EQ(stages[0].count, 400);
  EXPECT_EQ(stages[1].count, static_cast<std::int64_t>(out.targets.size()));
  EXPECT_EQ(stages[3].count, static_cast<std::int64_t>(out.filtered_targets.size()));
  const std::vector<GraspRecord> stored = db->ReadGrasps(run, "targets");
  ASSERT_EQ(stored.size(), out.targets.size());
  for (size_t i = 0; i < stored.size(); ++i) {
    EXPECT_EQ(stored[i].id, out.targets[i].id);
    EXPECT_TRUE(stored[i].X_OG.isApprox(out.targets[i].X_OG, 1e-12));
  }
  std::filesystem::remove(path);
}

TEST(SamplingTest, DigestSeesAnyChange) {
  const GraspDatabases out = BuildGraspDatabases(CubeTask(), Standard(), 1, 1, nullptr, 0);
  std::vector<GraspRecord> changed = out.samples;
  const std::uint64_t before = Digest(changed);
  changed[7].width = std::nextafter(changed[7].width, 1.0);
  EXPECT_NE(Digest(changed), before);
}

}  // namespace
}  // namespace ge::pipeline
