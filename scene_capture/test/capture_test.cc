#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "ge/core/error.h"
#include "ge/scene_capture/scene_capture.h"
#include "pcl_stages.h"
#include "test_scenes.h"

namespace ge::scene {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kDegree = M_PI / 180;

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

std::string Describe(const CaptureReport& r, double seconds) {
  std::ostringstream out;
  out << "points_in " << r.points_in << ", finite " << r.finite << ", cropped " << r.cropped
      << ", downsampled " << r.downsampled << ", inliers " << r.inliers << ", plane_found "
      << r.plane_found << ", plane_normal_A [" << r.plane_normal_A.transpose()
      << "], plane_offset_A " << r.plane_offset_A << ", plane_inliers " << r.plane_inliers
      << ", removed_parts " << r.removed_parts << ", inserted " << r.inserted
      << ", sensor_origin_W [" << r.sensor_origin_W.transpose() << "], occupied "
      << r.occupied_voxels << ", free " << r.free_voxels << ", " << seconds << " s\nX_WA\n"
      << r.X_WA.matrix();
  return out.str();
}

// The real table scan, cropped to 1.5 m from the camera as PCL's own tutorial does (the
// scan frame A is the camera's turned by its VIEWPOINT, 180 deg about x: depth is -z).
CaptureSettings TableSettings() {
  CaptureSettings settings;
  settings.crop = Eigen::AlignedBox3d(Eigen::Vector3d(-3, -3, -1.5), Eigen::Vector3d(3, 3, 0));
  return settings;
}

class RealScanTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scan_ = new Scan(ReadCloud(testing::RealScanPath()));
    const auto start = std::chrono::steady_clock::now();
    map_ = new SceneMap(Capture(*scan_, TableSettings(), {}, &report_));
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << "cropped table scan: " << Describe(report_, seconds_) << "\n";
  }
  static void TearDownTestSuite() {
    delete map_;
    delete scan_;
  }
  static Scan* scan_;
  static SceneMap* map_;
  static CaptureReport report_;
  static double seconds_;
};
Scan* RealScanTest::scan_ = nullptr;
SceneMap* RealScanTest::map_ = nullptr;
CaptureReport RealScanTest::report_;
double RealScanTest::seconds_ = 0;

TEST_F(RealScanTest, StageCounts) {
  const CaptureReport& r = report_;
  EXPECT_EQ(r.points_in, 307200);
  EXPECT_EQ(r.finite, 209280);
  EXPECT_EQ(r.cropped, 139897);  // PCL's tutorial: "after filtering has: 139897 data points"
  EXPECT_GT(r.downsampled, 9000);
  EXPECT_LT(r.downsampled, 11000);
  EXPECT_GT(r.inliers, 0.95 * r.downsampled);
  EXPECT_LT(r.inliers, r.downsampled);
  ASSERT_TRUE(r.plane_found);
  EXPECT_GT(r.plane_inliers, 0.8 * r.inliers);
  EXPECT_LT(r.plane_inliers, 0.95 * r.inliers);
  EXPECT_EQ(r.removed_parts, 0);
  EXPECT_EQ(r.inserted, r.inliers);
  EXPECT_GT(r.occupied_voxels, 6000);
  EXPECT_LT(r.occupied_voxels, 8000);
  EXPECT_GT(r.free_voxels, 200000);
  EXPECT_EQ(map_->Occupied("scan").VoxelCount(), r.occupied_voxels);
}

TEST_F(RealScanTest, LevelledTableIsHorizontalBelowTheSensor) {
  const CaptureReport& r = report_;
  // The table is 0.53 m in front of the camera, tilted about 57 deg from its optical axis.
  EXPECT_NEAR(r.plane_offset_A, -0.528, 0.01);
  EXPECT_NEAR(r.plane_normal_A.dot(Eigen::Vector3d::UnitZ()), std::cos(57 * kDegree), 0.03);
  EXPECT_GT(r.sensor_origin_W.z(), 0.5);
  EXPECT_NEAR(r.sensor_origin_W.z(), -r.plane_offset_A, 1e-6);
  EXPECT_TRUE(r.X_WA.linear().isUnitary(1e-9));
  EXPECT_GT(r.X_WA.linear().determinant(), 0);

  // A plane fitted afresh to the levelled points is z = 0.
  internal::Points levelled;
  for (const Eigen::Vector3d& p_S : scan_->points) {
    const Eigen::Vector3d p_A = scan_->X_AS * p_S;
    if (p_S.allFinite() && TableSettings().crop->contains(p_A)) levelled.push_back(r.X_WA * p_A);
  }
  const internal::PlaneFit fit = internal::FitPlane(internal::VoxelDownsample(levelled, 0.005),
                                                    TableSettings().plane_distance);
  ASSERT_TRUE(fit.found);
  EXPECT_LT(std::acos(std::abs(fit.normal.z())), 10 * kDegree);
  EXPECT_NEAR(fit.offset * (fit.normal.z() > 0 ? 1 : -1), 0.0, 0.005);

  // Most occupied voxels are the table's, at z = 0.
  const OccupancyMap map = map_->Occupied("scan");
  const auto on_table = std::count_if(map.cells.begin(), map.cells.end(),
                                      [](const auto& c) { return std::abs(c.centre.z()) < 0.01; });
  EXPECT_GT(on_table, 0.8 * map.cells.size());
}

