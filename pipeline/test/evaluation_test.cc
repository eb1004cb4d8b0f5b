#include "ge/pipeline/evaluation.h"

#include "ge/core/reference.h"
#include "gtest/gtest.h"

namespace ge::pipeline {
namespace {

GripperDesign Reference(const std::string& name) {
  for (const GripperDesign& g : ReferenceGrippers()) {
    if (g.name == name) return g;
  }
  ADD_FAILURE() << name;
  return {};
}

// The table scene's cylinder alone on the table.
TaskSpec LoneCylinder(std::int64_t samples) {
  TaskSpec task = ExampleTableTask(samples);
  task.neighbours.clear();
  return task;
}

Evaluation EvaluateOnTwoThreads(const TaskSpec& task, const GripperDesign& gripper) {
  EvaluationOptions options;
  options.seed = 3;
  options.threads = 2;
  return Evaluate(task, gripper, options, nullptr, 0);
}

TEST(EvaluationTest, FlatJawsTakeALoneCylinderFromTheTopMostOfTheTime) {
  const Evaluation e = EvaluateOnTwoThreads(LoneCylinder(150), Reference("c_flat"));
  ASSERT_GT(e.episodes.size(), 20u);
  ASSERT_LE(e.episodes.size(), 200u);
  ASSERT_TRUE(e.metrics.success_ratio);
  EXPECT_GT(*e.metrics.success_ratio, 0.5);
}

TEST(EvaluationTest, FrictionlessJawsNeverSucceed) {
  GripperDesign g = Reference("c_flat");
  g.friction = 0;
  const Evaluation e = EvaluateOnTwoThreads(LoneCylinder(150), g);
  ASSERT_GT(e.episodes.size(), 20u);
  EXPECT_EQ(e.metrics.counts.num_success, 0);
}

TEST(EvaluationTest, AJawThickerThanTheGapsHitsTheNeighbours) {
  // 50 mm jaws, 35 mm between the cylinders of the grid.
  const Evaluation clumsy = EvaluateOnTwoThreads(ExampleTableTask(150), Reference("g_clumsy"));
  const Evaluation flat = EvaluateOnTwoThreads(ExampleTableTask(150), Reference("c_flat"));
  auto hits = [](const Evaluation& e) {
    std::int64_t n = e.metrics.counts.num_interference;
    for (FailureReason r : {FailureReason::kBlocked, FailureReason::kFixedCollision}) {
      const auto it = e.metrics.counts.by_reason.find(r);
      if (it != e.metrics.counts.by_reason.end()) n += it->second;
    }
    return n;
  };
  ASSERT_GT(clumsy.episodes.size(), 20u);
  EXPECT_GT(hits(clumsy), static_cast<std::int64_t>(clumsy.episodes.size()) / 4);
  EXPECT_GT(hits(clumsy), hits(flat));
  EXPECT_LT(clumsy.metrics.counts.num_success, flat.metrics.counts.num_success);
}

}  // namespace
}  // namespace ge::pipeline
