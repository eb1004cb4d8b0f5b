#pragma once

#include <vector>

#include "ge/collision/collision_world.h"
#include "ge/core/gripper.h"

namespace ge::collision {

/// A gripper's collision geometry, built once per design and shared by all threads.
class GripperGeometry {
 public:
  explicit GripperGeometry(const GripperDesign& design);

  const GripperDesign& design() const { return design_; }
  /// Jaws `opening` apart and the base, with the gripper at X_WG.
  std::vector<PlacedShape> Place(const Eigen::Isometry3d& X_WG, double opening) const;
  /// One point inside each part placed by Place(), in the same order: used to catch a part
  /// swallowed whole by a closed mesh, which surface-intersection tests cannot see.
  std::vector<Eigen::Vector3d> InteriorPoints(const Eigen::Isometry3d& X_WG, double opening) const;

 private:
  GripperGeometry(const GripperDesign& design, const TriangleMesh& jaw);

  GripperDesign design_;
  Shape jaw_;
  Eigen::Isometry3d X_JShape_;  // the jaw shape's own frame in J (a box is centred)
  Shape base_;
  Eigen::Vector3d p_J_inside_;  // a point inside the jaw, J frame
};

}  // namespace ge::collision
