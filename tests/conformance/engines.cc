#include "engines.h"

#include <algorithm>

#include "episode_world.h"
#include "model_data.h"

namespace ge::conformance {

Engines::Engines(const TaskSpec& task, const GripperDesign& gripper, const std::string& cache_dir)
    : task_(task),
      geometry_(gripper),
      checker_(task_, geometry_),
      planner_(task_, gripper, task_.planning),
      model_(task_, gripper, cache_dir),
      shapes_(model_.data()) {}

bool Engines::TargetCheckCollides(const GraspRecord& grasp) const {
  return checker_.Collides(grasp);
}

bool Engines::PlannerRejects(const GraspRecord& grasp) const {
  return !planner_.PoseIsValid(grasp, task_.X_WO * grasp.X_OG);
}

double Engines::BulletDepth(const GraspRecord& grasp, const Eigen::Isometry3d& X_WG) const {
  const sim::SimModel::Data& m = model_.data();
  // The episode's own world, opened as the episode opens it.
  sim::internal::EpisodeWorld w(m, shapes_, X_WG,
                                TargetOpening(m.gripper, grasp.width, m.clearance));
  w.world.performDiscreteCollisionDetection();
  double depth = 0;
  for (int i = 0; i < w.dispatcher.getNumManifolds(); ++i) {
    const btPersistentManifold* pair = w.dispatcher.getManifoldByIndexInternal(i);
    if (w.IsGripper(pair->getBody0()) == w.IsGripper(pair->getBody1())) continue;
    for (int k = 0; k < pair->getNumContacts(); ++k) {
      depth = std::max(depth, -static_cast<double>(pair->getContactPoint(k).getDistance()));
    }
  }
  return depth;
}

}  // namespace ge::conformance
