#pragma once

#include <btBulletDynamicsCommon.h>

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "ge/core/task_spec.h"
#include "model_data.h"

namespace ge::sim::internal {

// Bullet's Debian build is single precision: values cross over as floats.
btVector3 ToBt(const Eigen::Vector3d& v);
Eigen::Vector3d FromBt(const btVector3& v);
btTransform ToBt(const Eigen::Isometry3d& X);
Eigen::Isometry3d FromBt(const btTransform& T);

// A compound with a fixed contact threshold (SimParams::contact_threshold). Bullet's default
// scales it with each shape's size (1-3 mm here). S moves by at most 0.03 between 2.5 and 5 mm.
class FixedThresholdCompound : public btCompoundShape {
 public:
  explicit FixedThresholdCompound(double threshold, int children = 0)
      : btCompoundShape(/*enableDynamicAabbTree=*/true, children),
        threshold_(static_cast<btScalar>(threshold)) {}
  btScalar getContactBreakingThreshold(btScalar) const override { return threshold_; }

 private:
  btScalar threshold_;
};

// A convex hull of `points` with polyhedral features, its bounds computed at `margin`.
std::unique_ptr<btConvexHullShape> MakeHull(const std::vector<Eigen::Vector3d>& points,
                                            double margin);

// The hull of a box of half extents `half` (m), at full size and without margin, as for
// every box of the world: jaws, base, the environment's boxes and the map's voxels. Bullet's
// btBoxShape lost contacts with a hull once it was 1 mm deep into a box under 10 mm (GJK
// and EPA on its margin), so the jaws passed through a scanned map's voxels unseen.
std::unique_ptr<btConvexHullShape> MakeBoxHull(const Eigen::Vector3d& half);

// Convex hulls with polyhedral features as one compound; the hulls go to `owned`.
std::unique_ptr<btCompoundShape> MakeCompound(
    const std::vector<std::vector<Eigen::Vector3d>>& hulls, const SimParams& p, double margin,
    std::vector<std::unique_ptr<btCollisionShape>>* owned);

// The Bullet shapes of a model, built once per workspace and shared by all its episodes.
class WorkspaceShapes {
 public:
  explicit WorkspaceShapes(const SimModel::Data& m);

  // A shape of the static environment and where it lies.
  struct Static {
    btCollisionShape* shape{nullptr};
    btTransform X_W;
  };

  btCollisionShape* object() const { return object_.get(); }
  btCollisionShape* neighbour(size_t i) const { return neighbours_[i].get(); }
  btCollisionShape* jaw() const { return jaw_; }
  btCollisionShape* base() const { return base_.get(); }
  const std::vector<Static>& statics() const { return statics_; }

 private:
  // A box of half extents `half` (m) as a convex hull with polyhedral features; owned here.
  btCollisionShape* AddBoxHull(const Eigen::Vector3d& half, const SimParams& p);
  // Places `shape` (owned here from now on) in the static environment at X_W.
  void AddStatic(std::unique_ptr<btCollisionShape> shape, const btTransform& X_W);
  void AddEnvironment(const SimModel::Data& m);

  std::vector<std::unique_ptr<btTriangleMesh>> triangle_meshes_;  // outlive their shapes
  std::vector<std::unique_ptr<btCollisionShape>> owned_;
  std::unique_ptr<btCompoundShape> object_;
  std::vector<std::unique_ptr<btCompoundShape>> neighbours_;
  btCollisionShape* jaw_{nullptr};
  std::unique_ptr<btCompoundShape> base_;
  std::vector<Static> statics_;
};

}  // namespace ge::sim::internal
