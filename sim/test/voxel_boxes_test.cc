#include "voxel_boxes.h"

#include <set>
#include <tuple>

#include "ge/core/random.h"
#include "gtest/gtest.h"

namespace ge::sim::internal {
namespace {

constexpr double kRes = 0.005;  // m

using Index = std::tuple<int, int, int>;

OccupancyMap FromVoxels(const std::set<Index>& voxels) {
  OccupancyMap map;
  map.resolution = kRes;
  for (const auto& [i, j, k] : voxels) {
    map.cells.push_back({kRes * (Eigen::Vector3d(i, j, k).array() + 0.5).matrix(), kRes});
  }
  return map;
}

// Each box covers only voxels of the set, no voxel lies in two boxes, and every voxel
// lies in one.
void ExpectExactCover(const std::vector<Eigen::AlignedBox3d>& boxes,
                      const std::set<Index>& voxels) {
  std::set<Index> covered;
  for (const Eigen::AlignedBox3d& box : boxes) {
    const Eigen::Vector3i lo = (box.min() / kRes).array().round().cast<int>();
    const Eigen::Vector3i hi = (box.max() / kRes).array().round().cast<int>();
    ASSERT_TRUE(box.min().isApprox(kRes * lo.cast<double>(), 1e-9));
    ASSERT_TRUE(box.max().isApprox(kRes * hi.cast<double>(), 1e-9));
    for (int i = lo.x(); i < hi.x(); ++i) {
      for (int j = lo.y(); j < hi.y(); ++j) {
        for (int k = lo.z(); k < hi.z(); ++k) {
          ASSERT_EQ(voxels.count({i, j, k}), 1u) << "a free voxel boxed";
          ASSERT_TRUE(covered.insert({i, j, k}).second) << "a voxel in two boxes";
        }
      }
    }
  }
  EXPECT_EQ(covered, voxels);
}

TEST(VoxelBoxesTest, RandomVoxelsAreCoveredExactlyOnce) {
  Rng rng(5, 0);
  std::set<Index> voxels;
  for (int i = -6; i < 6; ++i) {
    for (int j = -6; j < 6; ++j) {
      for (int k = -3; k < 3; ++k) {
        if (rng.Uniform() < 0.6) voxels.insert({i, j, k});
      }
    }
  }
  const std::vector<Eigen::AlignedBox3d> boxes = MergeVoxels(FromVoxels(voxels), {});
  ExpectExactCover(boxes, voxels);
  EXPECT_LT(boxes.size(), voxels.size());
}

TEST(VoxelBoxesTest, MergedLeafCountsAsAllItsVoxels) {
  OccupancyMap map;
  map.resolution = kRes;
  map.cells = {{Eigen::Vector3d::Constant(2 * kRes), 4 * kRes},  // voxels 0..3 on each axis
               {kRes * Eigen::Vector3d(0.5, 0.5, 4.5), kRes}};
  std::set<Index> voxels{{0, 0, 4}};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      for (int k = 0; k < 4; ++k) voxels.insert({i, j, k});
    }
  }
  const std::vector<Eigen::AlignedBox3d> boxes = MergeVoxels(map, {});
  ExpectExactCover(boxes, voxels);
  EXPECT_EQ(boxes.size(), 2u);  // the cube, and the voxel on top of it
}

TEST(VoxelBoxesTest, SlabsBecomeFarFewerBoxes) {
  // 0.3 x 0.3 m, two voxels thick, each column's top and bottom moved by up to one voxel.
  Rng rng(11, 0);
  std::set<Index> voxels;
  for (int i = -30; i < 30; ++i) {
    for (int j = -30; j < 30; ++j) {
      const int bottom = -2 + static_cast<int>(rng.Next() % 3) - 1;
      const int top = static_cast<int>(rng.Next() % 3) - 1;
      for (int k = bottom; k < top; ++k) voxels.insert({i, j, k});
    }
  }
  const std::vector<Eigen::AlignedBox3d> boxes = MergeVoxels(FromVoxels(voxels), {});
  ExpectExactCover(boxes, voxels);
  // Independent noise per column leaves runs of ~3 voxels in the layers it touches.
  EXPECT_LT(boxes.size(), voxels.size() / 2);
  std::printf("noisy slab: %zu voxels in %zu boxes\n", voxels.size(), boxes.size());

  std::set<Index> flat;
  for (int i = -30; i < 30; ++i) {
    for (int j = -30; j < 30; ++j) flat.insert({{i, j, -2}, {i, j, -1}});
  }
  EXPECT_EQ(MergeVoxels(FromVoxels(flat), {}).size(), 1u);
}

TEST(VoxelBoxesTest, VoxelsWhollyUnderAPlaneAreLeftToIt) {
  // Three layers straddling z = 0: k = -2 and -1 lie below it, k = 0 above.
  std::set<Index> voxels, above;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      for (int k = -2; k <= 0; ++k) voxels.insert({i, j, k});
      above.insert({i, j, 0});
    }
  }
  ExpectExactCover(MergeVoxels(FromVoxels(voxels), {Plane{Eigen::Vector3d::UnitZ(), 0.0}}), above);
  // A plane 1 mm lower cuts the k = -1 layer: only k = -2 lies wholly under it.
  std::set<Index> upper = above;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) upper.insert({i, j, -1});
  }
  ExpectExactCover(MergeVoxels(FromVoxels(voxels), {Plane{Eigen::Vector3d::UnitZ(), -0.001}}),
                   upper);
}

TEST(VoxelBoxesTest, EmptyMapGivesNoBoxes) { EXPECT_TRUE(MergeVoxels(OccupancyMap{}, {}).empty()); }

}  // namespace
}  // namespace ge::sim::internal
