#include "ge/core/reference.h"

#include "ge/core/gripper_file.h"
#include "ge/core/jaw_mesh.h"
#include "ge/core/task_spec.h"
#include "gtest/gtest.h"

namespace ge {
namespace {

// data/grippers/ must say exactly what the built-in designs say.
TEST(ReferenceTest, GripperFilesMatchTheBuiltInDesigns) {
  for (const GripperDesign& code : ReferenceGrippers()) {
    const GripperDesign file =
        LoadGripperFile(std::string(GE_SOURCE_DIR) + "/data/grippers/" + code.name + ".yaml");
    EXPECT_EQ(file.name, code.name);
    EXPECT_NEAR(file.jaw.length, code.jaw.length, 1e-12) << code.name;
    EXPECT_NEAR(file.jaw.width, code.jaw.width, 1e-12) << code.name;
    EXPECT_NEAR(file.jaw.depth, code.jaw.depth, 1e-12) << code.name;
    EXPECT_NEAR(file.jaw.chamfer_depth, code.jaw.chamfer_depth, 1e-12) << code.name;
    EXPECT_NEAR(file.jaw.chamfer_angle, code.jaw.chamfer_angle, 1e-12) << code.name;
    EXPECT_EQ(file.jaw.cutout.type, code.jaw.cutout.type) << code.name;
    EXPECT_NEAR(file.jaw.cutout.depth, code.jaw.cutout.depth, 1e-12) << code.name;
    EXPECT_NEAR(file.jaw.cutout.angle, code.jaw.cutout.angle, 1e-12) << code.name;
    EXPECT_NEAR(file.jaw.cutout.position, code.jaw.cutout.position, 1e-12) << code.name;
    EXPECT_NEAR(file.tcp_offset, code.tcp_offset, 1e-12) << code.name;
    EXPECT_NEAR(file.max_opening, code.max_opening, 1e-12) << code.name;
    EXPECT_NEAR(file.max_force, code.max_force, 1e-12) << code.name;
    EXPECT_NEAR(file.friction, code.friction, 1e-12) << code.name;
    EXPECT_TRUE(JawParamsProblem(code.jaw).empty()) << code.name;
  }
}

TEST(ReferenceTest, TableSceneHasEightNeighboursAroundTheTarget) {
  const TaskSpec task = ExampleTableTask(100);
  EXPECT_EQ(task.neighbours.size(), 8u);
  EXPECT_EQ(task.sampling.n, 100);
  for (const Neighbour& n : task.neighbours) {
    const double d = n.X_WN.translation().head<2>().lpNorm<Eigen::Infinity>();
    EXPECT_NEAR(d, 0.075, 1e-12);
  }
}

// data/tasks/table_cylinders.yaml is the example scene as a file.
TEST(ReferenceTest, TableTaskFileMatchesTheExample) {
  const TaskSpec file =
      LoadTaskFile(std::string(GE_SOURCE_DIR) + "/data/tasks/table_cylinders.yaml");
  const TaskSpec code = ExampleTableTask(500);
  EXPECT_EQ(file.sampling.n, code.sampling.n);
  EXPECT_EQ(file.object.mesh.triangles.size(), code.object.mesh.triangles.size());
  EXPECT_NEAR(file.object.mass_properties.volume, code.object.mass_properties.volume, 1e-12);
  ASSERT_EQ(file.neighbours.size(), code.neighbours.size());
  for (size_t i = 0; i < file.neighbours.size(); ++i) {
    EXPECT_TRUE(file.neighbours[i].X_WN.isApprox(code.neighbours[i].X_WN, 1e-12)) << i;
  }
  EXPECT_TRUE(file.approach.direction.isApprox(code.approach.direction));
  EXPECT_NEAR(file.approach.cone_angle, code.approach.cone_angle, 1e-12);
}

}  // namespace
}  // namespace ge
