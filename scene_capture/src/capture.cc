#include <octomap/OcTree.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <memory>
#include <string>

#include "ge/core/error.h"
#include "ge/scene_capture/scene_capture.h"
#include "part_removal.h"
#include "pcl_stages.h"
#include "scene_map_impl.h"

namespace ge::scene {
namespace {

using internal::Points;

// A plane counts as the table when it holds at least this share of the cleaned points
// (and at least three of them); otherwise the scan is left unlevelled.
constexpr double kMinPlaneShare = 0.10;

// Below this length the projection of A's x axis on the plane is too short to trust
// (x nearly along the normal): A's y axis is used instead.
constexpr double kMinAxisProjection = 0.1;

/// The task frame of a levelled scan, in A: z along the plane normal n (towards the
/// sensor), x along A's x projected on the plane, origin at `centroid_A` projected on it.
Eigen::Isometry3d LevellingFrame(const Eigen::Vector3d& n, double offset,
                                 const Eigen::Vector3d& centroid_A) {
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - n.dot(Eigen::Vector3d::UnitX()) * n;
  if (x.norm() < kMinAxisProjection) x = Eigen::Vector3d::UnitY() - n.y() * n;
  x.normalize();
  Eigen::Isometry3d X_AW = Eigen::Isometry3d::Identity();
  X_AW.linear().col(0) = x;
  X_AW.linear().col(1) = n.cross(x);
  X_AW.linear().col(2) = n;
  X_AW.translation() = centroid_A - (n.dot(centroid_A) - offset) * n;
  return X_AW;
}

void RequirePoints(const Points& points, const std::string& source, const std::string& stage,
                   const std::string& hint) {
  if (points.empty()) {
    throw InputError(source + ": no points left after " + stage + " (" + hint + ")");
  }
}

// The scan's finite points in its frame A, cropped, thinned and cleaned of outliers.
Points CleanPoints(const Scan& scan, const CaptureSettings& settings, CaptureReport* r) {
  r->points_in = static_cast<std::int64_t>(scan.points.size());
  Points points;
  points.reserve(scan.points.size());
  for (const Eigen::Vector3d& p_S : scan.points) {
    if (p_S.allFinite()) points.push_back(scan.X_AS * p_S);
  }
  r->finite = static_cast<std::int64_t>(points.size());
  RequirePoints(points, scan.source, "dropping non-finite points",
                "the scan holds no valid measurement");

  if (settings.crop) {
    const Eigen::AlignedBox3d& crop = *settings.crop;
    points.erase(std::remove_if(points.begin(), points.end(),
                                [&](const Eigen::Vector3d& p) { return !crop.contains(p); }),
                 points.end());
  }
  r->cropped = static_cast<std::int64_t>(points.size());
  RequirePoints(points, scan.source, "the crop box",
                "capture.crop is in the scan frame A: check its bounds");

  if (settings.voxel_size > 0) {
    if (internal::VoxelGridCells(points, settings.voxel_size) > INT_MAX) {
      throw InputError(scan.source + ": capture.voxel_size (" +
                       std::to_string(settings.voxel_size) +
                       ") is too small for the scan's extent; crop the scan (capture.crop) or "
                       "raise voxel_size");
    }
    points = internal::VoxelDownsample(points, settings.voxel_size);
  }
  r->downsampled = static_cast<std::int64_t>(points.size());
  RequirePoints(points, scan.source, "the voxel grid", "capture.voxel_size");

  if (settings.outlier_neighbours > 0) {
    points = internal::RemoveStatisticalOutliers(points, settings.outlier_neighbours,
                                                 settings.outlier_stddev);
  }
  r->inliers = static_cast<std::int64_t>(points.size());
  RequirePoints(points, scan.source, "outlier removal",
                "raise capture.outlier_stddev, or set capture.outlier_neighbours to 0");
  return points;
}

// Levelling: when the dominant plane holds enough of the points, r->X_WA makes it z = 0
// of the task frame W, its normal towards the sensor at p_AS; otherwise r->X_WA is left.
void Level(const Points& points, const Eigen::Vector3d& p_AS, double plane_distance,
           CaptureReport* r) {
  const internal::PlaneFit fit = internal::FitPlane(points, plane_distance);
  const auto needed = std::max<std::int64_t>(
      3, static_cast<std::int64_t>(std::ceil(kMinPlaneShare * static_cast<double>(points.size()))));
  if (!fit.found || static_cast<std::int64_t>(fit.inliers.size()) < needed) return;
  Eigen::Vector3d n = fit.normal;
  double offset = fit.offset;
  if (n.dot(p_AS) - offset < 0) {
    n = -n;
    offset = -offset;
  }
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i : fit.inliers) centroid += points[i];
  centroid /= static_cast<double>(fit.inliers.size());
  r->plane_found = true;
  r->plane_normal_A = n;
  r->plane_offset_A = offset;
  r->plane_inliers = static_cast<std::int64_t>(fit.inliers.size());
  r->X_WA = LevellingFrame(n, offset, centroid).inverse();
}

// Ray insertion: free space carved from the sensor to each point, the points occupied.
std::unique_ptr<SceneMap::Impl> InsertRays(const Points& points_W, const Eigen::Vector3d& sensor_W,
                                           const CaptureSettings& settings) {
  auto impl = std::make_unique<SceneMap::Impl>(settings.resolution);
  octomap::OcTree& tree = impl->tree;
  octomap::Pointcloud cloud;
  cloud.reserve(points_W.size());
  for (const Eigen::Vector3d& p : points_W) {
    cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                    static_cast<float>(p.z()));
  }
  const octomap::point3d origin(static_cast<float>(sensor_W.x()), static_cast<float>(sensor_W.y()),
                                static_cast<float>(sensor_W.z()));
  tree.insertPointCloud(cloud, origin, settings.max_range > 0 ? settings.max_range : -1.0,
                        /*lazy_eval=*/false, /*discretize=*/true);
  tree.updateInnerOccupancy();
  tree.toMaxLikelihood();
  tree.prune();
  return impl;
}

}  // namespace

