#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "ge/core/error.h"
#include "ge/core/object_model.h"
#include "ge/scene_capture/scene_capture.h"
#include "test_scenes.h"

namespace ge::scene {
namespace {

namespace fs = std::filesystem;

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

std::vector<std::string> FilesUnder(const std::string& dir) {
  std::vector<std::string> files;
  if (!fs::exists(dir)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) files.push_back(entry.path().string());
  }
  return files;
}

constexpr CameraIntrinsics kCamera{300, 300, 79.5, 59.5};

// A task whose cell is a depth image of a floor and a block, with the part (a small box)
// standing on the floor beside the block.
TaskSpec ScanTask(const std::string& dir) {
  const std::vector<testing::PlacedBox> boxes = {
      {Eigen::Vector3d(0.5, 0.4, 0.02), Eigen::Isometry3d(Eigen::Translation3d(0, 0, -0.01))},
      {Eigen::Vector3d(0.06, 0.06, 0.04), Eigen::Isometry3d(Eigen::Translation3d(-0.08, 0, 0.02))},
      {Eigen::Vector3d(0.04, 0.04, 0.03), Eigen::Isometry3d(Eigen::Translation3d(0.06, 0, 0.015))}};
  const std::vector<float> depth =
      testing::RenderDepth(testing::BoxesMesh(boxes), testing::LookDown(0.6), kCamera, 160, 120);
  cv::Mat image(120, 160, CV_16UC1);
  for (int i = 0; i < 160 * 120; ++i) {
    image.at<std::uint16_t>(i / 160, i % 160) =
        static_cast<std::uint16_t>(std::lround(depth[i] * 1000));
  }
  cv::imwrite(dir + "/cell.png", image);
  std::ofstream(dir + "/camera.yaml") << "fx: 300\nfy: 300\ncx: 79.5\ncy: 59.5\n";

  TaskSpec task;
  task.object = MakeObjectModel("part", MakeBoxMesh(Eigen::Vector3d(0.04, 0.04, 0.03)), 0.1, 0.5);
  task.X_WO = boxes[2].X_WB;
  CaptureSettings settings;
  settings.depth = dir + "/cell.png";
  settings.intrinsics = dir + "/camera.yaml";
  settings.X_AS = testing::LookDown(0.6);
  settings.level = false;
  settings.voxel_size = 0;
  settings.outlier_neighbours = 0;
  task.environment.capture = settings;
  return task;
}

TEST(ResolveMapTest, CapturesOnceThenLoadsTheCache) {
  const std::string dir = testing::FreshDir("resolve");
  const std::string cache = dir + "/cache";
  TaskSpec task = ScanTask(dir);
  ResolveMap(&task, cache);
  const OccupancyMap first = task.environment.map;
  EXPECT_EQ(first.source, dir + "/cell.png");
  EXPECT_GT(first.VoxelCount(), 1000);
  const std::vector<std::string> files = FilesUnder(cache);
  ASSERT_EQ(files.size(), 1u);
  const std::string cached = files[0];
  EXPECT_EQ(fs::path(cached).parent_path(), fs::path(cache) / "maps");
  EXPECT_EQ(fs::path(cached).filename().string().size(), 16u + 3u);
  // The part's own points were removed: nothing occupied above the floor where it stands.
  for (const OccupancyMap::Cell& c : first.cells) {
    EXPECT_FALSE((c.centre - Eigen::Vector3d(0.06, 0, 0.015)).cwiseAbs().maxCoeff() < 0.015)
        << c.centre.transpose();
  }

  // Second run: loaded, not captured (the file is untouched), the same map.
  const std::string bytes = ReadBytes(cached);
  const auto written = fs::last_write_time(cached);
  TaskSpec again = ScanTask(dir);
  ResolveMap(&again, cache);
  EXPECT_EQ(fs::last_write_time(cached), written);
  EXPECT_EQ(again.environment.map.VoxelCount(), first.VoxelCount());
  EXPECT_EQ(again.environment.map.cells.size(), first.cells.size());
  EXPECT_TRUE(ReadBytes(cached) == bytes);

  // A task naming the saved map loads it.
  TaskSpec from_file;
  from_file.environment.octomap_file = cached;
  ResolveMap(&from_file, cache);
  EXPECT_EQ(from_file.environment.map.source, cached);
  EXPECT_EQ(from_file.environment.map.VoxelCount(), first.VoxelCount());

  // A corrupt cached map is captured again and rewritten.
  std::ofstream(cached, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  TaskSpec recaptured = ScanTask(dir);
  ResolveMap(&recaptured, cache);
  EXPECT_EQ(recaptured.environment.map.VoxelCount(), first.VoxelCount());
  EXPECT_TRUE(ReadBytes(cached) == bytes);
}

TEST(ResolveMapTest, TheCacheIsKeyedOnInputs) {
  const std::string dir = testing::FreshDir("resolve_keys");
  const std::string cache = dir + "/cache";
  TaskSpec task = ScanTask(dir);
  ResolveMap(&task, cache);
  TaskSpec finer = ScanTask(dir);
  finer.environment.capture->resolution = 0.004;
  ResolveMap(&finer, cache);
  TaskSpec moved = ScanTask(dir);
  moved.X_WO.translation().x() += 0.01;
  ResolveMap(&moved, cache);
  EXPECT_EQ(FilesUnder(cache).size(), 3u);
  EXPECT_DOUBLE_EQ(finer.environment.map.resolution, 0.004);
}

TEST(ResolveMapTest, ACacheFolderThatCannotBeMadeThrowsNamingIt) {
  const std::string dir = testing::FreshDir("resolve_blocked");
  const std::string blocker = dir + "/cache";
  std::ofstream(blocker) << "not a folder";
  TaskSpec task = ScanTask(dir);
  EXPECT_THAT([&] { ResolveMap(&task, blocker); },
              ::testing::ThrowsMessage<InputError>(
                  ::testing::HasSubstr("cache_dir (" + blocker + "/maps) could not be created")));
}

TEST(ResolveMapTest, NoCacheAndNothingToResolve) {
  const std::string dir = testing::FreshDir("resolve_none");
  TaskSpec task = ScanTask(dir);
  ResolveMap(&task, "");
  EXPECT_GT(task.environment.map.VoxelCount(), 1000);
  EXPECT_EQ(FilesUnder(dir).size(), 2u);  // the image and the intrinsics only

  TaskSpec plain;
  ResolveMap(&plain, dir + "/cache");
  EXPECT_TRUE(plain.environment.map.empty());
  EXPECT_FALSE(fs::exists(dir + "/cache"));
}

}  // namespace
}  // namespace ge::scene
