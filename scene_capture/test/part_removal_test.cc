#include "part_removal.h"

#include <gtest/gtest.h>

#include <random>

#include "ge/scene_capture/scene_capture.h"
#include "test_scenes.h"

namespace ge::scene {
namespace {

TEST(ClosestPointOnTriangleTest, RegionsOfTheTriangle) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  using internal::ClosestPointOnTriangle;
  EXPECT_TRUE(
      ClosestPointOnTriangle({0.2, 0.2, 0.5}, a, b, c).isApprox(Eigen::Vector3d(0.2, 0.2, 0)));
  EXPECT_TRUE(ClosestPointOnTriangle({-1, -1, 0}, a, b, c).isApprox(a));
  EXPECT_TRUE(ClosestPointOnTriangle({2, -0.5, 1}, a, b, c).isApprox(b));
  EXPECT_TRUE(ClosestPointOnTriangle({0.5, -1, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0, 0)));
  EXPECT_TRUE(ClosestPointOnTriangle({1, 1, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0.5, 0)));
}

// A floor with a box part standing on it; the part's own points (and the floor just around
// and under it) go, the rest of the floor stays, and the map holds nothing inside the part.
TEST(PartRemovalTest, RemovesThePartKeepsTheFloor) {
  testing::PlacedBox part{Eigen::Vector3d(0.06, 0.04, 0.05), Eigen::Isometry3d::Identity()};
  part.X_WB.rotate(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  part.X_WB.translation() = Eigen::Vector3d(0.05, 0.02, 0.025);
  const TriangleMesh part_mesh_B = MakeBoxMesh(part.size);

  const Eigen::Vector3d p_WS(0, 0, 0.6);
  Scan scan;
  scan.source = "part_scene";
  scan.X_AS.translation() = p_WS;
  int floor_points = 0;
  for (int i = -40; i < 40; ++i) {
    for (int j = -40; j < 40; ++j) {
      scan.points.push_back(Eigen::Vector3d((i + 0.5) * 0.005, (j + 0.5) * 0.005, 0) - p_WS);
      ++floor_points;
    }
  }
  for (const Eigen::Vector3d& p : testing::SampleBoxSurface(part, 0.003)) {
    scan.points.push_back(p - p_WS);
  }
  const int part_points = static_cast<int>(scan.points.size()) - floor_points;

  CaptureSettings settings;
  settings.level = false;
  settings.voxel_size = 0;
  settings.outlier_neighbours = 0;
  settings.remove_tolerance = 0.004;
  CaptureReport report;
  const SceneMap map = Capture(scan, settings, {{&part_mesh_B, part.X_WB}}, &report);
  EXPECT_GE(report.removed_parts, part_points);
  // Besides its own: the floor under the 6 x 4 cm footprint and a 4 mm band round it.
  EXPECT_LT(report.removed_parts, part_points + (0.068 * 0.048) / (0.005 * 0.005) + 10);

  const Eigen::Isometry3d X_BW = part.X_WB.inverse();
  int floor_cells = 0;
  for (const OccupancyMap::Cell& cell : map.Occupied("part").cells) {
    const Eigen::Vector3d p_B = X_BW * cell.centre;
    EXPECT_FALSE((p_B.cwiseAbs().array() < (part.size / 2).array()).all())
        << "occupied inside the part at " << cell.centre.transpose();
    floor_cells += std::abs(cell.centre.z()) < 0.005;
  }
  EXPECT_GE(floor_cells, 0.9 * (floor_points - 0.06 * 0.04 / (0.005 * 0.005)));

  // Without the part its points stay.
  CaptureReport without;
  Capture(scan, settings, {}, &without);
  EXPECT_EQ(without.removed_parts, 0);
  EXPECT_EQ(without.inserted, static_cast<std::int64_t>(scan.points.size()));
}

TEST(PartRemovalTest, RemovesPointsInsideTheVolume) {
  const TriangleMesh box = MakeBoxMesh(Eigen::Vector3d(0.2, 0.2, 0.2));
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();
  X_WM.translation() = Eigen::Vector3d(1, 0, 0);
  std::vector<Eigen::Vector3d> points = {{1, 0, 0}, {1.05, 0.05, -0.05}, {1.2, 0, 0}, {0, 0, 0}};
  EXPECT_EQ(internal::RemovePartPoints({{&box, X_WM}}, 0.0, &points), 2);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0], Eigen::Vector3d(1.2, 0, 0));  // not inside: on the surface, tolerance 0
}

// A scan's worth of points against a ~1 k-triangle part, most of them near it. (Its speed is
// not asserted here: a sanitizer build runs it several times slower.)
TEST(PartRemovalTest, AScanAgainstAThousandTriangles) {
  const TriangleMesh cylinder = MakeCylinderMesh(0.04, 0.1, 256);
  ASSERT_GT(cylinder.triangles.size(), 1000u);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xy(-0.1, 0.1), z(-0.02, 0.12);
  std::vector<Eigen::Vector3d> points(33000);
  for (Eigen::Vector3d& p : points) p = Eigen::Vector3d(xy(rng), xy(rng), z(rng));
  const std::int64_t removed =
      internal::RemovePartPoints({{&cylinder, Eigen::Isometry3d::Identity()}}, 0.005, &points);
  // The cylinder grown by 5 mm fills about 0.045^2 pi 0.11 of the 0.2^2 0.14 box: ~12 %.
  EXPECT_GT(removed, 0.09 * 33000);
  EXPECT_LT(removed, 0.15 * 33000);
}

}  // namespace
}  // namespace ge::scene
