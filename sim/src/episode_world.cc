#include "episode_world.h"

#include <algorithm>
#include <limits>

#include "ge/core/gripper.h"

namespace ge::sim::internal {
namespace {

constexpr double kGravity = 9.81;  // m/s^2
constexpr double kEnvironmentFriction = 0.5;
constexpr btScalar kGuideErp = 0.8f;
constexpr double kStill = 0.001;                             // m, at a body's farthest point...
constexpr double kStillWindow = 0.25;                        // ...over this long (s)
constexpr int kNever = std::numeric_limits<int>::min() / 2;  // a step long before the first

// How far a body's farthest point, `reach` from its centre, got from X_a to X_b (m), at most.
double Motion(const btTransform& X_a, const btTransform& X_b, double reach) {
  const btScalar turn = (X_a.inverse() * X_b).getRotation().getAngle();
  return (X_b.getOrigin() - X_a.getOrigin()).length() + turn * reach;
}

}  // namespace

// The linkage of a parallel gripper: both jaws open and close by the same amount relative
// to the base, whatever the forces on them. One solver row, between the two jaws, keeps
// their outward speeds equal and pulls their midpoint back onto the TCP. Without it, two
// motors capped at the same force let the part and the jaws drift sideways together.
class JawCoupling : public btTypedConstraint {
 public:
  JawCoupling(btRigidBody* base, btRigidBody* jaw1, btRigidBody* jaw2)
      : btTypedConstraint(D6_CONSTRAINT_TYPE, *jaw1, *jaw2), base_(base) {}

  void getInfo1(btConstraintInfo1* info) override {
    info->m_numConstraintRows = 1;
    info->nub = 0;
  }

  void getInfo2(btConstraintInfo2* info) override {
    // a: jaw 1's outward axis (+y of G). Outward speeds a.(v1 - vb) and -a.(v2 - vb) are
    // equal when a.(v1 + v2) = 2 a.vb; the midpoint's offset a.(x1 + x2 - 2 xb) decays.
    const btTransform& X_WG = base_->getWorldTransform();
    const btVector3 a = X_WG.getBasis().getColumn(1);
    for (int i = 0; i < 3; ++i) {
      info->m_J1linearAxis[i] = a[i];
      info->m_J2linearAxis[i] = a[i];
      info->m_J1angularAxis[i] = 0;
      info->m_J2angularAxis[i] = 0;
    }
    const btVector3 offset =
        m_rbA.getCenterOfMassPosition() + m_rbB.getCenterOfMassPosition() - 2 * X_WG.getOrigin();
    info->m_constraintError[0] =
        2 * a.dot(base_->getLinearVelocity()) - info->fps * info->erp * a.dot(offset);
    info->m_lowerLimit[0] = -SIMD_INFINITY;
    info->m_upperLimit[0] = SIMD_INFINITY;
  }

  void setParam(int, btScalar, int) override {}
  btScalar getParam(int, int) const override { return 0; }

