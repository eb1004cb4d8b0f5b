#include "ge/grasp/target_check.h"

#include "ge/collision/solid_world.h"

namespace ge::grasp {

class TargetChecker::Impl {
 public:
  Impl(const ObjectModel& object, const Eigen::Isometry3d& X_WO_part,
       const Environment& environment, const collision::GripperGeometry& geometry,
       double open_clearance)
      : gripper(geometry), clearance(open_clearance), X_WO(X_WO_part) {
    solids.AddMesh(object.mesh, X_WO);
    solids.AddEnvironment(environment);
  }

  const collision::GripperGeometry& gripper;
  double clearance;
  Eigen::Isometry3d X_WO;
  collision::SolidWorld solids;
};

TargetChecker::TargetChecker(const ObjectModel& object, const Eigen::Isometry3d& X_WO,
                             const Environment& environment,
                             const collision::GripperGeometry& gripper, double clearance)
    : impl_(std::make_unique<Impl>(object, X_WO, environment, gripper, clearance)) {}

TargetChecker::TargetChecker(const TaskSpec& task, const collision::GripperGeometry& gripper)
    : TargetChecker(task.object, task.X_WO, task.environment, gripper, task.sampling.clearance) {}

TargetChecker::~TargetChecker() = default;

bool TargetChecker::Collides(const GraspRecord& grasp) const {
  const double opening = TargetOpening(impl_->gripper.design(), grasp.width, impl_->clearance);
  const Eigen::Isometry3d X_WG = impl_->X_WO * grasp.X_OG;
  return impl_->solids.Collides(impl_->gripper.Place(X_WG, opening)) ||
         impl_->solids.Encloses(impl_->gripper.InteriorPoints(X_WG, opening));
}

}  // namespace ge::grasp
