#include "ge/collision/collision_world.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include "ge/core/error.h"

namespace ge::collision {

struct Shape::Impl {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
};

Shape Shape::FromMesh(const TriangleMesh& mesh) {
  GE_DEMAND(!mesh.empty());
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& f : mesh.triangles) triangles.emplace_back(f[0], f[1], f[2]);
  model->beginModel(static_cast<int>(mesh.triangles.size()),
                    static_cast<int>(mesh.vertices.size()));
  model->addSubModel(mesh.vertices, triangles);
  model->endModel();
  model->computeLocalAABB();
  return Shape(std::make_shared<const Impl>(Impl{std::move(model)}));
}

Shape Shape::FromBox(const Eigen::Vector3d& size) {
  auto box = std::make_shared<fcl::Boxd>(size);
  box->computeLocalAABB();
  return Shape(std::make_shared<const Impl>(Impl{std::move(box)}));
}

Shape Shape::FromPlane(const Plane& plane) {
  auto half = std::make_shared<fcl::Halfspaced>(plane.normal, plane.offset);
  half->computeLocalAABB();
  return Shape(std::make_shared<const Impl>(Impl{std::move(half)}));
}

class CollisionWorld::Impl {
 public:
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  std::vector<Shape> shapes;  // keeps the geometry alive
};

CollisionWorld::CollisionWorld() : impl_(std::make_unique<Impl>()) {}
CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

void CollisionWorld::Add(const Shape& shape, const Eigen::Isometry3d& X_WS) {
  impl_->shapes.push_back(shape);
  impl_->objects.push_back(std::make_unique<fcl::CollisionObjectd>(shape.impl().geometry, X_WS));
}

int CollisionWorld::size() const { return static_cast<int>(impl_->objects.size()); }

bool CollisionWorld::Collides(const std::vector<PlacedShape>& parts) const {
  const fcl::CollisionRequestd request;  // one contact is enough to say yes
  for (const PlacedShape& part : parts) {
    // A fresh object per query: fcl objects cache their world AABB, so sharing one
    // between threads would race.
    const fcl::CollisionObjectd moving(part.shape.impl().geometry, part.X);
    for (const auto& fixed : impl_->objects) {
      if (!moving.getAABB().overlap(fixed->getAABB())) continue;
      fcl::CollisionResultd result;
      if (fcl::collide(&moving, fixed.get(), request, result) > 0) return true;
    }
  }
  return false;
}

}  // namespace ge::collision
