#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "ge/core/capture_settings.h"

namespace ge {

/// The occupied cells of a scanned cell: an OctoMap's occupied leaves, in the task frame.
/// Engine-free, so that collision and sim can build their own geometry from it.
struct OccupancyMap {
  struct Cell {
    Eigen::Vector3d centre{Eigen::Vector3d::Zero()};
    double size{0};  // edge (m): the resolution, or a power-of-two multiple for merged leaves
  };
  std::string source;    // the .bt file it was loaded from, or the scan it was captured from
  double resolution{0};  // m, edge of the finest cell
  std::vector<Cell> cells;

  bool empty() const { return cells.empty(); }
  /// Occupied cells at the finest resolution (a merged leaf counts as all it covers).
  std::int64_t VoxelCount() const;
};

/// Pinhole camera intrinsics (pixels). Camera frame: x right, y down, z forward.
struct CameraIntrinsics {
  double fx{0}, fy{0}, cx{0}, cy{0};
  int width{0}, height{0};  // the images' size (pixels), when known: 0 leaves it unchecked
};

/// Reads a YAML file of fx, fy, cx, cy (positive focal lengths) and optionally width and
/// height. Throws InputError naming the file, the line and the key.
CameraIntrinsics LoadIntrinsicsFile(const std::string& path);

}  // namespace ge
