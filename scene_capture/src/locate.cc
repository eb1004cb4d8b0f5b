// Finding the target part in a levelled scan: a box fitted to a cluster of the points above
// the plane, or the part's mesh registered to them (register_mesh.h).

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "ge/core/error.h"
#include "ge/core/object_model.h"
#include "ge/core/params.h"
#include "ge/scene_capture/scene_capture.h"
#include "part_removal.h"
#include "pcl_stages.h"
#include "register_mesh.h"

namespace ge::scene {
namespace {

using internal::Points;

// The share of a cluster's points left out at each end of its extents: the mixed pixels
// at a box's silhouette and the depth noise would otherwise widen the fitted box.
constexpr double kTrim = 0.01;
// The top face's points: within this of the box's height. A box seen from the side, with
// fewer top points than kMinTopPoints, is fitted to all its points.
constexpr double kTopBand = 0.015;
constexpr std::size_t kMinTopPoints = 30;
// The footprint's orientation: a coarse search over 90° in 1° steps, then 0.05° steps
// about the best.
constexpr int kCoarseSteps = 90;
constexpr int kFineSteps = 40;

struct BoxFit {
  Eigen::Isometry3d X_WB{Eigen::Isometry3d::Identity()};
  Eigen::Vector3d size{Eigen::Vector3d::Zero()};  // long, short, height
};

// The value below which a share q of `values` lies (reorders them).
double Quantile(std::vector<double>* values, double q) {
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(values->size() - 1));
  std::nth_element(values->begin(), values->begin() + k, values->end());
  return (*values)[static_cast<std::size_t>(k)];
}

struct Footprint {
  double angle{0};  // of its first side from W's x axis
  Eigen::Vector2d lo{Eigen::Vector2d::Zero()}, hi{Eigen::Vector2d::Zero()};
  double Area() const { return (hi - lo).prod(); }
};

// The trimmed extents of the points' projections on the plane along `angle` and normal to it.
Footprint Extents(const std::vector<Eigen::Vector2d>& xy, double angle) {
  const Eigen::Vector2d u(std::cos(angle), std::sin(angle)), v(-u.y(), u.x());
  std::vector<double> a(xy.size()), b(xy.size());
  for (std::size_t i = 0; i < xy.size(); ++i) {
    a[i] = u.dot(xy[i]);
    b[i] = v.dot(xy[i]);
  }
  Footprint f;
  f.angle = angle;
  f.lo = {Quantile(&a, kTrim), Quantile(&b, kTrim)};
  f.hi = {Quantile(&a, 1 - kTrim), Quantile(&b, 1 - kTrim)};
  return f;
}

// The oriented box of least volume about W's z axis (the plane's normal) that holds the
// cluster's top, trimmed, standing on z = 0: its footprint is the least-area rectangle
// about the points of its top face. A sensor above the box sees that face whole, and the
// mixed pixels along the box's silhouette, which fall between its top and the floor behind
// it, are left out.
BoxFit FitBox(const Points& points_W, const std::vector<int>& cluster) {
  std::vector<double> z;
  for (int i : cluster) z.push_back(points_W[static_cast<std::size_t>(i)].z());
  const double height = Quantile(&z, 1 - kTrim);
  std::vector<Eigen::Vector2d> xy, top;
  for (int i : cluster) {
    const Eigen::Vector3d& p = points_W[static_cast<std::size_t>(i)];
    xy.push_back(p.head<2>());
    if (p.z() >= height - kTopBand) top.push_back(p.head<2>());
  }
  if (top.size() >= kMinTopPoints) xy = std::move(top);
  Footprint best = Extents(xy, 0);
  const double coarse = M_PI / 2 / kCoarseSteps;
  for (int k = 1; k < kCoarseSteps; ++k) {
    const Footprint f = Extents(xy, k * coarse);
    if (f.Area() < best.Area()) best = f;
  }
  const double around = best.angle;
  for (int k = -kFineSteps / 2; k <= kFineSteps / 2; ++k) {
    const Footprint f = Extents(xy, around + k * coarse * 2 / kFineSteps);
    if (f.Area() < best.Area()) best = f;
  }
  // The long side along the box's x; the angle in (-90°, 90°], so that the same box in
  // another scan gets the same frame.
  Eigen::Vector2d side = best.hi - best.lo;
  Eigen::Vector2d centre_uv = (best.hi + best.lo) / 2;
  double angle = best.angle;
  if (side.y() > side.x()) {
    angle += M_PI / 2;
    side = {side.y(), side.x()};
    centre_uv = {centre_uv.y(), -centre_uv.x()};  // (u, v) of the turned frame
  }
  const Eigen::Rotation2Dd to_w(angle);
  const Eigen::Vector2d centre = to_w * centre_uv;
  while (angle > M_PI / 2) angle -= M_PI;
  while (angle <= -M_PI / 2) angle += M_PI;

  BoxFit fit;
  fit.size = {side.x(), side.y(), height};
  fit.X_WB.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  fit.X_WB.translation() = Eigen::Vector3d(centre.x(), centre.y(), height / 2);
  return fit;
}

// RMS distance of the cluster's points to the surface of the box.
double SurfaceRms(const Points& points_W, const std::vector<int>& cluster, const BoxFit& box) {
  const Eigen::Isometry3d X_BW = box.X_WB.inverse();
  const Eigen::Array3d half = box.size.array() / 2;
  double sum = 0;
  for (int i : cluster) {
    const Eigen::Array3d q = (X_BW * points_W[static_cast<std::size_t>(i)]).array().abs();
    const Eigen::Array3d outside = (q - half).max(0);
    const double d = (q <= half).all() ? (half - q).minCoeff() : outside.matrix().norm();
    sum += d * d;
  }
  return std::sqrt(sum / static_cast<double>(cluster.size()));
}

LocatedPart BoxPart(const Points& points_W, const std::vector<int>& cluster) {
  const BoxFit fit = FitBox(points_W, cluster);
  LocatedPart part;
  part.shape = "box";
  part.X_WO = fit.X_WB;
  part.size = fit.size;
  part.points = static_cast<std::int64_t>(cluster.size());
  part.rms = SurfaceRms(points_W, cluster, fit);
  return part;
}

bool FitsSize(const LocateSettings& locate, const Eigen::Vector3d& size) {
  if (!locate.size) return true;
  return (size.array() >= locate.size->min().array()).all() &&
         (size.array() <= locate.size->max().array()).all();
}

// The indices of the scan's points at least min_height above the plane.
std::vector<int> AbovePlane(const Points& points_W, double min_height) {
  std::vector<int> above;
  for (std::size_t i = 0; i < points_W.size(); ++i) {
    if (points_W[i].z() >= min_height) above.push_back(static_cast<int>(i));
  }
  return above;
}

Points Subset(const Points& points, const std::vector<int>& indices) {
  Points subset;
  subset.reserve(indices.size());
  for (int i : indices) subset.push_back(points[static_cast<std::size_t>(i)]);
  return subset;
}

// The clusters of the points `above` (indices into points_W), as indices into points_W.
std::vector<std::vector<int>> Clusters(const Points& points_W, const std::vector<int>& above,
                                       const LocateSettings& locate) {
  std::vector<std::vector<int>> clusters = internal::EuclideanClusters(
      Subset(points_W, above), locate.cluster_tolerance, locate.min_points);
  for (std::vector<int>& cluster : clusters) {
    for (int& i : cluster) i = above[static_cast<std::size_t>(i)];
  }
  return clusters;
}

void RemoveIndices(std::vector<int> indices, Points* points) {
  std::sort(indices.begin(), indices.end());
  std::size_t next = 0, kept = 0;
  for (std::size_t i = 0; i < points->size(); ++i) {
    if (next < indices.size() && indices[next] == static_cast<int>(i)) {
      ++next;
      continue;
    }
    (*points)[kept++] = (*points)[i];
  }
  points->resize(kept);
}

[[noreturn]] void NotFound(const LevelledScan& scan, const std::string& why) {
  throw PartNotFound(scan.source + ": locate found no part: " + why);
}

// The target box: among the clusters whose box fits locate.size, the one nearest
// locate.near, or else the largest.
LocatedPart LocateBox(const LocateSettings& locate, LevelledScan* scan) {
  const Points& points = scan->points_W;
  const std::vector<std::vector<int>> clusters =
      Clusters(points, AbovePlane(points, locate.min_height), locate);
  if (clusters.empty()) {
    NotFound(*scan, "no cluster of " + std::to_string(locate.min_points) +
                        " points or more stands locate.min_height above the plane");
  }
  std::vector<LocatedPart> fits;
  std::size_t chosen = clusters.size();
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    fits.push_back(BoxPart(points, clusters[c]));
    if (!FitsSize(locate, fits.back().size)) continue;
    const double d = locate.HasNear() ? (fits.back().X_WO.translation() - locate.near).norm() : 0;
    if (chosen == clusters.size() || d < nearest) {
      chosen = c;
      nearest = d;
    }
  }
  if (chosen == clusters.size()) {
    std::string seen;
    for (std::size_t c = 0; c < std::min<std::size_t>(fits.size(), 5); ++c) {
      seen += (c ? "; " : "") + ge::internal::FormatSizeMm(fits[c].size) + " (" +
              std::to_string(fits[c].points) + " points)";
    }
    NotFound(*scan, "no cluster's box lies within locate.size (" +
                        ge::internal::FormatSizeMm(locate.size->min()) + " to " +
                        ge::internal::FormatSizeMm(locate.size->max()) + "); the largest of the " +
                        std::to_string(clusters.size()) + " clusters are " + seen);
  }
  RemoveIndices(clusters[chosen], &scan->points_W);
  return fits[chosen];
}

