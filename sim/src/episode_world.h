#pragma once

#include <btBulletDynamicsCommon.h>

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "bullet_shapes.h"
#include "hull_contact.h"
#include "model_data.h"

namespace ge::sim::internal {

class JawCoupling;

// One episode's Bullet world (MuJoCo's mjData): the static environment, the part, its
// neighbours and the gripper (a kinematic base in frame G, two jaws on sliders along its y
// axis, coupled). Built afresh for every episode from the workspace's shapes.
struct EpisodeWorld {
  // The gripper starts open by `opening` (m) at X_WGpre.
  EpisodeWorld(const SimModel::Data& m, const WorkspaceShapes& shapes,
               const Eigen::Isometry3d& X_WGpre, double opening);
  // The scene without the gripper: for the part and its neighbours to settle in.
  EpisodeWorld(const SimModel::Data& m, const WorkspaceShapes& shapes);
  ~EpisodeWorld();
  EpisodeWorld(const EpisodeWorld&) = delete;
  EpisodeWorld& operator=(const EpisodeWorld&) = delete;

  // One time step of `dt` (s): the base at X_WG, both jaw motors at `jaw_speed` (m/s,
  // outwards); the coupling keeps the jaws together.
  void Step(const Eigen::Isometry3d& X_WG, double jaw_speed, double dt);
  // The sum of the jaws' half openings (m).
  double JawTravel() const;
  // The part's principal frame P in the world.
  Eigen::Isometry3d X_WP() const;

  // Calls visit(point, a_is_body0) for every point closer than touch_distance between a, b.
  template <typename Visit>
  void ForEachTouch(const btCollisionObject* a, const btCollisionObject* b, Visit&& visit) const;
  bool Touches(const btCollisionObject* a, const btCollisionObject* b) const;
  bool IsGripper(const btCollisionObject* o) const;
  bool IsFixed(const btCollisionObject* o) const;
  bool IsNeighbour(const btCollisionObject* o) const;
  // "the part", "jaw 1", "neighbour 2", "a fixed obstacle", ... for the note.
  std::string Name(const btCollisionObject* o) const;
  // The neighbours still asleep (SimParams::sleep).
  int Sleeping() const;

  btDefaultCollisionConfiguration config;
  ContactAlgorithms contact_algorithms{&config};
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btDefaultMotionState>> states;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btSliderConstraint>> sliders;
  std::unique_ptr<JawCoupling> coupling;
  std::vector<const btCollisionObject*> fixed;  // static environment
  btRigidBody* object{nullptr};
  std::vector<btRigidBody*> neighbours;
  std::vector<Eigen::Isometry3d> X_WN0;  // the neighbours' principal frames at the start
  btRigidBody* base{nullptr};
  btRigidBody* jaws[2]{nullptr, nullptr};
  // The part, the jaws (with the gripper only), then the neighbours, in that order.
  std::vector<const btRigidBody*> free_bodies;
  double touch_distance{0};  // m

 private:
  // A neighbour of a pile that sleeps: a fixed body until woken, then its own.
  struct Sleeper {
    double mass;
    btVector3 inertia;
    bool asleep;
  };
  // What the part and each neighbour did lately: a body stirs while it has moved by kStill
  // (from `anchor`, reset at each such move) within the last kStillWindow.
  struct Watch {
    btTransform anchor;
    double reach;
    int moved_at;  // the step of its last move, or kNever
    int woke_at;   // the step it last woke (0 for the part)
  };

  btRigidBody* Add(btCollisionShape* shape, const btTransform& X, double mass,
                   const btVector3& inertia, double friction);
  // The environment, the part and the neighbours at their rest poses; the neighbours
  // asleep if `sleep`.
  void AddScene(const SimModel::Data& m, const WorkspaceShapes& shapes, bool sleep);
  // Wakes each sleeping neighbour that the gripper or a stirring body may touch, and puts
  // back to sleep each woken one that has been still for kStillWindow and that none may touch.
  void WakeAndSleep();
  // Gives neighbour n its mass again (awake) or none (asleep).
  void SetAsleep(int n, bool asleep);
  void AddGripper(const SimModel::Data& m, const WorkspaceShapes& shapes,
                  const Eigen::Isometry3d& X_WGpre, double opening);

  std::vector<Sleeper> sleepers_;  // one per neighbour when the pile sleeps, else none
  std::vector<Watch> watches_;     // the part's, then each neighbour's
  int window_steps_{0};            // kStillWindow in steps
  int step_{0};                    // steps taken
};

// Steps `w` until none of its first specs.size() free bodies (the part, then the neighbours,
// in a world without the gripper) has moved by more than 1 mm at any point over the last
// 0.25 s, for at most max_time (s). Returns the steps, or -1 if they still move then. A
// speed test never passes in a pile: two caps lying against each other rock in place at up
// to 0.3 rad/s in Bullet, for as long as they are simulated, and go nowhere; a Dolt part on
// a pile creeps by 0.9 mm per 0.25 s at its farthest point for seconds on end.
int StepUntilStill(EpisodeWorld* w, const std::vector<const BodySpec*>& specs, const SimParams& p,
                   double max_time);

template <typename Visit>
void EpisodeWorld::ForEachTouch(const btCollisionObject* a, const btCollisionObject* b,
                                Visit&& visit) const {
  for (int i = 0; i < dispatcher.getNumManifolds(); ++i) {
    const btPersistentManifold* m = dispatcher.getManifoldByIndexInternal(i);
    const bool a_first = m->getBody0() == a && m->getBody1() == b;
    if (!a_first && !(m->getBody0() == b && m->getBody1() == a)) continue;
    for (int k = 0; k < m->getNumContacts(); ++k) {
      const btManifoldPoint& c = m->getContactPoint(k);
      if (c.getDistance() < touch_distance) visit(c, a_first);
    }
  }
}

}  // namespace ge::sim::internal
