#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "ge/core/params.h"

namespace ge {

/// How a scan (a point cloud, or a depth image with its camera) becomes an OccupancyMap: a
/// task's `environment.capture:` section.
/// Frames: the scan's points are in the sensor frame S; `X_AS` places the sensor in the
/// scan frame A (where `crop` is given); levelling then maps A to the task frame W.
struct CaptureSettings {
  std::string cloud;       // .pcd or .ply; or else:
  std::string depth;       // 16-bit PNG (mm) or 32-bit float EXR/TIFF (m) ...
  std::string intrinsics;  // ... with a YAML file of fx, fy, cx, cy (pixels)
  // When `cloud` or `depth` is a glob: its matches, sorted (the field names the first), and
  // where it was written ("file:line: environment.capture.depth"), for messages.
  std::vector<std::string> recordings;
  std::string recordings_key;
  std::optional<Eigen::Isometry3d> X_AS;    // default: a cloud's own viewpoint, or identity
  std::optional<Eigen::AlignedBox3d> crop;  // scan frame A; none keeps every point
  double voxel_size{0.005};                 // m, voxel-grid down-sampling (`voxel`); 0 for none
  int outlier_neighbours{20};               // statistical outlier removal; 0 for none
  double outlier_stddev{2.0};               // drop points this many sd beyond the mean distance
  bool level{true};                         // fit the dominant plane and make it z = 0
  double plane_distance{0.01};              // m, RANSAC inlier distance
  double remove_tolerance{0.005};           // m, drop points this near the object and neighbours
  double resolution{0.005};                 // m, the map's finest cell
  double max_range{-1};                     // m, longest ray inserted; < 0 for no limit

  /// The settings fields as a task file names them, with their checks (the files, which
  /// are named relative to the task, and the sensor pose are read by the task loader).
  static const ParamSpec<CaptureSettings>& Spec();
  bool IsValid() const { return FirstInvalidField(Spec(), *this) == nullptr; }
  /// Throws InputError naming the first bad field and its value.
  void ValidateOrThrow() const { ValidateParamsOrThrow(Spec(), *this); }
};

}  // namespace ge
