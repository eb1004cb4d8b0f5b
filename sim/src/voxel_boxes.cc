#include "voxel_boxes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <unordered_set>

#include "ge/core/error.h"

namespace ge::sim::internal {
namespace {

// A voxel's index on the finest grid packed into 21 bits per axis (+-5 km at 5 mm).
constexpr int kBits = 21;
constexpr std::int64_t kOffset = std::int64_t{1} << (kBits - 1);

std::uint64_t Key(int x, int y, int z) {
  auto field = [](int i) {
    GE_DEMAND(i > -kOffset && i < kOffset);
    return static_cast<std::uint64_t>(i + kOffset);
  };
  return field(x) | field(y) << kBits | field(z) << (2 * kBits);
}

// True when the voxel of edge r at `centre` lies wholly in the solid below one of `planes`:
// the plane already stands for it. A face within a thousandth of a voxel of the plane
// counts as on it: an OctoMap's cell centres come in single precision.
bool InsideAny(const std::vector<Plane>& planes, const Eigen::Vector3d& centre, double r) {
  for (const Plane& plane : planes) {
    if (plane.normal.dot(centre) + 0.5 * r * plane.normal.cwiseAbs().sum() <=
        plane.offset + 1e-3 * r) {
      return true;
    }
  }
  return false;
}

}  // namespace

std::vector<Eigen::AlignedBox3d> MergeVoxels(const OccupancyMap& map,
                                             const std::vector<Plane>& planes) {
  std::vector<Eigen::AlignedBox3d> boxes;
  if (map.empty()) return boxes;
  const double r = map.resolution;
  GE_DEMAND(r > 0);
  // Indices count voxels from a corner of the first cell: exact on any grid the cells share.
  const OccupancyMap::Cell& first = map.cells.front();
  const Eigen::Vector3d origin = first.centre - Eigen::Vector3d::Constant(0.5 * first.size);
  std::vector<Eigen::Vector3i> voxels;
  for (const OccupancyMap::Cell& cell : map.cells) {
    const int n = static_cast<int>(std::lround(cell.size / r));
    GE_DEMAND(n >= 1);
    const Eigen::Vector3d corner = cell.centre - Eigen::Vector3d::Constant(0.5 * cell.size);
    const Eigen::Vector3i c = ((corner - origin) / r).array().round().cast<int>();
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        for (int k = 0; k < n; ++k) {
          const Eigen::Vector3i v = c + Eigen::Vector3i(i, j, k);
          if (!InsideAny(planes, origin + r * (v.cast<double>().array() + 0.5).matrix(), r)) {
            voxels.push_back(v);
          }
        }
      }
    }
  }
  // In (z, y, x) order, each voxel still unboxed is the lowest corner of a new box.
  std::sort(voxels.begin(), voxels.end(), [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
    return std::tie(a.z(), a.y(), a.x()) < std::tie(b.z(), b.y(), b.x());
  });
  std::unordered_set<std::uint64_t> unboxed;
  unboxed.reserve(voxels.size());
  for (const Eigen::Vector3i& v : voxels) unboxed.insert(Key(v.x(), v.y(), v.z()));
  auto open = [&](int x, int y, int z) { return unboxed.count(Key(x, y, z)) > 0; };

  for (const Eigen::Vector3i& v : voxels) {
    if (!open(v.x(), v.y(), v.z())) continue;
    // End indices (exclusive) of the box, grown along x, then y, then z.
    int x1 = v.x() + 1;
    while (open(x1, v.y(), v.z())) ++x1;
    auto row_open = [&](int y, int z) {
      for (int x = v.x(); x < x1; ++x) {
        if (!open(x, y, z)) return false;
      }
      return true;
    };
    int y1 = v.y() + 1;
    while (row_open(y1, v.z())) ++y1;
    auto layer_open = [&](int z) {
      for (int y = v.y(); y < y1; ++y) {
        if (!row_open(y, z)) return false;
      }
      return true;
    };
    int z1 = v.z() + 1;
    while (layer_open(z1)) ++z1;
    for (int z = v.z(); z < z1; ++z) {
      for (int y = v.y(); y < y1; ++y) {
        for (int x = v.x(); x < x1; ++x) unboxed.erase(Key(x, y, z));
      }
    }
    boxes.emplace_back(origin + r * v.cast<double>(), origin + r * Eigen::Vector3d(x1, y1, z1));
  }
  return boxes;
}

}  // namespace ge::sim::internal
