// End-to-end: a task on the real stereo scan of a table with a mug (captured on the fly), a
// rotor cap standing on the table beside the mug, approached from the top within 45°.

#include <nlohmann/json.hpp>

#include "ge/core/gripper_file.h"
#include "ge/core/task_spec.h"
#include "ge/planning/approach_planner.h"
#include "ge/scene_capture/scene_capture.h"
#include "gtest/gtest.h"
#include "temp_files.h"
#include "tool_runner.h"

namespace ge {
namespace {

constexpr char kTask[] = "data/tasks/scan_table_rotorcap.yaml";

// The open gripper straddling `p_W` from the top, closing along `axis_W` (horizontal).
GraspRecord TopGraspAt(const TaskSpec& task, const Eigen::Vector3d& p_W,
                       const Eigen::Vector3d& axis_W, double width) {
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d z(0, 0, -1);
  X_WG.linear() << axis_W.cross(z), axis_W, z;
  X_WG.translation() = p_W;
  GraspRecord g;
  g.width = width;
  g.X_OG = task.X_WO.inverse() * X_WG;
  return g;
}

TEST(ScanTask, AJawInTheScannedMugIsRejectedAndFreeSpaceAboveTheTableIsNot) {
  TaskSpec task = LoadTaskFile(kTask);
  scene::ResolveMap(&task, "");
  ASSERT_FALSE(task.environment.map.empty());
  const GripperDesign gripper = LoadGripperFile("data/grippers/a_standard.yaml");
  const planning::ApproachPlanner planner(task, gripper, task.planning);
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY();

  // Around the rotor cap (r 22.5 mm, 115 mm tall) at (-140, -110) mm, the fingertips 20 mm
  // above the table, closing along y: clear of the table, the mug and the part.
  const GraspRecord part = TopGraspAt(task, {-0.14, -0.11, 0.04}, y, 0.045);
  EXPECT_TRUE(planner.PoseIsValid(part, task.X_WO * part.X_OG));
  EXPECT_EQ(planner.Plan(part, 1).status, planning::PlanStatus::kStraight);

  // Over the mug (axis at about (-10, -110) mm, wall at r 42 mm, rim 110 mm up), closing
  // along x: the jaws (27-52 mm from the axis) reach 30 mm down into its wall.
  const GraspRecord mug = TopGraspAt(task, {-0.01, -0.11, 0.10}, x, 0.045);
  EXPECT_FALSE(planner.PoseIsValid(mug, task.X_WO * mug.X_OG));
  EXPECT_EQ(planner.Plan(mug, 1).status, planning::PlanStatus::kInvalidGoal);
  // It is the scan that stands there: without the map the same pose is free.
  TaskSpec bare = task;
  bare.environment.capture.reset();
  bare.environment.map = OccupancyMap();
  EXPECT_TRUE(planning::ApproachPlanner(bare, gripper, bare.planning)
                  .PoseIsValid(mug, bare.X_WO * mug.X_OG));
}

// N = 100 gives 86 episodes: enough to see the run complete on the map, at half the time.
TEST(ScanTask, EvaluateCompletesAndTheReportNamesTheMap) {
  testing::TempDir dir;
  const testing::RunResult r =
      testing::RunTool(std::string("evaluate --task ") + kTask +
                       " --gripper data/grippers/a_standard.yaml --samples 100 --replays 0 --out " +
                       dir.Path("scan"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("scanned map"), std::string::npos) << r.output;
  const nlohmann::json report =
      nlohmann::json::parse(testing::ReadFile(dir.Path("scan/report.json")));
  const nlohmann::json& map = report["settings"]["map"];
  EXPECT_NE(map["source"].get<std::string>().find("pcl_table_scene_mug"), std::string::npos);
  EXPECT_DOUBLE_EQ(map["resolution_m"].get<double>(), 0.005);
  EXPECT_GT(map["occupied_voxels"].get<int>(), 5000);  // the table and the mug
  EXPECT_GT(report["counts"]["episodes"].get<int>(), 0);
}

// N = 30 (some 25 episodes per gripper): the seven runs on the map cost 90 s under the
// sanitizers at N = 60, and what is checked is that they run and report the map.
TEST(ScanTask, BuiltInScanExampleScoresTheSevenGrippersOnAGeneratedPart) {
  testing::TempDir dir;
  const testing::RunResult r =
      testing::RunTool("evaluate --example-scan --samples 30 --replays 0 --out " + dir.Path("ex"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("scan_table_cylinder"), std::string::npos) << r.output;
  const nlohmann::json report =
      nlohmann::json::parse(testing::ReadFile(dir.Path("ex/report.json")));
  ASSERT_EQ(report.size(), 7u);
  EXPECT_EQ(report[0]["object"]["mesh"], "built-in");
  EXPECT_GT(report[0]["settings"]["map"]["occupied_voxels"].get<int>(), 5000);
}

}  // namespace
}  // namespace ge
