#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "ge/core/error.h"
#include "ge/scene_capture/scene_capture.h"
#include "test_scenes.h"

namespace ge::scene {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// A floor and a block, seen from above.
SceneMap SmallMap(CaptureReport* report) {
  Scan scan;
  scan.source = "small";
  scan.X_AS.translation() = Eigen::Vector3d(0, 0, 0.5);
  for (int i = -20; i < 20; ++i) {
    for (int j = -20; j < 20; ++j) {
      const double z = (std::abs(i) < 5 && std::abs(j) < 5) ? 0.03 : 0.0;
      scan.points.emplace_back(i * 0.005, j * 0.005, z - 0.5);
    }
  }
  CaptureSettings settings;
  settings.level = false;
  settings.voxel_size = 0;
  settings.outlier_neighbours = 0;
  return Capture(scan, settings, {}, report);
}

TEST(SceneMapTest, SaveLoadRoundTrip) {
  const std::string dir = testing::FreshDir("scene_map");
  CaptureReport report;
  const SceneMap map = SmallMap(&report);
  map.Save(dir + "/map.bt");
  EXPECT_FALSE(std::filesystem::exists(dir + "/map.bt.tmp"));
  const SceneMap loaded = SceneMap::Load(dir + "/map.bt");
  EXPECT_DOUBLE_EQ(loaded.resolution(), 0.005);
  const OccupancyMap a = map.Occupied("captured"), b = loaded.Occupied(dir + "/map.bt");
  EXPECT_EQ(a.source, "captured");
  EXPECT_EQ(b.source, dir + "/map.bt");
  EXPECT_EQ(a.VoxelCount(), report.occupied_voxels);
  ASSERT_EQ(a.cells.size(), b.cells.size());
  for (std::size_t i = 0; i < a.cells.size(); ++i) {
    EXPECT_EQ(a.cells[i].centre, b.cells[i].centre);
    EXPECT_EQ(a.cells[i].size, b.cells[i].size);
  }
  // The block's top is occupied, at 3 cm.
  EXPECT_TRUE(std::any_of(a.cells.begin(), a.cells.end(), [](const OccupancyMap::Cell& c) {
    return std::abs(c.centre.z() - 0.03) < 0.005 && c.centre.head<2>().norm() < 0.01;
  }));
  loaded.Save(dir + "/again.bt");
  EXPECT_TRUE(ReadBytes(dir + "/map.bt") == ReadBytes(dir + "/again.bt"));

  SceneMap moved = SceneMap::Load(dir + "/again.bt");
  SceneMap target = SmallMap(nullptr);
  target = std::move(moved);
  EXPECT_EQ(target.Occupied("").VoxelCount(), report.occupied_voxels);
}

TEST(SceneMapTest, SaveIntoAMissingDirectory) {
  const std::string dir = testing::FreshDir("scene_map_save");
  const SceneMap map = SmallMap(nullptr);
  const std::string path = dir + "/no/such/dir/map.bt";
  EXPECT_THAT([&] { map.Save(path); },
              ThrowsMessage<InputError>(HasSubstr(path + ": cannot write the map")));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(SceneMapTest, LoadRejectsBadFiles) {
  const std::string dir = testing::FreshDir("scene_map_bad");
  SmallMap(nullptr).Save(dir + "/good.bt");
  const std::string good = ReadBytes(dir + "/good.bt");
  const std::size_t data = good.find("data\n") + 5;
  ASSERT_GT(good.size(), data + 100);

  EXPECT_THAT([&] { SceneMap::Load(dir + "/none.bt"); },
              ThrowsMessage<InputError>(HasSubstr("none.bt: no such file")));
  std::ofstream(dir + "/map.ot") << good;
  EXPECT_THAT([&] { SceneMap::Load(dir + "/map.ot"); },
              ThrowsMessage<InputError>(HasSubstr("map.ot: not a .bt file")));
  std::ofstream(dir + "/text.bt") << "hello\n";
  EXPECT_THAT([&] { SceneMap::Load(dir + "/text.bt"); },
              ThrowsMessage<InputError>(HasSubstr("text.bt: not an OctoMap .bt file")));
  std::ofstream(dir + "/header.bt") << good.substr(0, data - 8);
  EXPECT_THAT([&] { SceneMap::Load(dir + "/header.bt"); },
              ThrowsMessage<InputError>(HasSubstr("header.bt: truncated header")));
  // Cut anywhere in the node data: no crash, a clear error.
  for (const std::size_t keep :
       {data, data + 1, data + 2, data + 51, good.size() / 2, good.size() - 1}) {
    const std::string path = dir + "/cut" + std::to_string(keep) + ".bt";
    std::ofstream(path, std::ios::binary) << good.substr(0, keep);
    EXPECT_THAT([&] { SceneMap::Load(path); },
                ThrowsMessage<InputError>(
                    AllOf(HasSubstr(path + ": "), HasSubstr("truncated or corrupt node data"))));
  }
  // The data line last, with nothing after it (an index of -1 into the bytes, found by the
  // .bt fuzzer), or with more on it than 'data'.
  const std::string header = good.substr(0, data - 1);
  std::ofstream(dir + "/ends.bt", std::ios::binary) << header;
  EXPECT_THAT([&] { SceneMap::Load(dir + "/ends.bt"); },
              ThrowsMessage<InputError>(HasSubstr("ends.bt: truncated or corrupt node data")));
  std::ofstream(dir + "/more.bt", std::ios::binary) << header << "\x0b\xff\n" << good.substr(data);
  EXPECT_THAT([&] { SceneMap::Load(dir + "/more.bt"); },
              ThrowsMessage<InputError>(HasSubstr("more.bt: unknown header line 'data")));
  std::string huge = good;
  const std::size_t size_line = huge.find("size ");
  huge.replace(size_line, huge.find('\n', size_line) - size_line, "size 60000000");
  std::ofstream(dir + "/huge.bt", std::ios::binary) << huge;
  EXPECT_THAT([&] { SceneMap::Load(dir + "/huge.bt"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "huge.bt: the header's size (60000000) must be at most 50000000, the nodes a "
                  "map may hold")));
  // Extra bytes flipped into "has children" codes go too deep or too long.
  std::string corrupt = good;
  for (std::size_t i = data; i < corrupt.size(); ++i) corrupt[i] = static_cast<char>(0xff);
  std::ofstream(dir + "/ones.bt", std::ios::binary) << corrupt;
  EXPECT_THAT([&] { SceneMap::Load(dir + "/ones.bt"); },
              ThrowsMessage<InputError>(HasSubstr("ones.bt: truncated or corrupt node data")));
}

}  // namespace
}  // namespace ge::scene
