#include "part_removal.h"

#include <algorithm>

#include "ge/collision/ray_caster.h"
#include "ge/core/error.h"

namespace ge::scene::internal {
namespace {

// One part in its own frame M: the ray caster for "inside", and each triangle's box grown
// by the tolerance, which rejects most triangles before the exact distance.
class PartProbe {
 public:
  PartProbe(const PlacedMesh& part, double tolerance)
      : mesh_(*part.mesh),
        caster_(mesh_),
        X_MW_(part.X_WM.inverse()),
        tolerance_(tolerance),
        grown_(mesh_.Bounds()) {
    const Eigen::Vector3d margin = Eigen::Vector3d::Constant(tolerance);
    grown_.min() -= margin;
    grown_.max() += margin;
    boxes_.reserve(mesh_.triangles.size());
    for (const Eigen::Vector3i& f : mesh_.triangles) {
      Eigen::AlignedBox3d box;
      for (int k = 0; k < 3; ++k) box.extend(mesh_.vertices[f[k]]);
      box.min() -= margin;
      box.max() += margin;
      boxes_.push_back(box);
    }
  }

  bool Covers(const Eigen::Vector3d& p_W) const {
    const Eigen::Vector3d p_M = X_MW_ * p_W;
    if (!grown_.contains(p_M)) return false;
    if (caster_.Contains(p_M)) return true;
    const double tolerance_sq = tolerance_ * tolerance_;
    for (std::size_t t = 0; t < boxes_.size(); ++t) {
      if (!boxes_[t].contains(p_M)) continue;
      const Eigen::Vector3i& f = mesh_.triangles[t];
      const Eigen::Vector3d q = ClosestPointOnTriangle(p_M, mesh_.vertices[f[0]],
                                                       mesh_.vertices[f[1]], mesh_.vertices[f[2]]);
      if ((q - p_M).squaredNorm() <= tolerance_sq) return true;
    }
    return false;
  }

 private:
  const TriangleMesh& mesh_;
  collision::RayCaster caster_;
  Eigen::Isometry3d X_MW_;
  double tolerance_;
  Eigen::AlignedBox3d grown_;
  std::vector<Eigen::AlignedBox3d> boxes_;
};

}  // namespace

Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

std::int64_t RemovePartPoints(const std::vector<PlacedMesh>& parts, double tolerance,
                              std::vector<Eigen::Vector3d>* points_W) {
  std::vector<PartProbe> probes;
  probes.reserve(parts.size());
  for (const PlacedMesh& part : parts) {
    GE_DEMAND(part.mesh != nullptr);
    if (!part.mesh->empty()) probes.emplace_back(part, tolerance);
  }
  const auto before = static_cast<std::int64_t>(points_W->size());
  const auto covered = [&](const Eigen::Vector3d& p) {
    return std::any_of(probes.begin(), probes.end(),
                       [&](const PartProbe& probe) { return probe.Covers(p); });
  };
  points_W->erase(std::remove_if(points_W->begin(), points_W->end(), covered), points_W->end());
  return before - static_cast<std::int64_t>(points_W->size());
}

}  // namespace ge::scene::internal
