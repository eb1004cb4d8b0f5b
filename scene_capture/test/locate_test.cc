#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "ge/core/error.h"
#include "ge/core/object_model.h"
#include "ge/core/task_spec.h"
#include "ge/scene_capture/scene_capture.h"
#include "test_scenes.h"

namespace ge::scene {
namespace {

constexpr CameraIntrinsics kCamera{150, 150, 79.5, 59.5};  // 56° across: the whole scene

double YawDeg(const Eigen::Isometry3d& X) {
  return std::atan2(X.linear()(1, 0), X.linear()(0, 0)) * 180 / M_PI;
}

// A box's yaw is defined modulo 180°: the difference of two, folded into [0, 90].
double YawDifferenceDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const double d = std::fmod(std::abs(YawDeg(a) - YawDeg(b)), 180.0);
  return std::min(d, 180 - d);
}

// The points a camera 0.7 m above the floor, tilted 30°, sees of `boxes` standing on it
// (the floor itself is left out: the scan is already levelled).
LevelledScan ScanOf(const std::vector<testing::PlacedBox>& boxes) {
  Eigen::Isometry3d X_WC = testing::LookDown(0.7);
  X_WC.linear() = X_WC.linear() * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX());
  X_WC.translation().y() = -0.35;
  const std::vector<float> depth =
      testing::RenderDepth(testing::BoxesMesh(boxes), X_WC, kCamera, 160, 120);
  LevelledScan scan;
  scan.source = "rendered.png";
  for (int i = 0; i < 160 * 120; ++i) {
    const double z = depth[static_cast<std::size_t>(i)];
    if (z <= 0) continue;
    const int row = i / 160;
    const double u = i % 160, v = row;
    const Eigen::Vector3d p_C((u - kCamera.cx) * z / kCamera.fx, (v - kCamera.cy) * z / kCamera.fy,
                              z);
    scan.points_W.push_back(X_WC * p_C);
  }
  scan.report.sensor_origin_W = X_WC.translation();
  return scan;
}

testing::PlacedBox Standing(const Eigen::Vector3d& size, double x, double y, double yaw_deg) {
  Eigen::Isometry3d X_WB(Eigen::Translation3d(x, y, size.z() / 2));
  X_WB.rotate(Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()));
  return {size, X_WB};
}

const TriangleMesh kNoPart;

TEST(LocateBoxTest, FitsTheClusterThatMatchesTheSizeRange) {
  const testing::PlacedBox carton = Standing({0.20, 0.12, 0.10}, 0.05, 0.02, 30);
  const testing::PlacedBox block = Standing({0.30, 0.25, 0.22}, -0.25, 0.05, -10);
  LevelledScan scan = ScanOf({carton, block});
  const std::size_t before = scan.points_W.size();
  LocateSettings locate;
  locate.size =
      Eigen::AlignedBox3d(Eigen::Vector3d(0.1, 0.06, 0.05), Eigen::Vector3d(0.25, 0.2, 0.15));
  const std::vector<LocatedPart> found = LocateParts(locate, kNoPart, &scan);
  ASSERT_EQ(found.size(), 1u);
  const LocatedPart& box = found[0];
  EXPECT_EQ(box.shape, "box");
  EXPECT_NEAR(box.size.x(), 0.20, 0.01);
  EXPECT_NEAR(box.size.y(), 0.12, 0.01);
  EXPECT_NEAR(box.size.z(), 0.10, 0.005);
  EXPECT_LT((box.X_WO.translation() - carton.X_WB.translation()).head<2>().norm(), 0.01);
  EXPECT_NEAR(box.X_WO.translation().z(), box.size.z() / 2, 1e-9);  // it stands on the plane
  EXPECT_LT(YawDifferenceDeg(box.X_WO, carton.X_WB), 2.0);
  EXPECT_LT(box.rms, 0.003);
  // Its cluster left the scan; the block's stays there.
  EXPECT_EQ(scan.points_W.size(), before - static_cast<std::size_t>(box.points));
}

TEST(LocateBoxTest, NearPicksTheNearestOfTwoLikeBoxes) {
  const testing::PlacedBox left = Standing({0.15, 0.10, 0.08}, -0.15, 0, 0);
  const testing::PlacedBox right = Standing({0.15, 0.10, 0.08}, 0.15, 0, 45);
  for (const testing::PlacedBox& wanted : {left, right}) {
    LevelledScan scan = ScanOf({left, right});
    LocateSettings locate;
    locate.near = wanted.X_WB.translation() + Eigen::Vector3d(0.03, 0.02, 0);
    const std::vector<LocatedPart> found = LocateParts(locate, kNoPart, &scan);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_LT((found[0].X_WO.translation() - wanted.X_WB.translation()).head<2>().norm(), 0.01);
  }
}

TEST(LocateBoxTest, MovableOthersBecomeFittedBoxes) {
  const testing::PlacedBox carton = Standing({0.20, 0.12, 0.10}, 0.05, 0.02, 30);
  const testing::PlacedBox block = Standing({0.30, 0.25, 0.22}, -0.25, 0.05, -10);
  LevelledScan scan = ScanOf({carton, block});
  LocateSettings locate;
  locate.near = carton.X_WB.translation();
  locate.others = "movable";
  const std::vector<LocatedPart> found = LocateParts(locate, kNoPart, &scan);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_LT((found[1].X_WO.translation() - block.X_WB.translation()).head<2>().norm(), 0.02);
  EXPECT_NEAR(found[1].size.z(), 0.22, 0.01);
  // Both boxes' clusters left the scan: what stays above the plane is too few to be a part.
  const auto above =
      std::count_if(scan.points_W.begin(), scan.points_W.end(),
                    [&](const Eigen::Vector3d& p) { return p.z() >= locate.min_height; });
  EXPECT_LT(above, locate.min_points);

  TaskSpec task;
  task.object = MakeObjectModel("carton", MakeBoxMesh(Eigen::Vector3d::Ones()), 0.3, 0.6);
  PlaceLocatedParts(found, &task);
  EXPECT_TRUE(task.X_WO.isApprox(found[0].X_WO));
  EXPECT_TRUE(task.object.mesh.Bounds().sizes().isApprox(found[0].size));
  EXPECT_EQ(task.object.mass, 0.3);
  EXPECT_EQ(task.object.friction, 0.6);
  ASSERT_EQ(task.neighbours.size(), 1u);
  EXPECT_TRUE(task.neighbours[0].X_WN.isApprox(found[1].X_WO));
  EXPECT_TRUE(task.neighbours[0].object.mesh.Bounds().sizes().isApprox(found[1].size));
}