// Up to locate.count instances of `part`, each registered to the points above the plane
// and its points removed before the next is sought; the first must be found.
void LocateMeshes(const LocateSettings& locate, const TriangleMesh& part, LevelledScan* scan,
                  std::vector<LocatedPart>* located) {
  internal::MeshRegistrationParams params;
  if (scan->voxel_size > 0) params.voxel = scan->voxel_size;
  params.max_rms = locate.max_rms;
  params.min_fitness = locate.min_fitness;
  for (int k = 0; k < locate.count; ++k) {
    const Points above = Subset(scan->points_W, AbovePlane(scan->points_W, locate.min_height));
    const internal::MeshRegistration r =
        internal::RegisterMesh(above, part, scan->report.sensor_origin_W, params);
    if (!r.found) {
      if (k == 0) NotFound(*scan, "the part's mesh does not register: " + r.reason);
      break;
    }
    LocatedPart& found = located->emplace_back();
    found.shape = "mesh";
    found.X_WO = r.X_WM;
    found.points = r.inliers;
    found.rms = r.rms;
    found.fitness = r.fitness;
    internal::RemovePartPoints({{&part, r.X_WM}}, params.inlier_distance, &scan->points_W);
  }
}

// With `others: movable`, a box per cluster left above the plane, its points removed.
void LocateOthers(const LocateSettings& locate, LevelledScan* scan,
                  std::vector<LocatedPart>* located) {
  Points& points = scan->points_W;
  const std::vector<std::vector<int>> clusters =
      Clusters(points, AbovePlane(points, locate.min_height), locate);
  std::vector<int> removed;
  for (const std::vector<int>& cluster : clusters) {
    located->push_back(BoxPart(points, cluster));
    removed.insert(removed.end(), cluster.begin(), cluster.end());
  }
  RemoveIndices(std::move(removed), &points);
}

}  // namespace

