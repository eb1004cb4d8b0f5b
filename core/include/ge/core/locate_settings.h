#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "ge/core/params.h"

namespace ge {

/// How the target part is found in a captured scan instead of placed by hand: a task's
/// `locate:` section. Both fits work in the levelled task frame W (the supporting plane is
/// z = 0): the points at least `min_height` above it are split into clusters.
struct LocateSettings {
  std::string fit{"box"};  // box: fit an oriented box to a cluster; mesh: register the part's
  // Hints that pick the box's cluster: the fitted sizes must lie in `size` (long, short,
  // height), and of those the cluster nearest `near` wins; without `near`, the largest.
  Eigen::Vector3d near{Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())};
  std::optional<Eigen::AlignedBox3d> size;
  double min_height{0.01};         // m
  double cluster_tolerance{0.02};  // m, PCL Euclidean clustering's distance
  int min_points{30};              // smaller clusters are noise, left in the map
  // The clusters that are not the target stay in the map (fixed), or become neighbours
  // (fitted boxes, each of the task's mass and friction) that the jaws may push (movable).
  std::string others{"fixed"};
  int count{1};             // mesh: instances sought, each removed before the next
  double max_rms{0.004};    // m, mesh: largest RMS distance of a registration's inliers
  double min_fitness{0.5};  // mesh: least share of the part's visible samples explained

  bool HasNear() const { return near.allFinite(); }
  static const ParamSpec<LocateSettings>& Spec();
};

/// One part found in a scan, with the figures of its fit.
struct LocatedPart {
  std::string shape{"box"};  // box: a fitted box of `size`; mesh: the task's part registered
  Eigen::Isometry3d X_WO{Eigen::Isometry3d::Identity()};
  Eigen::Vector3d size{Eigen::Vector3d::Zero()};  // box: long, short, height (m)
  std::int64_t points{0};  // box: the cluster's points; mesh: the registration's inliers
  double rms{0};           // m: box, the points' distance to its surface; mesh, the inliers'
  double fitness{0};       // mesh: the share of the part's visible samples explained
};

}  // namespace ge
