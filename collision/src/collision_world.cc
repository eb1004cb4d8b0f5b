#include "ge/collision/collision_world.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/narrowphase/collision.h>
#include <octomap/OcTree.h>

#include <cmath>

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

Shape Shape::FromOccupancy(const OccupancyMap& map) {
  GE_DEMAND(!map.empty() && map.resolution > 0);
  auto tree = std::make_shared<octomap::OcTree>(map.resolution);
  Eigen::AlignedBox3d bounds;
  // A merged leaf goes in as every finest voxel it covers, so that it is solid throughout;
  // pruning then merges them back into one node.
  for (const OccupancyMap::Cell& cell : map.cells) {
    const int n = static_cast<int>(std::lround(cell.size / map.resolution));
    GE_DEMAND(n >= 1);
    const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * cell.size);
    bounds.extend(cell.centre - half).extend(cell.centre + half);
    const Eigen::Vector3d first =
        cell.centre - Eigen::Vector3d::Constant(0.5 * (n - 1) * map.resolution);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        for (int k = 0; k < n; ++k) {
          const Eigen::Vector3d p = first + map.resolution * Eigen::Vector3d(i, j, k);
          tree->updateNode(octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                            static_cast<float>(p.z())),
                           true, /*lazy_eval=*/true);
        }
      }
    }
  }
  tree->updateInnerOccupancy();
  tree->prune();
  auto octree = std::make_shared<fcl::OcTreed>(std::shared_ptr<const octomap::OcTree>(tree));
  // fcl bounds an octree by its whole cube (2^16 cells a side); the cells' own bounds let
  // queries away from the map skip it. The traversal itself starts from the cube.
  octree->aabb_local = fcl::AABBd(bounds.min(), bounds.max());
  octree->aabb_center = bounds.center();
  octree->aabb_radius = 0.5 * bounds.diagonal().norm();
  return Shape(std::make_shared<const Impl>(Impl{std::move(octree)}));
}

namespace {

// World bounds of a shape at X, as fcl's CollisionObject computes them, but from the local
// bounds computed once with the shape: that constructor recomputes them, writing to the
// geometry that every thread shares.
fcl::AABBd WorldBounds(const Shape& shape, const Eigen::Isometry3d& X) {
  const fcl::CollisionGeometryd& g = *shape.impl().geometry;
  if (X.linear().isIdentity()) return fcl::translate(g.aabb_local, X.translation());
  const Eigen::Vector3d c = X * g.aabb_center;
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(g.aabb_radius);
  return fcl::AABBd(c - r, c + r);
}

}  // namespace

class CollisionWorld::Impl {
 public:
  struct Fixed {
    Shape shape;
    Eigen::Isometry3d X_WS;
    fcl::AABBd bounds_W;
  };
  std::vector<Fixed> fixed;
};

CollisionWorld::CollisionWorld() : impl_(std::make_unique<Impl>()) {}
CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

void CollisionWorld::Add(const Shape& shape, const Eigen::Isometry3d& X_WS) {
  impl_->fixed.push_back({shape, X_WS, WorldBounds(shape, X_WS)});
}

int CollisionWorld::size() const { return static_cast<int>(impl_->fixed.size()); }

bool CollisionWorld::Collides(const std::vector<PlacedShape>& parts) const {
  const fcl::CollisionRequestd request;  // one contact is enough to say yes
  for (const PlacedShape& part : parts) {
    // Geometries and poses only: no fcl object, whose constructor writes to the geometry.
    const fcl::AABBd bounds_W = WorldBounds(part.shape, part.X);
    for (const Impl::Fixed& fixed : impl_->fixed) {
      if (!bounds_W.overlap(fixed.bounds_W)) continue;
      fcl::CollisionResultd result;
      if (fcl::collide(part.shape.impl().geometry.get(), part.X, fixed.shape.impl().geometry.get(),
                       fixed.X_WS, request, result) > 0) {
        return true;
      }
    }
  }
  return false;
}

}  // namespace ge::collision
