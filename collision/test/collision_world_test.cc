#include "ge/collision/collision_world.h"

#include <thread>

#include "ge/collision/gripper_geometry.h"
#include "ge/collision/solid_world.h"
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

// 10 mm cells: two beside each other at the origin and a 40 mm merged leaf, all on the
// octree's grid (a leaf of 4 cells starts at a multiple of 4 cells).
OccupancyMap FewCells() {
  OccupancyMap map;
  map.resolution = 0.01;
  map.cells = {
      {{0.005, 0.005, 0.005}, 0.01}, {{0.015, 0.005, 0.005}, 0.01}, {{0.1, 0.1, 0.02}, 0.04}};
  return map;
}

TEST(CollisionWorldTest, OccupiedCellsCollideAndFreeSpaceBesideDoesNot) {
  CollisionWorld world;
  world.Add(Shape::FromOccupancy(FewCells()), Eigen::Isometry3d::Identity());
  const Shape box = Shape::FromBox({0.004, 0.004, 0.004});
  const Shape mesh = Shape::FromMesh(MakeBoxMesh({0.004, 0.004, 0.004}));
  for (const Shape& probe : {box, mesh}) {
    EXPECT_TRUE(world.Collides({{probe, At(0.015, 0.005, 0.005)}}));
    EXPECT_TRUE(world.Collides({{probe, At(0.021, 0.005, 0.005)}}));   // straddles the +x face
    EXPECT_FALSE(world.Collides({{probe, At(0.023, 0.005, 0.005)}}));  // 1 mm clear of it
    EXPECT_FALSE(world.Collides({{probe, At(0.005, 0.015, 0.005)}}));  // the free cell beside
  }
}

TEST(CollisionWorldTest, MergedLeafIsSolidThroughout) {
  CollisionWorld world;
  world.Add(Shape::FromOccupancy(FewCells()), Eigen::Isometry3d::Identity());
  const Shape box = Shape::FromBox({0.002, 0.002, 0.002});
  const Shape mesh = Shape::FromMesh(MakeBoxMesh({0.002, 0.002, 0.002}));
  for (const Shape& probe : {box, mesh}) {
    EXPECT_TRUE(world.Collides({{probe, At(0.1, 0.1, 0.02)}}));       // its centre
    EXPECT_TRUE(world.Collides({{probe, At(0.083, 0.117, 0.037)}}));  // a corner cell
    EXPECT_FALSE(world.Collides({{probe, At(0.1, 0.1, 0.043)}}));     // 2 mm above it
  }
}

TEST(CollisionWorldTest, GripperAboveAMapSlabIsClearAndLoweredIntoItCollides) {
  OccupancyMap slab;  // 0.2 x 0.2 m, two 5 mm voxels thick, top at z = 0
  slab.resolution = 0.005;
  for (int i = -20; i < 20; ++i) {
    for (int j = -20; j < 20; ++j) {
      for (int k = -2; k < 0; ++k)
        slab.cells.push_back({0.005 * (Eigen::Vector3d(i, j, k).array() + 0.5).matrix(), 0.005});
    }
  }
  CollisionWorld world;
  world.Add(Shape::FromOccupancy(slab), Eigen::Isometry3d::Identity());
  const GripperGeometry gripper(GripperDesign{});
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const double tips = GripperDesign{}.tcp_offset;  // fingertips this far below the TCP
  X_WG.translation() = Eigen::Vector3d(0, 0, tips + 0.002);
  EXPECT_FALSE(world.Collides(gripper.Place(X_WG, 0.05)));
  X_WG.translation().z() = tips - 0.002;
  EXPECT_TRUE(world.Collides(gripper.Place(X_WG, 0.05)));
}

TEST(CollisionWorldTest, MapQueriesFromManyThreadsGiveTheSameAnswers) {
  CollisionWorld world;
  world.Add(Shape::FromOccupancy(FewCells()), Eigen::Isometry3d::Identity());
  const Shape probe = Shape::FromMesh(MakeBoxMesh({0.006, 0.006, 0.006}));
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 30; ++j) poses.push_back(At(0.004 * i, 0.004 * j, 0.01));
  }
  auto answers = [&] {
    std::vector<bool> hits;
    for (const Eigen::Isometry3d& X : poses) hits.push_back(world.Collides({{probe, X}}));
    return hits;
  };
  const std::vector<bool> expected = answers();
  ASSERT_GT(std::count(expected.begin(), expected.end(), true), 0);
  ASSERT_GT(std::count(expected.begin(), expected.end(), false), 0);
  constexpr int kThreads = 8;
  std::vector<std::vector<bool>> got(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int round = 0; round < 5; ++round) got[t] = answers();
    });
  }
  for (std::thread& t : threads) t.join();
  for (const std::vector<bool>& hits : got) EXPECT_EQ(hits, expected);
}

}  // namespace
}  // namespace ge::collision

namespace ge::collision {
namespace {

// A task that names a map must have it resolved (scene::ResolveMap) before any check is
// built, or the checks would run without the map's obstacles.
TEST(SolidWorldDeathTest, AnUnresolvedNamedMapIsABug) {
  Environment named;
  named.octomap_file = "cell.bt";
  SolidWorld solids;
  EXPECT_DEATH(solids.AddEnvironment(named), "MapResolved");
  // Resolved, even to a map with no occupied voxel, it is fine.
  named.map.resolution = 0.005;
  solids.AddEnvironment(named);
  EXPECT_FALSE(solids.Collides({}));
}

}  // namespace
}  // namespace ge::collision