TEST(LocateBoxTest, ASizeRangeNoClusterFitsIsTheUsersError) {
  LevelledScan scan = ScanOf({Standing({0.20, 0.12, 0.10}, 0.05, 0.02, 30)});
  LocateSettings locate;
  locate.size = Eigen::AlignedBox3d(Eigen::Vector3d(0.3, 0.3, 0.3), Eigen::Vector3d(1, 1, 1));
  try {
    LocateParts(locate, kNoPart, &scan);
    FAIL() << "no cluster fits";
  } catch (const PartNotFound& e) {
    EXPECT_THAT(e.what(), ::testing::StartsWith("rendered.png: locate found no part: no "
                                                "cluster's box lies within locate.size (300 x "
                                                "300 x 300 mm to 1000 x 1000 x 1000 mm); the "
                                                "largest of the 1 clusters are 19"));
  }
}

TEST(LocateBoxTest, AScanWithNothingAboveThePlaneIsTheUsersError) {
  LevelledScan scan;
  scan.source = "floor.pcd";
  for (int i = 0; i < 100; ++i) scan.points_W.emplace_back(0.01 * i, 0, 0.002);
  EXPECT_THROW(LocateParts(LocateSettings(), kNoPart, &scan), PartNotFound);
}

// The three real frames of ../shared/data/recorded/kinect_box_laptop, as the example task
// reads them. The sensor was held by hand: between frames the scene moves 1-3 cm in its
// view (the laptop's fitted screen as much as the box). So the box is judged against the
// scene: its pose relative to the laptop's, found as a movable other, in the levelled frame.
TEST(LocateBoxTest, TheRecordedBoxIsTheSameInEveryFrame) {
  const TaskSpec task = LoadTaskFile(GE_SOURCE_DIR "/data/tasks/recorded_box.yaml");
  const std::vector<TaskSpec> frames = ExpandRecordings(task);
  ASSERT_EQ(frames.size(), 3u);
  std::vector<LocatedPart> boxes;
  std::vector<Eigen::Isometry3d> X_LB;  // the box in the laptop's frame
  for (const TaskSpec& frame : frames) {
    const CaptureSettings& settings = *frame.environment.capture;
    LevelledScan scan = CleanAndLevel(ReadScan(settings), settings);
    ASSERT_TRUE(scan.report.plane_found) << frame.name;
    LocateSettings locate = *frame.locate;
    locate.others = "movable";
    const std::vector<LocatedPart> found = LocateParts(locate, kNoPart, &scan);
    ASSERT_GE(found.size(), 2u) << frame.name;
    // The laptop: the longest of the others that is as tall as its open screen.
    const LocatedPart* laptop = nullptr;
    for (std::size_t i = 1; i < found.size(); ++i) {
      if (found[i].size.z() > 0.2 && (!laptop || found[i].size.x() > laptop->size.x())) {
        laptop = &found[i];
      }
    }
    ASSERT_NE(laptop, nullptr) << frame.name;
    boxes.push_back(found[0]);
    X_LB.push_back(laptop->X_WO.inverse() * found[0].X_WO);
    const Eigen::Vector3d t = 1e3 * found[0].X_WO.translation();
    const Eigen::Vector3d l = 1e3 * X_LB.back().translation();
    std::printf(
        "%s: %.1f x %.1f x %.1f mm at (%.1f, %.1f, %.1f) mm, yaw %.2f deg, %lld points, "
        "RMS %.2f mm; from the laptop (%.1f, %.1f, %.1f) mm, yaw %.2f deg\n",
        frame.name.c_str(), 1e3 * found[0].size.x(), 1e3 * found[0].size.y(),
        1e3 * found[0].size.z(), t.x(), t.y(), t.z(), YawDeg(found[0].X_WO),
        static_cast<long long>(found[0].points), 1e3 * found[0].rms, l.x(), l.y(), l.z(),
        YawDeg(X_LB.back()));
  }
  for (std::size_t i = 1; i < boxes.size(); ++i) {
    EXPECT_LT((boxes[i].size - boxes[0].size).cwiseAbs().maxCoeff(), 0.01) << i;
    EXPECT_LT((X_LB[i].translation() - X_LB[0].translation()).norm(), 0.01) << i;
    EXPECT_LT(YawDifferenceDeg(X_LB[i], X_LB[0]), 5.0) << i;
  }
  // A box, not the laptop beside it, and wider than the reference gripper's 100 mm.
  EXPECT_GT(boxes[0].size.x(), 0.15);
  EXPECT_LT(boxes[0].size.x(), 0.30);
  EXPECT_GT(boxes[0].size.y(), 0.10);
  EXPECT_LT(boxes[0].size.y(), 0.20);
  EXPECT_GT(boxes[0].size.z(), 0.05);
  EXPECT_LT(boxes[0].size.z(), 0.15);
}

}  // namespace
}  // namespace ge::scene
