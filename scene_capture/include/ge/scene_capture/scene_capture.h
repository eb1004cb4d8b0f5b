#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ge/core/error.h"
#include "ge/core/mesh.h"
#include "ge/core/occupancy_map.h"
#include "ge/core/task_spec.h"

namespace ge::scene {

/// Raw points of one scan in the sensor frame S, and the sensor's pose in the scan frame A.
struct Scan {
  std::string source;                   // the file it was read from
  std::vector<Eigen::Vector3d> points;  // may hold NaN or inf: Capture drops them
  Eigen::Isometry3d X_AS{Eigen::Isometry3d::Identity()};
};

/// A PCD (ascii, binary or binary_compressed) or PLY cloud; X_AS from a PCD's VIEWPOINT.
/// Throws InputError naming the file and the reason (unreadable, truncated, no x y z).
Scan ReadCloud(const std::string& path);

/// A depth image, back-projected through `k`: a 16-bit PNG in millimetres, or a 32-bit float
/// EXR or TIFF in metres; 0, NaN and inf pixels carry no point. Throws InputError on any
/// other pixel type, naming the file and the type found.
Scan ReadDepthImage(const std::string& path, const CameraIntrinsics& k);

/// Reads the scan `settings` name (a cloud, or a depth image with its intrinsics file) and
/// applies settings.X_AS when given.
Scan ReadScan(const CaptureSettings& settings);

/// A part whose own points are removed from the scan: its closed mesh at its task pose.
struct PlacedMesh {
  const TriangleMesh* mesh{nullptr};
  Eigen::Isometry3d X_WM{Eigen::Isometry3d::Identity()};
};

/// What each stage of Capture kept.
struct CaptureReport {
  std::int64_t points_in{0};
  std::int64_t finite{0};       // after dropping NaN and inf
  std::int64_t cropped{0};      // after the crop box
  std::int64_t downsampled{0};  // after the voxel grid
  std::int64_t inliers{0};      // after statistical outlier removal
  bool plane_found{false};
  Eigen::Vector3d plane_normal_A{Eigen::Vector3d::UnitZ()};  // the fitted plane, scan frame,
  double plane_offset_A{0};                                  // n.p = offset, n towards sensor
  std::int64_t plane_inliers{0};
  Eigen::Isometry3d X_WA{Eigen::Isometry3d::Identity()};  // the levelling transform
  std::int64_t removed_parts{0};                          // points on the object or neighbours
  std::int64_t inserted{0};                               // points ray-inserted into the map
  Eigen::Vector3d sensor_origin_W{Eigen::Vector3d::Zero()};
  std::int64_t occupied_voxels{0};  // at the finest resolution
  std::int64_t free_voxels{0};
};

/// A scan through Capture's first stages: cleaned (finite points, crop, voxel grid, outlier
/// removal) and levelled on its dominant plane when settings.level.
struct LevelledScan {
  std::string source;
  std::vector<Eigen::Vector3d> points_W;  // task frame W
  CaptureReport report;                   // the stages so far
  double voxel_size{0};                   // m, the grid they were thinned on (0: none)
};
LevelledScan CleanAndLevel(const Scan& scan, const CaptureSettings& settings);

/// An OctoMap occupancy tree (kept in src/), with occupied and carved free space.
class SceneMap {
 public:
  ~SceneMap();
  SceneMap(SceneMap&&) noexcept;
  SceneMap& operator=(SceneMap&&) noexcept;

  /// Reads a .bt file. Throws InputError naming the file and the reason.
  static SceneMap Load(const std::string& path);
  /// Writes a .bt file through a temporary file, so that a failed write leaves none.
  void Save(const std::string& path) const;

  double resolution() const;
  /// The occupied leaves, labelled with `source`.
  OccupancyMap Occupied(const std::string& source) const;

  class Impl;

 private:
  explicit SceneMap(std::unique_ptr<Impl> impl);
  friend SceneMap Capture(LevelledScan, const CaptureSettings&, const std::vector<PlacedMesh>&,
                          CaptureReport*);
  std::unique_ptr<Impl> impl_;
};

/// Cleans the scan (finite points, crop, voxel grid, outlier removal), levels it on its
/// dominant plane when settings.level, removes the points within settings.remove_tolerance of
/// (or inside) `parts`, and builds the map by ray insertion from the sensor origin.
/// Throws InputError naming the scan and the stage when no points are left.
SceneMap Capture(const Scan& scan, const CaptureSettings& settings,
                 const std::vector<PlacedMesh>& parts, CaptureReport* report);
/// Capture's last stages, on a scan CleanAndLevel has prepared.
SceneMap Capture(LevelledScan scan, const CaptureSettings& settings,
                 const std::vector<PlacedMesh>& parts, CaptureReport* report);

/// The part a task's `locate:` describes is not in its scan. The user's error, as any
/// InputError; a study records it for that recording and goes on with the others.
class PartNotFound : public InputError {
 public:
  using InputError::InputError;
};

/// Finds the parts `locate` describes in `scan` (task frame, the plane z = 0): the target
/// first, then further instances of a registered `part`, then with `others: movable` a box
/// per other cluster. Removes each found part's points from scan->points_W (a fitted box's
/// whole cluster), so that the map keeps none of them. Throws InputError naming the scan
/// and why (PartNotFound) when the target is not found.
std::vector<LocatedPart> LocateParts(const LocateSettings& locate, const TriangleMesh& part,
                                     LevelledScan* scan);

/// The target and neighbours of `located` put into `task`: a fitted box becomes a part of
/// that size with the task's mass and friction, a registered part keeps its mesh.
void PlaceLocatedParts(std::vector<LocatedPart> located, TaskSpec* task);

/// The object and the neighbours of `task`, at their poses.
std::vector<PlacedMesh> TaskParts(const TaskSpec& task);

/// Fills task->environment.map from its `octomap` file, or from its `capture` settings
/// (first finding the parts in the scan when the task has `locate`):
/// captured once and cached in `cache_dir` ("" for no cache) as maps/<digest>.bt, the digest
/// of the scan's bytes, the settings and the parts. Does nothing for a task without either.
/// The cache follows ContentCache's policy (ge/core/content_cache.h): a cached map that
/// cannot be read is captured again and rewritten, and a cache folder that cannot be created
/// or written throws InputError naming it.
void ResolveMap(TaskSpec* task, const std::string& cache_dir);

/// The task of a command that runs one: the file's (LoadTaskFile), of its only recording
/// (SingleRecording), with its map resolved (ResolveMap). `gripper-eval evaluate` and the
/// Python module load a task file through it. Throws InputError as those do.
TaskSpec LoadSingleTask(const std::string& path, const std::string& cache_dir);

}  // namespace ge::scene
