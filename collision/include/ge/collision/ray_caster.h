#pragma once

#include <vector>

#include "ge/core/mesh.h"

namespace ge::collision {

struct RayHit {
  double t{0};  // distance along the unit ray direction (m)
  int triangle{0};
};

/// Ray queries against one triangle mesh, through a bounding-volume hierarchy built once.
/// Const queries are safe from many threads.
class RayCaster {
 public:
  explicit RayCaster(const TriangleMesh& mesh);

  /// Every hit with t in (t_min, t_max) along origin + t * direction (unit), nearest first.
  void CastAll(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min,
               double t_max, std::vector<RayHit>* hits) const;

  /// True when p lies inside the closed mesh (crossing parity along a fixed direction).
  bool Contains(const Eigen::Vector3d& p) const;

  const TriangleMesh& mesh() const { return mesh_; }

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    int first{0};  // leaves: range in order_; inner nodes: index of the left child
    int count{0};  // 0 for inner nodes
  };
  int Build(int begin, int end);

  TriangleMesh mesh_;
  std::vector<int> order_;  // triangle indices, grouped by leaf
  std::vector<Node> nodes_;
};

}  // namespace ge::collision
