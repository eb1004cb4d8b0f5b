#include "ge/collision/solid_world.h"

#include "ge/core/error.h"

namespace ge::collision {

void SolidWorld::AddEnvironment(const Environment& environment) {
  GE_DEMAND(environment.MapResolved());
  for (const Plane& plane : environment.planes) {
    world_.Add(Shape::FromPlane(plane), Eigen::Isometry3d::Identity());
  }
  for (const Box& box : environment.boxes) world_.Add(Shape::FromBox(box.size), box.X_WB);
  if (!environment.map.empty()) {
    world_.Add(Shape::FromOccupancy(environment.map), Eigen::Isometry3d::Identity());
  }
  for (const StaticMesh& m : environment.meshes) AddMesh(m.mesh, m.X_WM);
}

void SolidWorld::AddMesh(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WM) {
  world_.Add(Shape::FromMesh(mesh), X_WM);
  casters_.emplace_back(mesh);
  X_MW_.push_back(X_WM.inverse());
}

bool SolidWorld::Encloses(const std::vector<Eigen::Vector3d>& points_W) const {
  for (size_t i = 0; i < casters_.size(); ++i) {
    for (const Eigen::Vector3d& p_W : points_W) {
      if (casters_[i].Contains(X_MW_[i] * p_W)) return true;
    }
  }
  return false;
}

}  // namespace ge::collision
