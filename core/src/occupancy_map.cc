#include "ge/core/occupancy_map.h"

#include <cmath>

#include "ge/core/error.h"
#include "yaml_input.h"

namespace ge {

std::int64_t OccupancyMap::VoxelCount() const {
  std::int64_t count = 0;
  for (const Cell& cell : cells) {
    const auto per_edge = static_cast<std::int64_t>(std::lround(cell.size / resolution));
    count += per_edge * per_edge * per_edge;
  }
  return count;
}

CameraIntrinsics LoadIntrinsicsFile(const std::string& path) {
  internal::MapReader in(path, internal::LoadYamlFile(path));
  CameraIntrinsics k;
  k.fx = in.Number("fx", std::nullopt);
  in.Require(k.fx > 0, "fx", "be a positive focal length (pixels)");
  k.fy = in.Number("fy", std::nullopt);
  in.Require(k.fy > 0, "fy", "be a positive focal length (pixels)");
  k.cx = in.Number("cx", std::nullopt);
  k.cy = in.Number("cy", std::nullopt);
  in.Finish();
  return k;
}

void CaptureSettings::ValidateOrThrow() const {
  auto require = [](bool ok, const char* field, double value, const char* must) {
    if (!ok) {
      throw InputError("capture." + std::string(field) + " (" + std::to_string(value) + ") must " +
                       must);
    }
  };
  require(resolution > 0, "resolution", resolution, "be positive (m)");
  require(voxel_size >= 0, "voxel_size", voxel_size, "be zero (none) or positive (m)");
  require(outlier_neighbours >= 0, "outlier_neighbours", outlier_neighbours, "be zero or more");
  require(outlier_stddev > 0, "outlier_stddev", outlier_stddev, "be positive");
  require(plane_distance > 0, "plane_distance", plane_distance, "be positive (m)");
  require(remove_tolerance >= 0, "remove_tolerance", remove_tolerance, "be zero or more (m)");
  require(max_range != 0, "max_range", max_range, "be positive (m), or negative for no limit");
  if (crop) {
    require((crop->max().array() > crop->min().array()).all(), "crop", crop->volume(),
            "have max above min on every axis");
  }
}

}  // namespace ge
