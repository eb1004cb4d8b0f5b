// End-to-end: `gripper-eval capture` on the real table scan, and its refusals of bad input.

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "gtest/gtest.h"
#include "temp_files.h"
#include "tool_runner.h"

namespace ge {
namespace {

using testing::ReadFile;
using testing::RunTool;

const char kTask[] = "object: {shape: {type: cylinder, radius_mm: 20, height_mm: 100}}\n";

class CaptureBadInput : public ::testing::Test {
 protected:
  CaptureBadInput() : task_(dir_.Write("task.yaml", kTask)), out_(dir_.Path("scene.bt")) {}

  // Runs capture with `args`; it must exit 2 with a message holding `file` and `reason`,
  // and write no map.
  void ExpectRefused(const std::string& args, const std::string& file, const std::string& reason) {
    const testing::RunResult r = RunTool("capture --task " + task_ + " " + args + " --out " + out_);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(file), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(reason), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(out_)) << args;
    EXPECT_FALSE(std::filesystem::exists(out_ + ".tmp")) << args;
  }

  testing::TempDir dir_;
  std::string task_;
  std::string out_;
};

std::string AsciiPcd(const std::string& points, int count) {
  return "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " +
         std::to_string(count) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
         std::to_string(count) + "\nDATA ascii\n" + points;
}

TEST_F(CaptureBadInput, EmptyCloud) {
  const std::string cloud = dir_.Write("empty.pcd", AsciiPcd("", 0));
  ExpectRefused("--cloud " + cloud, "empty.pcd", "no points");
}

TEST_F(CaptureBadInput, AllNanCloud) {
  const std::string cloud = dir_.Write("nan.pcd", AsciiPcd("nan nan nan\nnan nan nan\n", 2));
  ExpectRefused("--cloud " + cloud, "nan.pcd", "no points left");
}

TEST_F(CaptureBadInput, TruncatedPcd) {
  const std::string whole =
      ReadFile(testing::SharedData("clouds/pcl_table_scene_mug_stereo_textured.pcd"));
  ASSERT_GT(whole.size(), 200000u);
  const std::string cloud = dir_.Write("cut.pcd", whole.substr(0, 200000));
  ExpectRefused("--cloud " + cloud, "cut.pcd", "cut.pcd: ");
}

TEST_F(CaptureBadInput, DepthImageOfTheWrongType) {
  const std::string image = dir_.Path("rgb.png");
  ASSERT_TRUE(cv::imwrite(image, cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 20, 30))));
  const std::string k = dir_.Write("k.yaml", "fx: 50\nfy: 50\ncx: 32\ncy: 24\n");
  ExpectRefused("--depth " + image + " --intrinsics " + k, "rgb.png", "8-bit");
}

TEST_F(CaptureBadInput, ResolutionNotPositive) {
  const std::string cloud = dir_.Write("ok.pcd", AsciiPcd("0 0 1\n0.1 0 1\n0 0.1 1\n", 3));
  ExpectRefused("--cloud " + cloud + " --resolution -0.005", "resolution", "must be positive");
  const std::string task = dir_.Write("task0.yaml", std::string(kTask) +
                                                        "environment:\n  capture: {cloud: ok.pcd, "
                                                        "resolution: 0}\n");
  const testing::RunResult r = RunTool("capture --task " + task + " --out " + out_);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("task0.yaml:3:40: environment.capture.resolution (0) must be positive"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(out_));
}

TEST_F(CaptureBadInput, IntrinsicsMissingAKey) {
  const std::string image = dir_.Path("depth.png");
  ASSERT_TRUE(cv::imwrite(image, cv::Mat(48, 64, CV_16UC1, cv::Scalar(800))));
  const std::string k = dir_.Write("k.yaml", "fx: 50\nfy: 50\ncx: 32\n");
  ExpectRefused("--depth " + image + " --intrinsics " + k, "k.yaml:1:1", "cy");
}

TEST(Capture, TableScanPrintsEveryStageAndWritesTheMap) {
  testing::TempDir dir;
  const std::string out = dir.Path("table.bt");
  const testing::RunResult r =
      RunTool("capture --task data/tasks/scan_table_rotorcap.yaml --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* stage : {"points in", "finite", "voxel grid", "outliers removed", "plane",
                            "on object/neighbours", "map voxels"}) {
    EXPECT_NE(r.output.find(stage), std::string::npos) << stage << "\n" << r.output;
  }
  EXPECT_NE(r.output.find("307200"), std::string::npos) << r.output;  // 640 x 480
  EXPECT_NE(r.output.find("levelled to z = 0"), std::string::npos) << r.output;
  EXPECT_GT(std::filesystem::file_size(out), 10000u);
}

}  // namespace
}  // namespace ge
