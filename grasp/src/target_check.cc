#include "ge/grasp/target_check.h"

#include <algorithm>

#include "ge/collision/ray_caster.h"
#include "ge/core/parallel.h"

namespace ge::grasp {

class TargetChecker::Impl {
 public:
  Impl(const ObjectModel& object, const collision::GripperGeometry& geometry, double open_clearance)
      : gripper(geometry), clearance(open_clearance), caster(object.mesh) {
    world.Add(collision::Shape::FromMesh(object.mesh), Eigen::Isometry3d::Identity());
  }

  const collision::GripperGeometry& gripper;
  double clearance;
  collision::CollisionWorld world;
  collision::RayCaster caster;
};

TargetChecker::TargetChecker(const ObjectModel& object, const collision::GripperGeometry& gripper,
                             double clearance)
    : impl_(std::make_unique<Impl>(object, gripper, clearance)) {}

TargetChecker::~TargetChecker() = default;

bool TargetChecker::Collides(const GraspRecord& grasp) const {
  const double opening = TargetOpening(impl_->gripper.design(), grasp.width, impl_->clearance);
  if (impl_->world.Collides(impl_->gripper.Place(grasp.X_OG, opening))) return true;
  // No surface crossing: a part is either fully outside or fully inside the object.
  for (const Eigen::Vector3d& p : impl_->gripper.InteriorPoints(grasp.X_OG, opening)) {
    if (impl_->caster.Contains(p)) return true;
  }
  return false;
}

std::vector<GraspRecord> FindTargets(const std::vector<GraspRecord>& samples,
                                     const TargetChecker& checker, int threads) {
  std::vector<char> free(samples.size());
  ParallelFor(0, static_cast<std::int64_t>(samples.size()), threads,
              [&](std::int64_t i) { free[i] = !checker.Collides(samples[i]); });
  std::vector<GraspRecord> targets;
  for (size_t i = 0; i < samples.size(); ++i) {
    if (free[i]) targets.push_back(samples[i]);
  }
  return targets;
}

}  // namespace ge::grasp
