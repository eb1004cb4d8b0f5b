#include "pcl_stages.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/console/print.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "pcl_points.h"

namespace ge::scene::internal {

void SilencePcl() { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }

double VoxelGridCells(const Points& points, double leaf) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : points) box.extend(p);
  if (box.isEmpty()) return 0;
  const Eigen::Array3d cells = (box.sizes().array() / leaf).floor() + 1;
  return cells.prod();
}

Points VoxelDownsample(const Points& points, double leaf) {
  SilencePcl();
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(ToPcl(points));
  const auto edge = static_cast<float>(leaf);
  grid.setLeafSize(edge, edge, edge);
  pcl::PointCloud<pcl::PointXYZ> out;
  grid.filter(out);
  return FromPcl(out);
}

Points RemoveStatisticalOutliers(const Points& points, int neighbours, double stddev) {
  // PCL reads past its neighbour lists, and divides by zero, on fewer points than this.
  if (points.size() < static_cast<std::size_t>(neighbours) + 2) return points;
  SilencePcl();
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(ToPcl(points));
  sor.setMeanK(neighbours);
  sor.setStddevMulThresh(stddev);
  pcl::PointCloud<pcl::PointXYZ> out;
  sor.filter(out);
  return FromPcl(out);
}

PlaneFit FitPlane(const Points& points, double distance) {
  SilencePcl();
  // random = false: the model and RANSAC are seeded with 12345, and run on one thread.
  pcl::SACSegmentation<pcl::PointXYZ> seg(/*random=*/false);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(distance);
  seg.setMaxIterations(1000);
  seg.setOptimizeCoefficients(true);
  seg.setInputCloud(ToPcl(points));
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(inliers, coefficients);

  PlaneFit fit;
  if (inliers.indices.empty() || coefficients.values.size() != 4) return fit;
  const Eigen::Vector3d n(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
  const double norm = n.norm();
  if (!(norm > 0) || !std::isfinite(coefficients.values[3])) return fit;
  fit.found = true;
  fit.normal = n / norm;
  fit.offset = -coefficients.values[3] / norm;  // PCL: n.p + d = 0
  fit.inliers.assign(inliers.indices.begin(), inliers.indices.end());
  return fit;
}

std::vector<std::vector<int>> EuclideanClusters(const Points& points, double tolerance,
                                                int min_points) {
  if (points.empty()) return {};
  SilencePcl();
  const pcl::PointCloud<pcl::PointXYZ>::Ptr cloud = ToPcl(points);
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> extract;
  extract.setClusterTolerance(tolerance);
  extract.setMinClusterSize(min_points);
  extract.setMaxClusterSize(static_cast<int>(points.size()));
  extract.setSearchMethod(tree);
  extract.setInputCloud(cloud);
  std::vector<pcl::PointIndices> found;
  extract.extract(found);
  std::vector<std::vector<int>> clusters;
  for (const pcl::PointIndices& c : found) {
    clusters.emplace_back(c.indices.begin(), c.indices.end());
    std::sort(clusters.back().begin(), clusters.back().end());
  }
  // PCL sorts by size; equal sizes keep an order fixed by their first point.
  std::stable_sort(clusters.begin(), clusters.end(), [](const auto& a, const auto& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  return clusters;
}

}  // namespace ge::scene::internal
