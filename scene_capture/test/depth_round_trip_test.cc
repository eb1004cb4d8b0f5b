// Acceptance: a box scene rendered to a depth image with our own ray caster, read back and
// captured, gives a map on the boxes' surfaces, covering what the camera saw, with the air
// in front of them carved free.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <tuple>

#include "ge/scene_capture/scene_capture.h"
#include "test_scenes.h"

namespace ge::scene {
namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr CameraIntrinsics kCamera{500, 500, 159.5, 119.5};
constexpr double kCameraHeight = 0.8;  // m above the floor's top
constexpr double kResolution = 0.005;

std::vector<testing::PlacedBox> Boxes() {
  Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();
  X_WA.rotate(Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitZ()));
  X_WA.translation() = Eigen::Vector3d(0.08, 0.05, 0.03);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(-0.1, -0.04, 0.05);
  Eigen::Isometry3d X_WF = Eigen::Isometry3d::Identity();
  X_WF.translation() = Eigen::Vector3d(0, 0, -0.01);
  return {{Eigen::Vector3d(0.6, 0.45, 0.02), X_WF},  // the floor slab, top at z = 0
          {Eigen::Vector3d(0.10, 0.08, 0.06), X_WA},
          {Eigen::Vector3d(0.05, 0.12, 0.10), X_WB}};
}

using Key = std::tuple<long, long, long>;
Key KeyOf(const Eigen::Vector3d& p) {
  return {std::lround(std::floor(p.x() / kResolution)),
          std::lround(std::floor(p.y() / kResolution)),
          std::lround(std::floor(p.z() / kResolution))};
}

class DepthRoundTripTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    mesh_ = new TriangleMesh(testing::BoxesMesh(Boxes()));
    depth_ = new std::vector<float>(
        testing::RenderDepth(*mesh_, testing::LookDown(kCameraHeight), kCamera, kWidth, kHeight));
  }
  static void TearDownTestSuite() {
    delete mesh_;
    delete depth_;
  }

  // Reads `image`, captures it and checks the map against the boxes.
  void CheckRoundTrip(const std::string& image, double quantisation) {
    const Scan scan = ReadDepthImage(image, kCamera);
    CaptureSettings settings;
    settings.X_AS = testing::LookDown(kCameraHeight);
    settings.level = false;
    settings.voxel_size = 0;
    settings.outlier_neighbours = 0;
    settings.resolution = kResolution;
    Scan posed = scan;
    posed.X_AS = *settings.X_AS;
    CaptureReport report;
    const SceneMap map = Capture(posed, settings, {}, &report);
    EXPECT_EQ(report.points_in, kWidth * kHeight);  // every ray hits the floor at least
    EXPECT_EQ(report.inserted, report.points_in);
    EXPECT_TRUE(report.sensor_origin_W.isApprox(Eigen::Vector3d(0, 0, kCameraHeight)));

    // (a) occupied voxel centres lie on a box surface.
    const OccupancyMap occupied = map.Occupied(image);
    ASSERT_FALSE(occupied.empty());
    std::set<Key> keys;
    int near_surface = 0;
    for (const OccupancyMap::Cell& cell : occupied.cells) {
      if (testing::DistanceToMesh(*mesh_, cell.centre) <= kResolution + quantisation) {
        ++near_surface;
      }
      // A merged leaf covers all its finest voxels.
      const int n = static_cast<int>(std::lround(cell.size / kResolution));
      const Eigen::Vector3d corner = cell.centre - Eigen::Vector3d::Constant(cell.size / 2);
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          for (int k = 0; k < n; ++k) {
            keys.insert(KeyOf(corner + kResolution * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5)));
          }
        }
      }
    }
    EXPECT_GE(near_surface, 0.95 * occupied.cells.size());

    // (b) the camera-visible surface (the rendered points) has an occupied voxel within one
    // resolution.
    int seen = 0, covered = 0;
    for (std::size_t i = 0; i < scan.points.size(); i += 7) {
      const Eigen::Vector3d p = *settings.X_AS * scan.points[i];
      const auto [x, y, z] = KeyOf(p);
      bool found = false;
      for (long dx = -1; dx <= 1 && !found; ++dx) {
        for (long dy = -1; dy <= 1 && !found; ++dy) {
          for (long dz = -1; dz <= 1 && !found; ++dz) {
            found = keys.count({x + dx, y + dy, z + dz}) > 0;
          }
        }
      }
      ++seen;
      covered += found;
    }
    EXPECT_GE(covered, 0.90 * seen);
    std::cout << image << ": " << occupied.cells.size() << " occupied leaves, "
              << 100.0 * near_surface / occupied.cells.size() << " % on a surface; "
              << 100.0 * covered / seen << " % of the seen surface covered\n";

    // (c) the air between the camera and box A's top is carved free, not unknown; the top
    // itself is occupied.
    const std::string bt = image + ".bt";
    map.Save(bt);
    octomap::OcTree tree(0.1);
    ASSERT_TRUE(tree.readBinary(bt));
    const Eigen::Vector3d camera(0, 0, kCameraHeight), top_A(0.08, 0.05, 0.06);
    for (const double s : {0.2, 0.5, 0.9}) {
      const Eigen::Vector3d p = camera + s * (top_A - camera);
      const octomap::OcTreeNode* node = tree.search(p.x(), p.y(), p.z());
      ASSERT_NE(node, nullptr) << "unknown at " << p.transpose();
      EXPECT_FALSE(tree.isNodeOccupied(node)) << p.transpose();
    }
    const octomap::OcTreeNode* top = tree.search(0.08, 0.05, 0.0599);
    ASSERT_NE(top, nullptr);
    EXPECT_TRUE(tree.isNodeOccupied(top));
    // Below the floor is never seen: unknown.
    EXPECT_EQ(tree.search(0.0, 0.0, -0.05), nullptr);
  }

  static TriangleMesh* mesh_;
  static std::vector<float>* depth_;
};

TriangleMesh* DepthRoundTripTest::mesh_ = nullptr;
std::vector<float>* DepthRoundTripTest::depth_ = nullptr;

TEST_F(DepthRoundTripTest, SixteenBitPngInMillimetres) {
  const std::string dir = testing::FreshDir("round_trip_png");
  cv::Mat image(kHeight, kWidth, CV_16UC1);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      image.at<std::uint16_t>(v, u) =
          static_cast<std::uint16_t>(std::lround((*depth_)[v * kWidth + u] * 1000));
    }
  }
  ASSERT_TRUE(cv::imwrite(dir + "/boxes.png", image));
  CheckRoundTrip(dir + "/boxes.png", 0.0005);
}

TEST_F(DepthRoundTripTest, FloatTiffAndExrInMetres) {
  const std::string dir = testing::FreshDir("round_trip_float");
  setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 0);
  const cv::Mat image(kHeight, kWidth, CV_32FC1, depth_->data());
  for (const char* name : {"/boxes.tiff", "/boxes.exr"}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(cv::imwrite(dir + name, image));
    CheckRoundTrip(dir + name, 1e-6);
  }
}

}  // namespace
}  // namespace ge::scene