TEST_F(RealScanTest, FindsTheMugAndAFreeSpotBesideIt) {
  const OccupancyMap map = map_->Occupied("scan");
  // The mug: what stands 1.5 to 20 cm above the table; its body's axis, the middle of its
  // rim (the ring above 9 cm: the handle, on its +x side, is lower).
  Eigen::AlignedBox3d mug, rim_box;
  int count = 0, rim = 0;
  for (const OccupancyMap::Cell& c : map.cells) {
    if (c.centre.z() > 0.015 && c.centre.z() < 0.2) {
      mug.extend(c.centre);
      ++count;
    }
    if (c.centre.z() > 0.09 && c.centre.z() < 0.2) {
      rim_box.extend(c.centre);
      ++rim;
    }
  }
  ASSERT_GT(count, 300);
  ASSERT_GT(rim, 50);
  const Eigen::Vector2d axis = rim_box.center().head<2>();
  const double height = mug.max().z() + map.resolution / 2;
  std::cout << "mug: axis (" << axis.x() << ", " << axis.y() << "), height " << height
            << ", rim diameter "
            << rim_box.sizes().head<2>().transpose() + Eigen::RowVector2d::Constant(map.resolution)
            << ", bounds [" << mug.min().transpose() << "] - [" << mug.max().transpose() << "]\n";
  EXPECT_NEAR(axis.x(), -0.01, 0.015);
  EXPECT_NEAR(axis.y(), -0.11, 0.015);
  EXPECT_GT(height, 0.09);
  EXPECT_LT(height, 0.12);

  // Free spots 13 cm from its axis: nothing above the table within 5 cm, and the table seen
  // over most of a 4 cm disc. The -x side (away from the handle) must be one.
  int free_spots = 0;
  bool minus_x_free = false;
  for (int i = 0; i < 8; ++i) {
    const double angle = i * M_PI / 4;
    const Eigen::Vector2d spot = axis + 0.13 * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    int above = 0, table = 0;
    for (const OccupancyMap::Cell& c : map.cells) {
      const double r = (c.centre.head<2>() - spot).norm();
      if (c.centre.z() > 0.01 && r < 0.05) ++above;
      if (std::abs(c.centre.z()) < 0.01 && r < 0.04) ++table;
    }
    const double disc_cells = M_PI * 0.04 * 0.04 / (map.resolution * map.resolution);
    if (above == 0 && table > 0.8 * disc_cells) {
      ++free_spots;
      minus_x_free |= i == 4;
      std::cout << "free spot: (" << spot.x() << ", " << spot.y() << "), " << table << " of "
                << disc_cells << " table voxels in its 4 cm disc\n";
    }
  }
  EXPECT_GE(free_spots, 2);
  EXPECT_TRUE(minus_x_free);
}

TEST_F(RealScanTest, SameInputSameBinaryTree) {
  const std::string dir = testing::FreshDir("determinism");
  map_->Save(dir + "/a.bt");
  CaptureReport again;
  Capture(*scan_, TableSettings(), {}, &again).Save(dir + "/b.bt");
  EXPECT_EQ(again.plane_inliers, report_.plane_inliers);
  const std::string a = ReadBytes(dir + "/a.bt");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == ReadBytes(dir + "/b.bt"));
}

// Uncropped, the dominant plane is the far background (about 1.9 m away), not the table.
TEST(RealScanUncroppedTest, DominantPlaneIsTheBackground) {
  const Scan scan = ReadCloud(testing::RealScanPath());
  CaptureReport r;
  const auto start = std::chrono::steady_clock::now();
  Capture(scan, CaptureSettings{}, {}, &r);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "whole scan: " << Describe(r, seconds) << "\n";
  EXPECT_EQ(r.cropped, r.finite);
  EXPECT_GT(r.downsampled, 31000);  // NOTES-deps: "voxelises (5 mm -> 33 k points)"
  EXPECT_LT(r.downsampled, 35000);
  ASSERT_TRUE(r.plane_found);
  EXPECT_LT(r.plane_offset_A, -1.5);
}