std::vector<LocatedPart> LocateParts(const LocateSettings& locate, const TriangleMesh& part,
                                     LevelledScan* scan) {
  std::vector<LocatedPart> located;
  if (locate.fit == "box") {
    located.push_back(LocateBox(locate, scan));
  } else {
    LocateMeshes(locate, part, scan, &located);
  }
  if (locate.others == "movable") LocateOthers(locate, scan, &located);
  return located;
}

void PlaceLocatedParts(std::vector<LocatedPart> located, TaskSpec* task) {
  // Once per task: a second call would add the neighbours again.
  GE_DEMAND(!located.empty() && task->located.empty());
  const ObjectModel part = task->object;
  const auto model = [&part](const LocatedPart& p, const std::string& name) {
    if (p.shape != "box") return part;
    ObjectModel box = MakeObjectModel(name, MakeBoxMesh(p.size), part.mass, part.friction);
    box.source = part.source;
    return box;
  };
  task->object = model(located.front(), part.name);
  task->X_WO = located.front().X_WO;
  for (std::size_t i = 1; i < located.size(); ++i) {
    task->neighbours.push_back(
        {model(located[i], part.name + " neighbour " + std::to_string(i)), located[i].X_WO});
  }
  task->located = std::move(located);
}

}  // namespace ge::scene
