// End-to-end: tasks over the three real Kinect frames of a box beside a laptop
// (../shared/data/recorded/kinect_box_laptop), the box found in each frame.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "temp_files.h"
#include "tool_runner.h"

namespace ge {
namespace {

using ::testing::HasSubstr;

constexpr char kFrames[] = GE_SOURCE_DIR "/../shared/data/recorded/kinect_box_laptop/";

// A task over the frames `depth` (a glob under kFrames), like data/tasks/recorded_box.yaml
// with few robustness copies; `extra` adds or replaces top-level keys.
std::string RecordedTask(const testing::TempDir& dir, const std::string& name,
                         const std::string& depth, const std::string& extra = "",
                         const std::string& intrinsics = "intrinsics.yaml") {
  const std::string path = dir.Path(name + ".yaml");
  std::ofstream(path)
      << "name: " << name << "\n"
      << "object: {name: carton, shape: {type: box, size_mm: [200, 120, 100]}, mass: 0.3, "
         "friction: 0.5}\n"
      << (extra.find("locate:") == std::string::npos
              ? "locate: {fit: box, size: {min_mm: [100, 60, 50], max_mm: [300, 200, 200]}, "
                "cluster_tolerance_mm: 10}\n"
              : "")
      << "environment:\n"
      << "  planes: [{normal: [0, 0, 1], offset: 0}]\n"
      << "  capture:\n"
      << "    depth: " << kFrames << depth << "\n"
      << "    intrinsics: " << (intrinsics.front() == '/' ? intrinsics : kFrames + intrinsics)
      << "\n"
      << "    crop: {min: [-1, -1, 0.3], max: [1, 1, 1.6]}\n"
      << "    voxel_mm: 5\n"
      << "    resolution_mm: 5\n"
      << "approach: {direction: [0, 0, -1], cone_deg: 45}\n"
      << "robustness: {n: 4}\n"
      << "sampling: {n: 20}\n"
      << extra;
  return path;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// One gripper on every frame, and a task whose size range fits nothing in its one frame.
TEST(RecordedStudy, EachFrameGetsItsRowOneRowIsOverThemAndALostPartFailsItsRow) {
  testing::TempDir dir;
  const std::string all = RecordedTask(dir, "box", "frame_*_depth.tiff");
  const std::string lost = RecordedTask(
      dir, "lost", "frame_*142255.814212_depth.tiff",
      "locate: {fit: box, size: {min_mm: [400, 300, 300], max_mm: [500, 400, 400]}}\n");
  const std::string study = dir.Path("study.yaml");
  std::ofstream(study) << "name: recorded\ngrippers: [" << GE_SOURCE_DIR
                       << "/data/grippers_wide/a_standard.yaml]\ntasks: [" << all << ", " << lost
                       << "]\nseeds: [1]\n";
  const testing::RunResult r =
      testing::RunTool("study " + study + " --out " + dir.Path("out") + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("lost@frame_20121214T142255.814212_depth: not evaluated: "));
  EXPECT_THAT(r.output, HasSubstr("located target box at"));

  const std::vector<std::string> rows = Lines(testing::ReadFile(dir.Path("out/metrics.csv")));
  ASSERT_EQ(rows.size(), 6u) << testing::ReadFile(dir.Path("out/metrics.csv"));
  const std::string frame = "box@frame_20121214T14225";
  EXPECT_THAT(rows[1], ::testing::StartsWith(frame + "5.814212_depth,a_standard_250,1,"));
  EXPECT_THAT(rows[2], ::testing::StartsWith(frame + "6.068683_depth,a_standard_250,1,"));
  EXPECT_THAT(rows[3], ::testing::StartsWith(frame + "6.332395_depth,a_standard_250,1,"));
  // Over the three frames: the mean and sd of three runs.
  EXPECT_THAT(rows[4], ::testing::StartsWith("box,a_standard_250,3,"));
  EXPECT_THAT(rows[5],
              ::testing::StartsWith("lost@frame_20121214T142255.814212_depth,a_standard_250,0,"));
  EXPECT_EQ(std::count(rows[5].begin(), rows[5].end(), ','),
            std::count(rows[0].begin(), rows[0].end(), ','));

  const nlohmann::json report =
      nlohmann::json::parse(testing::ReadFile(dir.Path("out/report.json")));
  EXPECT_TRUE(report["evaluations"]["complete"].get<bool>());
  EXPECT_EQ(report["evaluations"]["expected"].get<int>(), 3);
  const nlohmann::json& tasks = report["identity"]["tasks"];
  ASSERT_EQ(tasks.size(), 4u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(tasks[i]["template"], "box");
    EXPECT_EQ(tasks[i]["recording_digest"].get<std::string>().size(), 16u);
  }
  EXPECT_NE(tasks[0]["recording_digest"], tasks[1]["recording_digest"]);
  ASSERT_EQ(report["failed_tasks"].size(), 1u);
  EXPECT_THAT(report["failed_tasks"][0]["reason"].get<std::string>(),
              HasSubstr("locate found no part: no cluster's box lies within locate.size"));
  // Each frame's report gives the box it found.
  const nlohmann::json& located = report["tasks"][0]["map"]["located"];
  ASSERT_EQ(located.size(), 1u);
  EXPECT_EQ(located[0]["shape"], "box");
  EXPECT_GT(located[0]["size_m"][0].get<double>(), 0.15);
  EXPECT_EQ(report["tasks"][3]["task"], "box");
  EXPECT_EQ(report["tasks"][3]["recordings"].size(), 3u);
}

// The box drawn over the colour frame: red edges where the box stands (about x 360-510,
// y 175-325 in the 640 x 480 image), none over the laptop to its left.
TEST(RecordedCapture, DrawsTheFoundBoxOverTheColourImage) {
  testing::TempDir dir;
  const std::string frame = std::string(kFrames) + "frame_20121214T142255.814212";
  const testing::RunResult r = testing::RunTool(
      "capture --task " + RecordedTask(dir, "box", "frame_*_depth.tiff") + " --depth " + frame +
      "_depth.tiff --intrinsics " + kFrames + "intrinsics.yaml --out " + dir.Path("map.bt") +
      " --picture " + dir.Path("box.png") + " --colour " + frame + "_rgb.tiff");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("located target box"));
  const cv::Mat image = cv::imread(dir.Path("box.png"));
  ASSERT_EQ(image.cols, 640);
  int on_box = 0, elsewhere = 0;
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const cv::Vec3b p = image.at<cv::Vec3b>(v, u);
      if (!(p[2] > 200 && p[1] < 60 && p[0] < 60)) continue;
      (u >= 340 && u <= 530 && v >= 160 && v <= 340 ? on_box : elsewhere)++;
    }
  }
  EXPECT_GT(on_box, 500);
  EXPECT_LT(elsewhere, 20);
}