 private:
  btRigidBody* base_;
};

EpisodeWorld::EpisodeWorld(const SimModel::Data& m, const WorkspaceShapes& shapes,
                           const Eigen::Isometry3d& X_WGpre, double opening)
    : touch_distance(m.params.touch_distance) {
  AddScene(m, shapes, m.pile && m.params.sleep);
  AddGripper(m, shapes, X_WGpre, opening);
  free_bodies = {object, jaws[0], jaws[1]};
  free_bodies.insert(free_bodies.end(), neighbours.begin(), neighbours.end());
}

EpisodeWorld::EpisodeWorld(const SimModel::Data& m, const WorkspaceShapes& shapes)
    : touch_distance(m.params.touch_distance) {
  AddScene(m, shapes, false);
  free_bodies = {object};
  free_bodies.insert(free_bodies.end(), neighbours.begin(), neighbours.end());
}

void EpisodeWorld::AddScene(const SimModel::Data& m, const WorkspaceShapes& shapes, bool sleep) {
  const SimParams& p = m.params;
  window_steps_ = p.Steps(kStillWindow);
  // Contacts from the separating-axis test, between every two hulls: clipping along GJK's
  // normal (Bullet's default) gave a part pressed into a cutout's V groove 5-7 mm of depth, a
  // box between flat jaws one or two flickering points per face (it spun about the grasp
  // axis and fell at twice the force that holds it), and a lid on a part one point, on which
  // it tipped into the part. With whole-face patches a 1 kg box with mu 0.4 is held from the
  // Coulomb limit up, as it should be.
  world.getDispatchInfo().m_enableSatConvex = true;
  contact_algorithms.Register(&dispatcher);
  // A body on a plane touches it with a whole face from its first step, not one corner a
  // step: the corner alone tips a resting neighbour by 1e-4 rad as an episode starts.
  config.setPlaneConvexMultipointIterations();
  world.setGravity(btVector3(0, 0, -kGravity));
  btContactSolverInfo& info = world.getSolverInfo();
  info.m_numIterations = p.solver_iterations;
  // With one friction direction an object squeezed between two jaws drops (NOTES-deps).
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;

  for (const WorkspaceShapes::Static& s : shapes.statics()) {
    fixed.push_back(Add(s.shape, s.X_W, 0, btVector3(0, 0, 0), kEnvironmentFriction));
  }
  object = Add(shapes.object(), ToBt(m.X_WO_rest * m.object.X_OP), m.object.mass,
               ToBt(m.object.inertia_P), m.object.friction);
  watches_.push_back({object->getWorldTransform(), m.object.reach, kNever, 0});
  for (size_t i = 0; i < m.neighbours.size(); ++i) {
    const BodySpec& n = m.neighbours[i];
    X_WN0.push_back(m.X_WN[i] * n.X_OP);
    // A sleeper is fixed (no mass) until woken: Bullet's own deactivation wakes a whole
    // island, and the parts of a pile whose boxes overlap are all one island.
    if (sleep) sleepers_.push_back({n.mass, ToBt(n.inertia_P), true});
    neighbours.push_back(Add(shapes.neighbour(i), ToBt(X_WN0.back()), sleep ? 0 : n.mass,
                             sleep ? btVector3(0, 0, 0) : ToBt(n.inertia_P), n.friction));
    watches_.push_back({neighbours.back()->getWorldTransform(), n.reach, kNever, 0});
  }
  if (p.rolling_friction > 0) {
    for (btRigidBody* body : neighbours) body->setRollingFriction(btScalar(p.rolling_friction));
    object->setRollingFriction(btScalar(p.rolling_friction));
  }
}

int StepUntilStill(EpisodeWorld* w, const std::vector<const BodySpec*>& specs, const SimParams& p,
                   double max_time) {
  const int window = p.Steps(kStillWindow);
  const int max_steps = p.Steps(max_time);
  std::vector<btTransform> before;  // the bodies at the window's start
  const auto still = [&] {
    for (std::size_t i = 0; i < specs.size(); ++i) {
      if (Motion(before[i], w->free_bodies[i]->getWorldTransform(), specs[i]->reach) >= kStill) {
        return false;
      }
    }
    return true;
  };
  for (int steps = 0; steps < max_steps; ++steps) {
    if (steps % window == 0) {
      if (!before.empty() && still()) return steps;
      before.clear();
      for (std::size_t i = 0; i < specs.size(); ++i) {
        before.push_back(w->free_bodies[i]->getWorldTransform());
      }
    }
    w->world.stepSimulation(static_cast<btScalar>(p.time_step), 0);
  }
  return -1;
}

EpisodeWorld::~EpisodeWorld() {
  if (coupling) world.removeConstraint(coupling.get());
  for (auto& c : sliders) world.removeConstraint(c.get());
  for (auto& b : bodies) world.removeRigidBody(b.get());
}

btRigidBody* EpisodeWorld::Add(btCollisionShape* shape, const btTransform& X, double mass,
                               const btVector3& inertia, double friction) {
  states.push_back(std::make_unique<btDefaultMotionState>(X));
  btRigidBody::btRigidBodyConstructionInfo info(mass, states.back().get(), shape, inertia);
  info.m_friction = friction;
  bodies.push_back(std::make_unique<btRigidBody>(info));
  btRigidBody* body = bodies.back().get();
  body->setActivationState(DISABLE_DEACTIVATION);
  world.addRigidBody(body);
  return body;
}

void EpisodeWorld::AddGripper(const SimModel::Data& m, const WorkspaceShapes& shapes,
                              const Eigen::Isometry3d& X_WGpre, double opening) {
  const GripperDesign& g = m.gripper;
  base = Add(shapes.base(), ToBt(X_WGpre), 0, btVector3(0, 0, 0), g.friction);
  base->setCollisionFlags(base->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  // Bullet files a body of no mass with the static ones, which it never pairs with each
  // other: the base then passed through the table and the map unseen. As a kinematic body it
  // meets everything, so a base that hits a fixed obstacle is flagged as the jaws are.
  world.removeRigidBody(base);
  world.addRigidBody(base, btBroadphaseProxy::KinematicFilter, btBroadphaseProxy::AllFilter);
  // The guides hold a jaw's orientation exactly: a zero inertia tells Bullet the jaws cannot
  // turn by themselves (the soft angular rows of the slider let contact torques twist light
  // jaws and loosen the grip); they turn only with the base, on a turning approach.
  const btVector3 jaw_inertia(0, 0, 0);
  for (int j = 0; j < 2; ++j) {
    const Eigen::Isometry3d X_GJ = j == 0 ? X_GJ1(g, opening) : X_GJ2(g, opening);
    jaws[j] = Add(shapes.jaw(), ToBt(X_WGpre * X_GJ * m.X_JC), m.params.jaw_mass, jaw_inertia,
                  g.friction);
    // Slider frames: the slider axis is x of each frame. In the base, x points out of the
    // jaw's side (+y of G for jaw 1, -y for jaw 2) from the TCP's plane; the slider
    // position is then the jaw's half opening.
    Eigen::Isometry3d frame_G = Eigen::Isometry3d::Identity();
    const double side = j == 0 ? 1.0 : -1.0;
    frame_G.linear() << 0, -side, 0, side, 0, 0, 0, 0, 1;
    frame_G.translation() = Eigen::Vector3d(0, 0, g.tcp_offset);
    const Eigen::Isometry3d X_CG = (X_GJ * m.X_JC).inverse();
    Eigen::Isometry3d frame_C = X_CG * frame_G;
    frame_C.translation() = X_CG * Eigen::Vector3d(0, side * opening / 2, g.tcp_offset);
    auto slider =
        std::make_unique<btSliderConstraint>(*base, *jaws[j], ToBt(frame_G), ToBt(frame_C), true);
    slider->setLowerLinLimit(0);
    slider->setUpperLinLimit(g.max_opening / 2);
    slider->setLowerAngLimit(0);
    slider->setUpperAngLimit(0);
    // Stiff guides: with the default error reduction the jaws tilt under the squeeze and
    // touch with one edge only.
    for (int axis : {1, 2, 4, 5}) slider->setParam(BT_CONSTRAINT_STOP_ERP, kGuideErp, axis);
    slider->setPoweredLinMotor(true);
    slider->setMaxLinMotorForce(g.max_force);
    world.addConstraint(slider.get(), /*disableCollisionsBetweenLinkedBodies=*/true);
    sliders.push_back(std::move(slider));
  }
  coupling = std::make_unique<JawCoupling>(base, jaws[0], jaws[1]);
  world.addConstraint(coupling.get(), /*disableCollisionsBetweenLinkedBodies=*/false);
}

void EpisodeWorld::Step(const Eigen::Isometry3d& X_WG, double jaw_speed, double dt) {
  sliders[0]->setTargetLinMotorVelocity(jaw_speed);
  sliders[1]->setTargetLinMotorVelocity(jaw_speed);
  base->getMotionState()->setWorldTransform(ToBt(X_WG));
  world.stepSimulation(dt, 0);
  ++step_;
  if (!sleepers_.empty()) WakeAndSleep();
}

int EpisodeWorld::Sleeping() const {
  return static_cast<int>(
      std::count_if(sleepers_.begin(), sleepers_.end(), [](const Sleeper& s) { return s.asleep; }));
}

// A sleeper wakes before anything moving can touch it, once their boxes overlap: Bullet finds
// a contact only a step after the bodies meet, which at the approach's speed is 4 mm deep
// against a body fixed for that step; and a jaw turns only with the base (no inertia), so a
// contact between a jaw and a fixed body with rolling friction has a row that nothing can
// move, which Bullet divides by zero. The part and the neighbours stir while they move by
// kStill per kStillWindow: less is a part of a pile at rest, which rocks in place for as long
// as it is simulated. A woken part that is still again goes back to sleep: a pile jostled as
// the jaws close then rests through the squeeze, as Bullet's own deactivation would have it.
void EpisodeWorld::WakeAndSleep() {
  std::vector<const btRigidBody*> stirring{base, jaws[0], jaws[1]};
  for (std::size_t i = 0; i < watches_.size(); ++i) {
    const btRigidBody* body = i == 0 ? object : neighbours[i - 1];
    if (i > 0 && sleepers_[i - 1].asleep) continue;
    Watch& w = watches_[i];
    if (Motion(w.anchor, body->getWorldTransform(), w.reach) >= kStill) {
      w.anchor = body->getWorldTransform();
      w.moved_at = step_;
    }
    if (step_ - w.moved_at < window_steps_) stirring.push_back(body);
  }
  const auto touched = [&](int n) {
    btVector3 lo, hi;
    neighbours[n]->getAabb(lo, hi);
    return std::any_of(stirring.begin(), stirring.end(), [&](const btRigidBody* body) {
      btVector3 body_lo, body_hi;
      body->getAabb(body_lo, body_hi);
      return TestAabbAgainstAabb2(lo, hi, body_lo, body_hi);
    });
  };
  std::vector<std::pair<int, bool>> changes;  // neighbour, asleep after
  for (int n = 0; n < static_cast<int>(neighbours.size()); ++n) {
    const Watch& w = watches_[n + 1];
    if (sleepers_[n].asleep) {
      if (touched(n)) changes.emplace_back(n, false);
    } else if (step_ - std::max(w.moved_at, w.woke_at) >= window_steps_ && !touched(n)) {
      changes.emplace_back(n, true);
    }
  }
  for (const auto& [n, asleep] : changes) SetAsleep(n, asleep);
}

void EpisodeWorld::SetAsleep(int n, bool asleep) {
  btRigidBody* body = neighbours[n];
  world.removeRigidBody(body);
  if (asleep) {
    body->setMassProps(0, btVector3(0, 0, 0));
    body->setLinearVelocity(btVector3(0, 0, 0));
    body->setAngularVelocity(btVector3(0, 0, 0));
  } else {
    body->setMassProps(btScalar(sleepers_[n].mass), sleepers_[n].inertia);
    watches_[n + 1].woke_at = step_;
  }
  body->updateInertiaTensor();
  world.addRigidBody(body);
  sleepers_[n].asleep = asleep;
}

// The closing travel of the coupled jaws: each slider's position is its jaw's half opening.
double EpisodeWorld::JawTravel() const {
  auto half_opening = [](const btSliderConstraint& slider) -> double {
    return slider.getLinearPos();
  };
  return half_opening(*sliders[0]) + half_opening(*sliders[1]);
}

Eigen::Isometry3d EpisodeWorld::X_WP() const { return FromBt(object->getWorldTransform()); }

bool EpisodeWorld::Touches(const btCollisionObject* a, const btCollisionObject* b) const {
  bool any = false;
  ForEachTouch(a, b, [&](const btManifoldPoint&, bool) { any = true; });
  return any;
}

bool EpisodeWorld::IsGripper(const btCollisionObject* o) const {
  return o == base || o == jaws[0] || o == jaws[1];
}

bool EpisodeWorld::IsFixed(const btCollisionObject* o) const {
  return std::count(fixed.begin(), fixed.end(), o) > 0;
}

bool EpisodeWorld::IsNeighbour(const btCollisionObject* o) const {
  return std::find(neighbours.begin(), neighbours.end(), o) != neighbours.end();
}

std::string EpisodeWorld::Name(const btCollisionObject* o) const {
  if (o == object) return "the part";
  if (o == base) return "the base";
  if (o == jaws[0]) return "jaw 1";
  if (o == jaws[1]) return "jaw 2";
  for (size_t i = 0; i < neighbours.size(); ++i) {
    if (o == neighbours[i]) return "neighbour " + std::to_string(i + 1);
  }
  return "a fixed obstacle";
}

}  // namespace ge::sim::internal
