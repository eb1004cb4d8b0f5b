#pragma once

#include <memory>
#include <vector>

#include "ge/core/geometry.h"
#include "ge/core/mesh.h"
#include "ge/core/occupancy_map.h"

namespace ge::collision {

/// Immutable collision geometry in its own frame, built once and shared between threads.
class Shape {
 public:
  static Shape FromMesh(const TriangleMesh& mesh);
  static Shape FromBox(const Eigen::Vector3d& size);  // centred at the origin
  static Shape FromPlane(const Plane& plane);         // the solid half-space
  /// The occupied cells as solid boxes, in the map's (world) frame: place it at identity.
  /// Unknown space counts as free. The map must not be empty.
  static Shape FromOccupancy(const OccupancyMap& map);

  struct Impl;  // src/: owns the fcl geometry
  const Impl& impl() const { return *impl_; }

 private:
  explicit Shape(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

/// A shape placed in a frame.
struct PlacedShape {
  Shape shape;
  Eigen::Isometry3d X{Eigen::Isometry3d::Identity()};
};

/// A fixed set of placed shapes. Queries are const and safe from many threads at once.
class CollisionWorld {
 public:
  CollisionWorld();
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  void Add(const Shape& shape, const Eigen::Isometry3d& X_WS);
  int size() const;

  /// True when any of `parts` (poses in the world frame) touches any shape of the world.
  bool Collides(const std::vector<PlacedShape>& parts) const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ge::collision
