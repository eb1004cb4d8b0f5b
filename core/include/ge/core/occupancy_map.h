#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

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
};

/// Reads a YAML file of fx, fy, cx, cy (positive focal lengths). Throws InputError naming
/// the file, the line and the key.
CameraIntrinsics LoadIntrinsicsFile(const std::string& path);

/// How a scan (a point cloud, or a depth image with its camera) becomes an OccupancyMap.
/// Frames: the scan's points are in the sensor frame S; `X_AS` places the sensor in the
/// scan frame A (where `crop` is given); levelling then maps A to the task frame W.
struct CaptureSettings {
  std::string cloud;                        // .pcd or .ply; or else:
  std::string depth;                        // 16-bit PNG (mm) or 32-bit float EXR/TIFF (m) ...
  std::string intrinsics;                   // ... with a YAML file of fx, fy, cx, cy (pixels)
  std::optional<Eigen::Isometry3d> X_AS;    // default: a cloud's own viewpoint, or identity
  std::optional<Eigen::AlignedBox3d> crop;  // scan frame A; none keeps every point
  double voxel_size{0.005};                 // m, voxel-grid down-sampling; 0 for none
  int outlier_neighbours{20};               // statistical outlier removal; 0 for none
  double outlier_stddev{2.0};               // drop points this many sd beyond the mean distance
  bool level{true};                         // fit the dominant plane and make it z = 0
  double plane_distance{0.01};              // m, RANSAC inlier distance
  double remove_tolerance{0.005};           // m, drop points this near the object and neighbours
  double resolution{0.005};                 // m, the map's finest cell
  double max_range{-1};                     // m, longest ray inserted; < 0 for no limit
  /// Throws InputError naming the field and its value.
  void ValidateOrThrow() const;
};

}  // namespace ge