LevelledScan CleanAndLevel(const Scan& scan, const CaptureSettings& settings) {
  GE_DEMAND(settings.IsValid());
  LevelledScan out;
  out.source = scan.source;
  out.voxel_size = settings.voxel_size;
  CaptureReport& r = out.report;
  out.points_W = CleanPoints(scan, settings, &r);
  const Eigen::Vector3d p_AS = scan.X_AS.translation();
  if (settings.level) Level(out.points_W, p_AS, settings.plane_distance, &r);
  for (Eigen::Vector3d& p : out.points_W) p = r.X_WA * p;
  r.sensor_origin_W = r.X_WA * p_AS;
  return out;
}

SceneMap Capture(const Scan& scan, const CaptureSettings& settings,
                 const std::vector<PlacedMesh>& parts, CaptureReport* report) {
  return Capture(CleanAndLevel(scan, settings), settings, parts, report);
}

SceneMap Capture(LevelledScan scan, const CaptureSettings& settings,
                 const std::vector<PlacedMesh>& parts, CaptureReport* report) {
  GE_DEMAND(settings.IsValid());
  CaptureReport r = scan.report;
  Points& points = scan.points_W;
  r.removed_parts = internal::RemovePartPoints(parts, settings.remove_tolerance, &points);
  r.inserted = static_cast<std::int64_t>(points.size());
  RequirePoints(points, scan.source, "removing the object and neighbours",
                "every point lies within capture.remove_tolerance of a part: check their "
                "poses");

  std::unique_ptr<SceneMap::Impl> impl = InsertRays(points, r.sensor_origin_W, settings);
  const internal::VoxelCounts counts = internal::CountVoxels(impl->tree);
  r.occupied_voxels = counts.occupied;
  r.free_voxels = counts.free;
  if (report) *report = r;
  return SceneMap(std::move(impl));
}

}  // namespace ge::scene