class RecordedBadInput : public ::testing::Test {
 protected:
  // Exits 2 naming `file` and saying `reason`, and writes no report.
  void ExpectRefused(const std::string& task, const std::string& file, const std::string& reason) {
    const testing::RunResult r =
        testing::RunTool("evaluate --task " + task + " --gripper " + GE_SOURCE_DIR +
                         "/data/grippers_wide/a_standard.yaml --out " + dir_.Path("out"));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_THAT(r.output, HasSubstr(file)) << r.output;
    EXPECT_THAT(r.output, HasSubstr(reason)) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir_.Path("out/report.json")));
  }
  testing::TempDir dir_;
};

TEST_F(RecordedBadInput, AGlobThatMatchesNothing) {
  ExpectRefused(RecordedTask(dir_, "none", "frame_*_nothing.tiff"), "none.yaml:",
                "environment.capture.depth (" + std::string(kFrames) +
                    "frame_*_nothing.tiff) matches no file");
}

TEST_F(RecordedBadInput, ARecordingOfAnotherSizeThanTheIntrinsicsSay) {
  const std::string intrinsics = dir_.Path("half_camera.yaml");
  std::ofstream(intrinsics) << "fx: 262.5\nfy: 262.5\ncx: 160\ncy: 120\nwidth: 320\nheight: 240\n";
  ExpectRefused(RecordedTask(dir_, "half", "frame_*142255.814212_depth.tiff", "", intrinsics),
                "frame_20121214T142255.814212_depth.tiff",
                "the image is 640 x 480 pixels; its intrinsics say 320 x 240");
}

TEST_F(RecordedBadInput, AGlobOfSeveralRecordingsForOneEvaluation) {
  ExpectRefused(RecordedTask(dir_, "three", "frame_*_depth.tiff"),
                "three.yaml:", "matches 3 recordings; this command runs one");
}

TEST_F(RecordedBadInput, AHintThatMatchesNoCluster) {
  ExpectRefused(
      RecordedTask(
          dir_, "far", "frame_*142255.814212_depth.tiff",
          "locate: {fit: box, size: {min_mm: [400, 300, 300], max_mm: [500, 400, 400]}}\n"),
      "frame_20121214T142255.814212_depth.tiff",
      "locate found no part: no cluster's box lies within locate.size (400 x 300 x 300 mm to "
      "500 x 400 x 400 mm)");
}

// The rotor cap's mesh, sought in a scan of a cardboard box.
TEST_F(RecordedBadInput, AMeshThatDoesNotRegister) {
  const std::string task =
      RecordedTask(dir_, "cap", "frame_*142255.814212_depth.tiff", "locate: {fit: mesh}\n");
  std::string text = testing::ReadFile(task);
  text.replace(text.find("object: "),
               text.find('\n', text.find("object: ")) - text.find("object: "),
               std::string("object: ") + GE_SOURCE_DIR + "/data/objects/rotorcap.yaml");
  std::ofstream(task) << text;
  ExpectRefused(task, "frame_20121214T142255.814212_depth.tiff",
                "locate found no part: the part's mesh does not register: ");
}

}  // namespace
}  // namespace ge
