#include "bullet_shapes.h"

#include "ge/core/gripper.h"
#include "hull_contact.h"

namespace ge::sim::internal {

btVector3 ToBt(const Eigen::Vector3d& v) {
  return {static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z())};
}
Eigen::Vector3d FromBt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

btTransform ToBt(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  return btTransform(
      btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
      ToBt(X.translation()));
}

Eigen::Isometry3d FromBt(const btTransform& T) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const btMatrix3x3& R = T.getBasis();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) X.linear()(i, j) = R[i][j];
  }
  X.translation() = FromBt(T.getOrigin());
  return X;
}

std::unique_ptr<btConvexHullShape> MakeHull(const std::vector<Eigen::Vector3d>& points,
                                            double margin) {
  auto shape = std::make_unique<FeatureHull>();
  for (const Eigen::Vector3d& point : points) shape->addPoint(ToBt(point), false);
  // The margin first: the cached bounds include the margin of the moment, and with
  // Bullet's 4 cm default every piece's bounds were 4 cm too wide (two neighbouring Dolts
  // then tested nearly all of their 115 x 115 piece pairs every step).
  shape->setMargin(margin);
  shape->recalcLocalAabb();
  // Polyhedral features give whole contact patches instead of single points.
  shape->InitializeFeatures();
  return shape;
}

namespace {

std::vector<Eigen::Vector3d> BoxCorners(const Eigen::Vector3d& half) {
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i) {
    corners.emplace_back((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(),
                         (i & 4) ? half.z() : -half.z());
  }
  return corners;
}

}  // namespace

std::unique_ptr<btConvexHullShape> MakeBoxHull(const Eigen::Vector3d& half) {
  return MakeHull(BoxCorners(half), 0.0);
}

std::unique_ptr<btCompoundShape> MakeCompound(
    const std::vector<std::vector<Eigen::Vector3d>>& hulls, const SimParams& p, double margin,
    std::vector<std::unique_ptr<btCollisionShape>>* owned) {
  auto compound =
      std::make_unique<FixedThresholdCompound>(p.contact_threshold, static_cast<int>(hulls.size()));
  for (const std::vector<Eigen::Vector3d>& hull : hulls) {
    std::unique_ptr<btConvexHullShape> shape = MakeHull(hull, margin);
    btTransform identity;
    identity.setIdentity();
    compound->addChildShape(identity, shape.get());
    owned->push_back(std::move(shape));
  }
  compound->setMargin(margin);
  return compound;
}

WorkspaceShapes::WorkspaceShapes(const SimModel::Data& m) {
  object_ = MakeCompound(m.object.hulls_P, m.params, m.params.collision_margin, &owned_);
  for (const BodySpec& n : m.neighbours) {
    neighbours_.push_back(MakeCompound(n.hulls_P, m.params, m.params.collision_margin, &owned_));
  }
  if (m.gripper.HasBoxJaws()) {
    // A hull of the box's corners, not a btBoxShape: with polyhedral features on both,
    // Bullet's box-versus-hull clipping missed contacts until jaws sank 5 mm into parts.
    jaw_ = AddBoxHull(0.5 * m.jaw_box_size, m.params);
  } else {
    auto compound = MakeCompound(m.jaw_hulls_C, m.params, 0.0, &owned_);
    jaw_ = compound.get();
    owned_.push_back(std::move(compound));
  }
  // The base is a compound so that its body frame can be the gripper frame G itself.
  base_ = std::make_unique<FixedThresholdCompound>(m.params.contact_threshold);
  base_->addChildShape(ToBt(X_GBase(m.gripper)), AddBoxHull(0.5 * BaseSize(m.gripper), m.params));
  AddEnvironment(m);
}

btCollisionShape* WorkspaceShapes::AddBoxHull(const Eigen::Vector3d& half, const SimParams& p) {
  // At full size, as every other hull: two hulls meet at their faces (the polyhedral
  // clipping adds no margin), so jaws of every shape close on a part where it is.
  std::unique_ptr<btCompoundShape> shape = MakeCompound({BoxCorners(half)}, p, 0.0, &owned_);
  btCollisionShape* out = shape.get();
  owned_.push_back(std::move(shape));
  return out;
}

void WorkspaceShapes::AddStatic(std::unique_ptr<btCollisionShape> shape, const btTransform& X_W) {
  statics_.push_back({shape.get(), X_W});
  owned_.push_back(std::move(shape));
}

void WorkspaceShapes::AddEnvironment(const SimModel::Data& m) {
  const double margin = m.params.collision_margin;
  for (const Plane& plane : m.environment.planes) {
    AddStatic(std::make_unique<btStaticPlaneShape>(ToBt(plane.normal), plane.offset),
              btTransform::getIdentity());
  }
  for (const Box& box : m.environment.boxes) {
    AddStatic(MakeBoxHull(0.5 * box.size), ToBt(box.X_WB));
  }
  for (const StaticMesh& mesh : m.environment.meshes) {
    // Bullet keeps pointers into the index and vertex arrays of the interface.
    auto triangles = std::make_unique<btTriangleMesh>();
    for (const Eigen::Vector3i& f : mesh.mesh.triangles) {
      triangles->addTriangle(ToBt(mesh.mesh.vertices[f[0]]), ToBt(mesh.mesh.vertices[f[1]]),
                             ToBt(mesh.mesh.vertices[f[2]]));
    }
    auto shape = std::make_unique<btBvhTriangleMeshShape>(triangles.get(), true);
    shape->setMargin(margin);
    AddStatic(std::move(shape), ToBt(mesh.X_WM));
    triangle_meshes_.push_back(std::move(triangles));
  }
  if (m.map_boxes.empty()) return;
  // One static body of boxes: its compound's tree pairs a body with the boxes near it
  // only. A fixed threshold: Bullet's own scales with a shape's extent and a pair takes the
  // smaller of its two, so a small map would shrink every contact's threshold.
  auto map = std::make_unique<FixedThresholdCompound>(m.params.contact_threshold,
                                                      static_cast<int>(m.map_boxes.size()));
  for (const Eigen::AlignedBox3d& box : m.map_boxes) {
    auto child = MakeBoxHull(0.5 * box.sizes());
    map->addChildShape(btTransform(btQuaternion::getIdentity(), ToBt(box.center())), child.get());
    owned_.push_back(std::move(child));
  }
  map->setMargin(margin);
  AddStatic(std::move(map), btTransform::getIdentity());
}

}  // namespace ge::sim::internal
