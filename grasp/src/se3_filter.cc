#include "ge/grasp/se3_filter.h"

// nanoflann 1.4's dynamic index leaves a bounding box unset until its first build, which
// GCC 12 flags once inlined here; the box is always built before it is read.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <cmath>
#include <nanoflann.hpp>

#include "ge/core/geometry.h"

namespace ge::grasp {
namespace {

// The kept TCPs, as nanoflann's dataset interface wants them.
struct KeptPoints {
  std::vector<Eigen::Vector3d> points;
  size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(size_t i, size_t k) const { return points[i][static_cast<int>(k)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<double, KeptPoints>,
                                               KeptPoints, 3>;

}  // namespace

double GraspAngle(const Eigen::Isometry3d& X_OA, const Eigen::Isometry3d& X_OB) {
  const Eigen::Matrix3d R_AB = X_OA.linear().transpose() * X_OB.linear();
  // Half a turn about z maps (x, y, z) to (-x, -y, z).
  const Eigen::Matrix3d flip = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  return std::min(RotationAngle(R_AB), RotationAngle(R_AB * flip));
}

bool TooClose(const GraspRecord& a, const GraspRecord& b, const FilterParams& params) {
  const Eigen::Vector3d d = a.X_OG.translation() - b.X_OG.translation();
  if (params.shape == "ball") {
    return d.norm() < params.distance && GraspAngle(a.X_OG, b.X_OG) < params.angle;
  }
  if (d.cwiseAbs().maxCoeff() >= params.distance) return false;
  const Eigen::AngleAxisd ra(a.X_OG.linear()), rb(b.X_OG.linear());
  return (ra.axis() - rb.axis()).cwiseAbs().maxCoeff() < 2 * std::sin(params.angle / 4) &&
         std::abs(ra.angle() - rb.angle()) < params.angle;
}

std::vector<GraspRecord> FilterSe3(const std::vector<GraspRecord>& grasps,
                                   const FilterParams& params) {
  std::vector<GraspRecord> kept;
  KeptPoints kept_points;
  KdTree tree(3, kept_points, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  std::vector<std::pair<size_t, double>> near;
  // The box's corners lie sqrt(3) times its half-width away.
  const double radius = params.shape == "ball" ? params.distance : std::sqrt(3.0) * params.distance;
  const double radius_sq = radius * radius;
  for (const GraspRecord& grasp : grasps) {
    const Eigen::Vector3d p = grasp.X_OG.translation();
    nanoflann::RadiusResultSet<double, size_t> result(radius_sq, near);
    tree.findNeighbors(result, p.data(), nanoflann::SearchParams());
    bool keep = true;
    for (const auto& [index, distance_sq] : near) {
      if (TooClose(grasp, kept[index], params)) {
        keep = false;
        break;
      }
    }
    if (!keep) continue;
    kept.push_back(grasp);
    kept_points.points.push_back(p);
    const auto last = static_cast<unsigned>(kept_points.points.size() - 1);
    tree.addPoints(last, last);
  }
  return kept;
}

}  // namespace ge::grasp
