#include "ge/grasp/target_check.h"

#include "ge/core/reference.h"
#include "gtest/gtest.h"

namespace ge::grasp {
namespace {

GripperDesign Standard() { return ReferenceGrippers()[0]; }  // a: 100 x 20 x 25 mm

// A grasp across a 40 mm cube's x faces, approaching along `z_O`.
GraspRecord CubeGrasp(const Eigen::Vector3d& z_O) {
  GraspRecord g;
  g.p_O1 = {0.02, 0, 0};
  g.p_O2 = {-0.02, 0, 0};
  g.n_O1 = {1, 0, 0};
  g.n_O2 = {-1, 0, 0};
  g.width = 0.04;
  const Eigen::Vector3d y(1, 0, 0);
  g.X_OG.linear() << y.cross(z_O), y, z_O;
  return g;
}

TEST(TargetCheckTest, OpenJawsAroundACubeAreFreeButTheBaseIsNotAlways) {
  const ObjectModel cube = MakeObjectModel("cube", MakeBoxMesh({0.04, 0.04, 0.04}), 1, 0.5);
  const collision::GripperGeometry gripper(Standard());
  const TargetChecker checker(cube, Eigen::Isometry3d::Identity(), Environment(), gripper, 0.01);
  // From the top: the jaws straddle the cube with 5 mm to spare on each side.
  EXPECT_FALSE(checker.Collides(CubeGrasp({0, 0, -1})));
  // No clearance and a width above the opening: the jaws sit inside the faces.
  const TargetChecker tight(cube, Eigen::Isometry3d::Identity(), Environment(), gripper, -0.002);
  EXPECT_TRUE(tight.Collides(CubeGrasp({0, 0, -1})));
}

TEST(TargetCheckTest, BaseAcrossALongBarCollides) {
  // The jaws clear a 30 mm bar, but the base behind them cuts right through it.
  const ObjectModel bar = MakeObjectModel("bar", MakeBoxMesh({0.03, 0.03, 0.4}), 1, 0.5);
  const collision::GripperGeometry gripper(Standard());
  const TargetChecker checker(bar, Eigen::Isometry3d::Identity(), Environment(), gripper, 0.01);
  GraspRecord g = CubeGrasp({0, 0, 1});
  g.p_O1 = {0.015, 0, 0};
  g.p_O2 = {-0.015, 0, 0};
  g.width = 0.03;
  g.X_OG.translation() = Eigen::Vector3d(0, 0, 0);
  // Approaching along +z from below, the base lies 80-110 mm below the TCP: inside the bar.
  EXPECT_TRUE(checker.Collides(g));
}

TEST(TargetCheckTest, PartSwallowedWholeIsCaught) {
  // A big closed box containing the whole gripper: no surface crossing at all.
  const ObjectModel block = MakeObjectModel("block", MakeBoxMesh({1, 1, 1}), 1, 0.5);
  const collision::GripperGeometry gripper(Standard());
  const TargetChecker checker(block, Eigen::Isometry3d::Identity(), Environment(), gripper, 0.01);
  EXPECT_TRUE(checker.Collides(CubeGrasp({0, 0, -1})));
}

TEST(TargetCheckTest, OpeningIsWidthPlusClearanceCapped) {
  const GripperDesign g = Standard();
  EXPECT_DOUBLE_EQ(TargetOpening(g, 0.04, 0.01), 0.05);
  EXPECT_DOUBLE_EQ(TargetOpening(g, 0.095, 0.01), 0.1);
}

// A 40 x 40 x 60 mm block standing on a belt (the plane z = 0), grasped at its centre from
// the side (approach +y). The base (40 mm along G's x) clears the belt when the jaws close
// horizontally.
struct BlockOnBelt {
  ObjectModel block = MakeObjectModel("block", MakeBoxMesh({0.04, 0.04, 0.06}), 1, 0.5);
  Eigen::Isometry3d X_WO{Eigen::Translation3d(0, 0, 0.03)};
  Environment belt{{Plane{Eigen::Vector3d::UnitZ(), 0}}, {}, {}, "", std::nullopt, {}};
  collision::GripperGeometry gripper{Standard()};
};

TEST(TargetCheckTest, JawsThatCutTheBeltAreNotATargetAndThoseThatClearItAre) {
  const BlockOnBelt scene;
  const TargetChecker checker(scene.block, scene.X_WO, scene.belt, scene.gripper, 0.01);
  // Closing vertically across the 60 mm: the jaws open to 70 mm, so the lower jaw's inner
  // face is 5 mm below the block's bottom, inside the belt.
  GraspRecord vertical = CubeGrasp({0, 1, 0});
  vertical.width = 0.06;
  const Eigen::Vector3d y(0, 0, 1), z(0, 1, 0);
  vertical.X_OG.linear() << y.cross(z), y, z;
  EXPECT_TRUE(checker.Collides(vertical));
  // The same grasp without the belt is free: the belt alone decides it.
  const TargetChecker no_belt(scene.block, scene.X_WO, Environment(), scene.gripper, 0.01);
  EXPECT_FALSE(no_belt.Collides(vertical));
  // Closing horizontally across the 40 mm: jaws and base clear the belt.
  EXPECT_FALSE(checker.Collides(CubeGrasp({0, 1, 0})));
}

TEST(TargetCheckTest, NeighboursAreLeftOutOfTheCheck) {
  // Movable neighbours are not obstacles of the check: a grasp whose open jaw overlaps one
  // is a target (touching it is what interference measures). The same solid as a fixed box
  // is an obstacle.
  const BlockOnBelt scene;
  TaskSpec task;
  task.object = scene.block;
  task.X_WO = scene.X_WO;
  task.environment = scene.belt;
  task.sampling.clearance = 0.01;
  Neighbour neighbour;
  neighbour.object = scene.block;
  neighbour.X_WN = Eigen::Translation3d(0.045, 0, 0.03);  // 5 mm gap: the +x jaw is in it
  task.neighbours.push_back(neighbour);
  const GraspRecord across_x = CubeGrasp({0, 1, 0});
  EXPECT_FALSE(TargetChecker(task, scene.gripper).Collides(across_x));
  task.environment.boxes.push_back({Eigen::Vector3d(0.04, 0.04, 0.06), neighbour.X_WN});
  EXPECT_TRUE(TargetChecker(task, scene.gripper).Collides(across_x));
}

}  // namespace
}  // namespace ge::grasp
