#pragma once

#include <vector>

#include "ge/collision/collision_world.h"
#include "ge/collision/ray_caster.h"
#include "ge/core/task_spec.h"

namespace ge::collision {

/// Solids that a placed gripper must stay clear of. Surface tests alone miss a gripper part
/// swallowed whole by a mesh, so each mesh also keeps a ray caster for containment. Queries
/// are const and safe from many threads at once.
class SolidWorld {
 public:
  /// The cell's fixed obstacles: planes, boxes, fixed meshes and the scanned map.
  void AddEnvironment(const Environment& environment);
  void AddMesh(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WM);

  /// True when any of `parts` (world poses) touches a solid.
  bool Collides(const std::vector<PlacedShape>& parts) const { return world_.Collides(parts); }
  /// True when any point (world frame) lies inside one of the meshes.
  bool Encloses(const std::vector<Eigen::Vector3d>& points_W) const;

 private:
  CollisionWorld world_;
  std::vector<RayCaster> casters_;
  std::vector<Eigen::Isometry3d> X_MW_;
};

}  // namespace ge::collision
