#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

// The PCL stages of Capture, behind plain Eigen points: PCL's headers stay in pcl_stages.cc.
namespace ge::scene::internal {

using Points = std::vector<Eigen::Vector3d>;

/// Mutes PCL's console (its warnings and errors would print beside our InputErrors).
void SilencePcl();

/// Cells of edge `leaf` (m) the voxel grid over `points` would index; PCL's VoxelGrid
/// gives up (and returns its input) above INT32_MAX.
double VoxelGridCells(const Points& points, double leaf);

/// PCL VoxelGrid: the centroid of the points in each cell of edge `leaf` (m).
Points VoxelDownsample(const Points& points, double leaf);

/// PCL StatisticalOutlierRemoval: drops the points whose mean distance to their
/// `neighbours` nearest exceeds the cloud's mean by `stddev` standard deviations. A cloud
/// of fewer than neighbours + 2 points has no such statistics and is returned whole.
Points RemoveStatisticalOutliers(const Points& points, int neighbours, double stddev);

/// The dominant plane n.p = offset (|n| = 1), by PCL's RANSAC (SACMODEL_PLANE, fixed seed).
struct PlaneFit {
  bool found{false};  // false when RANSAC found no model at all
  Eigen::Vector3d normal{Eigen::Vector3d::UnitZ()};
  double offset{0};
  std::vector<int> inliers;  // indices into the points, within `distance` of the plane
};
PlaneFit FitPlane(const Points& points, double distance);

/// PCL EuclideanClusterExtraction: groups of points chained by gaps of at most `tolerance`
/// (m), of at least `min_points` each, largest first (indices into the points).
std::vector<std::vector<int>> EuclideanClusters(const Points& points, double tolerance,
                                                int min_points);

}  // namespace ge::scene::internal
