#include "episode_monitor.h"

#include <cmath>

namespace ge::sim::internal {
namespace {

bool Finite(const btRigidBody& b) {
  const btVector3& p = b.getCenterOfMassPosition();
  const btVector3& v = b.getLinearVelocity();
  const btVector3& w = b.getAngularVelocity();
  return std::isfinite(p.x() + p.y() + p.z() + v.x() + v.y() + v.z() + w.x() + w.y() + w.z());
}

}  // namespace

EpisodeMonitor::EpisodeMonitor(const SimParams& p, int approach_steps)
    : p_(p),
      approach_steps_(approach_steps),
      crash_steps_(p.Steps(p.crash_time)),
      deep_limit_(p.Steps(p.penetration_time)) {}

bool EpisodeMonitor::Check(const EpisodeWorld& world, int step) {
  CheckBodies(world, step);
  CheckContacts(world, step);
  return !unstable_ && !hit_fixed_ && !blocked_;
}

void EpisodeMonitor::CheckBodies(const EpisodeWorld& world, int step) {
  for (const btRigidBody* b : world.free_bodies) {
    if (!Finite(*b)) Flag(&unstable_, world.Name(b) + " has a non-finite state", step);
    const btScalar speed = b->getLinearVelocity().length();
    if (speed > p_.max_body_speed) {
      // Flung by a crash of the approaching gripper, or the physics blowing up.
      Flag(InApproach(step) ? &blocked_ : &unstable_,
           world.Name(b) + " moves at " + std::to_string(speed) + " m/s", step);
    }
  }
}

void EpisodeMonitor::CheckContacts(const EpisodeWorld& world, int step) {
  double deepest = 0;
  const btPersistentManifold* deepest_manifold = nullptr;  // named only when reported
  for (int i = 0; i < world.dispatcher.getNumManifolds(); ++i) {
    const btPersistentManifold* m = world.dispatcher.getManifoldByIndexInternal(i);
    const bool gripper0 = world.IsGripper(m->getBody0());
    const bool gripper1 = world.IsGripper(m->getBody1());
    const bool fixed0 = world.IsFixed(m->getBody0());
    const bool fixed1 = world.IsFixed(m->getBody1());
    for (int k = 0; k < m->getNumContacts(); ++k) {
      const double d = m->getContactPoint(k).getDistance();
      if (d < deepest) {
        deepest = d;
        deepest_manifold = m;
      }
      if (d < 0 && ((gripper0 && fixed1) || (gripper1 && fixed0))) {
        Flag(&hit_fixed_,
             world.Name(gripper0 ? m->getBody0() : m->getBody1()) + " touches a fixed obstacle",
             step);
      }
    }
  }
  // A jaw slamming onto an edge as the part slips out can overshoot for a step; a
  // penetration the solver cannot undo within penetration_time is a blow-up.
  deep_steps_ = deepest < -p_.max_penetration ? deep_steps_ + 1 : 0;
  // A crash shows in the contacts a few steps after the base stops: count those steps
  // as the approach's. The scene starts at rest, so neighbours pressed into something
  // are always the gripper's doing, whatever the phase: a jam, too.
  if (deep_steps_ == 1) {
    deep_is_jam_ = InApproach(step) || world.IsNeighbour(deepest_manifold->getBody0()) ||
                   world.IsNeighbour(deepest_manifold->getBody1());
  }
  if (deep_steps_ >= deep_limit_) {
    // A jam is the kinematic gripper driving into a body it cannot push out of the way:
    // an obstacle in its path, not a failure of the physics.
    Flag(deep_is_jam_ ? &blocked_ : &unstable_,
         "penetration of " + std::to_string(-deepest * 1000) + " mm between " +
             world.Name(deepest_manifold->getBody0()) + " and " +
             world.Name(deepest_manifold->getBody1()) + " for " + std::to_string(deep_limit_) +
             " steps",
         step);
  }
}

void EpisodeMonitor::Flag(bool* which, const std::string& what, int step) {
  if (note_.empty()) {
    note_ =
        what + " during the " + phase_ + " at t = " + std::to_string(step * p_.time_step) + " s";
  }
  *which = true;
}

}  // namespace ge::sim::internal