Scan SyntheticScan(int n, double value) {
  Scan scan;
  scan.source = "synthetic.pcd";
  for (int i = 0; i < n; ++i) {
    scan.points.emplace_back(value, i * 0.01, value);
  }
  return scan;
}

TEST(CaptureTest, AllNaNScan) {
  EXPECT_THAT([] { Capture(SyntheticScan(10, std::nan("")), CaptureSettings{}, {}, nullptr); },
              ThrowsMessage<InputError>(
                  HasSubstr("synthetic.pcd: no points left after dropping non-finite points")));
}

// The task loader and the command line validate the settings; Capture demands it.
TEST(CaptureDeathTest, BadResolutionIsAnInvariant) {
  for (const double resolution : {0.0, -0.01}) {
    CaptureSettings settings;
    settings.resolution = resolution;
    EXPECT_DEATH(Capture(SyntheticScan(10, 1), settings, {}, nullptr), "settings.IsValid()");
  }
}

TEST(CaptureTest, CropLeavingNothing) {
  CaptureSettings settings;
  settings.crop = Eigen::AlignedBox3d(Eigen::Vector3d(5, 5, 5), Eigen::Vector3d(6, 6, 6));
  EXPECT_THAT([&] { Capture(SyntheticScan(10, 1), settings, {}, nullptr); },
              ThrowsMessage<InputError>(
                  HasSubstr("synthetic.pcd: no points left after the crop box (capture.crop")));
}

// A tilted floor seen from above is levelled: z = 0 on it, the sensor above, and x along
// A's x.
TEST(CaptureTest, LevelsATiltedPlane) {
  Scan scan;
  scan.source = "tilted";
  const Eigen::Matrix3d R_AF =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const Eigen::Vector3d p_AF(0.1, -0.2, -0.7);
  for (int i = -30; i <= 30; ++i) {
    for (int j = -30; j <= 30; ++j) {
      scan.points.push_back(R_AF * Eigen::Vector3d(i * 0.01, j * 0.01, 0) + p_AF);
    }
  }
  for (int i = 0; i < 100; ++i) {  // clutter, above the floor
    scan.points.push_back(R_AF * Eigen::Vector3d(0.001 * i, 0.05, 0.02 + 0.001 * i) + p_AF);
  }
  CaptureSettings settings;
  settings.voxel_size = 0;
  settings.outlier_neighbours = 0;
  CaptureReport r;
  Capture(scan, settings, {}, &r);
  ASSERT_TRUE(r.plane_found);
  EXPECT_EQ(r.plane_inliers, 61 * 61);
  EXPECT_TRUE(
      r.plane_normal_A.isApprox(R_AF.col(2), 1e-5));  // towards the sensor at 0 (PCL: float)
  EXPECT_NEAR(r.plane_offset_A, R_AF.col(2).dot(p_AF), 1e-5);
  EXPECT_NEAR((r.X_WA * p_AF).z(), 0, 1e-6);
  EXPECT_NEAR((r.X_WA * (p_AF + R_AF.col(0))).z(), 0, 1e-5);
  EXPECT_NEAR((r.X_WA * p_AF).head<2>().norm(), 0, 1e-6);  // the inliers' centroid
  EXPECT_NEAR(r.sensor_origin_W.z(), -r.plane_offset_A, 1e-9);
  const Eigen::Vector3d& n = r.plane_normal_A;
  const Eigen::Vector3d x_A = r.X_WA.linear().row(0).transpose();  // W's x axis, in A
  EXPECT_TRUE(x_A.isApprox((Eigen::Vector3d::UnitX() - n.x() * n).normalized(), 1e-9));
}

// Points on a sphere: the best plane holds about 2 % of them, below the 10 % a table needs.
TEST(CaptureTest, NoDominantPlaneLeavesTheScanUnlevelled) {
  Scan scan;
  scan.source = "sphere";
  const int n = 500;
  for (int i = 0; i < n; ++i) {  // a Fibonacci sphere of radius 0.5 m, 1 m in front
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z);
    const double phi = i * M_PI * (3 - std::sqrt(5.0));
    scan.points.push_back(0.5 * Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z) +
                          Eigen::Vector3d(0, 0, -1));
  }
  CaptureSettings settings;
  settings.voxel_size = 0;
  settings.outlier_neighbours = 0;
  CaptureReport r;
  Capture(scan, settings, {}, &r);
  EXPECT_FALSE(r.plane_found);
  EXPECT_EQ(r.plane_inliers, 0);
  EXPECT_TRUE(r.X_WA.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(r.inserted, n);
}

}  // namespace
}  // namespace ge::scene
