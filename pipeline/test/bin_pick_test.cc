#include "ge/pipeline/bin_pick.h"

#include <filesystem>

#include "ge/core/reference.h"
#include "ge/core/task_spec.h"
#include "ge/pipeline/evaluation.h"
#include "gtest/gtest.h"
#include "reference_gripper.h"

namespace ge::pipeline {
namespace {

// Six rotor caps in a 200 x 150 mm bin, for time: a smaller pile than the task's, but a pile.
TaskSpec PickEveryPart(std::int64_t samples) {
  TaskSpec task = LoadTaskFile(std::string(GE_SOURCE_DIR) + "/data/tasks/bin_rotorcap.yaml");
  task.bin->params.pick = "all";
  task.bin->params.inner.head<2>() = Eigen::Vector2d(0.2, 0.15);
  task.bin->fill.count = 6;
  task.environment.boxes.resize(task.environment.boxes.size() - 5);
  for (const Box& wall : task.bin->Walls()) task.environment.boxes.push_back(wall);
  task.sampling.n = samples;
  return task;
}

// The part with the most parts lying over it (centre 20 mm higher, within 50 mm across).
std::size_t MostBuried(const std::vector<Eigen::Isometry3d>& X_WO, const Eigen::Vector3d& com) {
  std::size_t buried = 0;
  int most = -1;
  for (std::size_t i = 0; i < X_WO.size(); ++i) {
    const Eigen::Vector3d p = X_WO[i] * com;
    int over = 0;
    for (const Eigen::Isometry3d& X : X_WO) {
      const Eigen::Vector3d q = X * com;
      over += q.z() > p.z() + 0.02 && (q - p).head<2>().norm() < 0.05;
    }
    if (over > most) most = over, buried = i;
  }
  return buried;
}

std::int64_t Reachable(const Evaluation& e) { return e.approach.straight + e.approach.planned; }

TEST(BinPickTest, PickOrderPutsTheHighestPartInTheBinFirst) {
  const TaskSpec task = PickEveryPart(100);
  BinPick pick;
  const std::string cache = std::string(::testing::TempDir()) + "/bin_pick_cache";
  const TaskSpec top = PickFromBin(task, 2, 0, cache, &pick);
  ASSERT_EQ(pick.X_WO.size(), 6u);
  EXPECT_EQ(top.neighbours.size(), 5u);
  EXPECT_EQ(pick.inside, 6);
  const Eigen::Vector3d com = task.object.mass_properties.com;
  for (std::size_t k = 1; k < pick.order.size(); ++k) {
    EXPECT_GE((pick.X_WO[pick.order[k - 1]] * com).z(), (pick.X_WO[pick.order[k]] * com).z());
  }
  EXPECT_TRUE(top.X_WO.isApprox(pick.X_WO[pick.order[0]]));
}

TEST(BinPickTest, ABuriedPartHasNoReachableTargetAndTheTopOneHasSome) {
  TaskSpec task = PickEveryPart(300);
  // What is asked is the planner's; the episodes, which cost a second each in a pile, end at
  // once. (FillBin keys on the simulation's step settings, not on max_time.)
  task.simulation.max_time = 0.05;
  EvaluationOptions options;
  options.seed = 2;
  options.threads = 2;
  options.cache_dir = std::string(::testing::TempDir()) + "/bin_pick_cache";
  BinPick pile;
  PickFromBin(task, options.seed, 0, options.cache_dir, &pile);
  const std::size_t buried = MostBuried(pile.X_WO, task.object.mass_properties.com);
  const auto rank = std::find(pile.order.begin(), pile.order.end(), buried) - pile.order.begin();
  ASSERT_GT(rank, 0);

  const GripperDesign gripper = Reference("d_square");
  const Evaluation top = Evaluate(task, gripper, options, nullptr, 0);
  options.bin_part = static_cast<int>(rank);
  const Evaluation under = Evaluate(task, gripper, options, nullptr, 0);
  ASSERT_TRUE(top.bin && under.bin);
  EXPECT_EQ(under.bin->target, buried);
  EXPECT_GT(Reachable(top), 0);
  EXPECT_GT(under.databases.filtered_targets.size(), 0u);  // targets on its free side...
  EXPECT_EQ(Reachable(under), 0);                          // ...none of them reachable
}

TEST(BinPickTest, APartIsSeenFromAboveAsMuchAsNothingCoversIt) {
  const std::string cache = std::string(::testing::TempDir()) + "/bin_pick_cache";
  TaskSpec alone = PickEveryPart(100);
  alone.bin->fill.count = 1;
  EXPECT_NEAR(VisibleShare(PickFromBin(alone, 2, 0, cache, nullptr)), 1.0, 1e-9);

  // The pile of fill 2: its least seen part is seen much less than its top one.
  TaskSpec pile = PickEveryPart(100);
  pile.bin->params.pick = "visible";
  std::vector<BinPick> parts(6);
  for (int rank = 0; rank < 6; ++rank) PickFromBin(pile, 2, rank, cache, &parts[rank]);
  const auto least = std::min_element(
      parts.begin(), parts.end(),
      [](const BinPick& a, const BinPick& b) { return a.visible_share < b.visible_share; });
  EXPECT_GT(parts[0].visible_share, 0.9);
  EXPECT_LT(least->visible_share, parts[0].visible_share - 0.2);
  // With the least share halfway between, the top part is a target and that one is not.
  pile.bin->params.visible_share = (least->visible_share + parts[0].visible_share) / 2;
  pile.simulation.max_time = 0.05;  // the targets are asked for, not the episodes' verdicts
  EvaluationOptions options;
  options.seed = 2;
  options.cache_dir = cache;
  const GripperDesign gripper = Reference("d_square");
  options.bin_part = 0;
  const Evaluation top = Evaluate(pile, gripper, options, nullptr, 0);
  options.bin_part = least->rank;
  const Evaluation hidden = Evaluate(pile, gripper, options, nullptr, 0);
  ASSERT_TRUE(top.bin && hidden.bin);
  EXPECT_TRUE(top.bin->seen);
  EXPECT_FALSE(top.databases.filtered_targets.empty());
  EXPECT_FALSE(hidden.bin->seen);
  EXPECT_TRUE(hidden.databases.filtered_targets.empty());
  EXPECT_FALSE(hidden.metrics.success_ratio.has_value());
}

}  // namespace
}  // namespace ge::pipeline
