#include "ge/collision/collision_world.h"

#include "gtest/gtest.h"

namespace ge::collision {
namespace {

Eigen::Isometry3d At(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

TEST(CollisionWorldTest, BoxAgainstMeshTouchesOnlyWhenOverlapping) {
  CollisionWorld world;
  world.Add(Shape::FromMesh(MakeBoxMesh({0.1, 0.1, 0.1})), Eigen::Isometry3d::Identity());
  const Shape probe = Shape::FromBox({0.02, 0.02, 0.02});
  EXPECT_TRUE(world.Collides({{probe, At(0.055, 0, 0)}}));    // straddles the +x face
  EXPECT_FALSE(world.Collides({{probe, At(0.0611, 0, 0)}}));  // 1 mm clear of it
  EXPECT_FALSE(world.Collides({{probe, At(0.2, 0.2, 0)}}));
}

TEST(CollisionWorldTest, MeshAgainstMeshAndAnyPartCounts) {
  CollisionWorld world;
  world.Add(Shape::FromMesh(MakeCylinderMesh(0.02, 0.1, 32)), At(0, 0, 0));
  const Shape jaw = Shape::FromMesh(MakeBoxMesh({0.02, 0.005, 0.05}));
  EXPECT_FALSE(world.Collides({{jaw, At(0.035, 0, 0.05)}}));
  EXPECT_TRUE(world.Collides({{jaw, At(0.035, 0, 0.05)}, {jaw, At(0.019, 0, 0.05)}}));
}

TEST(CollisionWorldTest, PlaneIsASolidHalfSpace) {
  CollisionWorld world;
  world.Add(Shape::FromPlane({Eigen::Vector3d::UnitZ(), 0.0}), Eigen::Isometry3d::Identity());
  const Shape probe = Shape::FromBox({0.01, 0.01, 0.01});
  EXPECT_TRUE(world.Collides({{probe, At(0, 0, -1.0)}}));  // deep below the surface
  EXPECT_TRUE(world.Collides({{probe, At(0, 0, 0.004)}}));
  EXPECT_FALSE(world.Collides({{probe, At(0, 0, 0.006)}}));
}

}  // namespace
}  // namespace ge::collision
