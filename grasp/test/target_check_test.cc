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
  const TargetChecker checker(cube, gripper, 0.01);
  // From the top: the jaws straddle the cube with 5 mm to spare on each side.
  EXPECT_FALSE(checker.Collides(CubeGrasp({0, 0, -1})));
  // No clearance and a width above the opening: the jaws sit inside the faces.
  const TargetChecker tight(cube, gripper, -0.002);
  EXPECT_TRUE(tight.Collides(CubeGrasp({0, 0, -1})));
}

TEST(TargetCheckTest, BaseAcrossALongBarCollides) {
  // The jaws clear a 30 mm bar, but the base behind them cuts right through it.
  const ObjectModel bar = MakeObjectModel("bar", MakeBoxMesh({0.03, 0.03, 0.4}), 1, 0.5);
  const collision::GripperGeometry gripper(Standard());
  const TargetChecker checker(bar, gripper, 0.01);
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
  const TargetChecker checker(block, gripper, 0.01);
  EXPECT_TRUE(checker.Collides(CubeGrasp({0, 0, -1})));
}

TEST(TargetCheckTest, OpeningIsWidthPlusClearanceCapped) {
  const GripperDesign g = Standard();
  EXPECT_DOUBLE_EQ(TargetOpening(g, 0.04, 0.01), 0.05);
  EXPECT_DOUBLE_EQ(TargetOpening(g, 0.095, 0.01), 0.1);
}

TEST(TargetCheckTest, FindTargetsKeepsOrderAndDropsColliders) {
  const ObjectModel cube = MakeObjectModel("cube", MakeBoxMesh({0.04, 0.04, 0.04}), 1, 0.5);
  const collision::GripperGeometry gripper(Standard());
  const TargetChecker checker(cube, gripper, 0.01);
  std::vector<GraspRecord> samples = {CubeGrasp({0, 0, -1}), CubeGrasp({0, 0, -1})};
  samples[0].id = 4;
  samples[1].id = 9;
  // 90 mm below the centre, the base (80-110 mm behind the TCP) is in the cube.
  samples[1].X_OG.translation() = Eigen::Vector3d(0, 0, -0.09);
  const std::vector<GraspRecord> targets = FindTargets(samples, checker, 2);
  ASSERT_EQ(targets.size(), 1u);
  EXPECT_EQ(targets[0].id, 4);
}

}  // namespace
}  // namespace ge::grasp
