#include "episode_phases.h"

#include <algorithm>
#include <cmath>

#include "ge/core/error.h"
#include "ge/core/geometry.h"
#include "ge/core/gripper.h"

namespace ge::sim::internal {
namespace {

constexpr double kRestMotion = 1e-4;            // m
constexpr double kRestTurn = 0.1 * M_PI / 180;  // rad

// One pose per time step along `path`: `step` metres per step, a turn counted as the arc
// that a point `reach` from the TCP sweeps. Starts with path.front(), ends with path.back().
std::vector<Eigen::Isometry3d> ApproachPoses(const std::vector<Eigen::Isometry3d>& path,
                                             double step, double reach) {
  GE_DEMAND(!path.empty() && step > 0);
  std::vector<Eigen::Isometry3d> poses{path.front()};
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Eigen::Isometry3d& a = path[k - 1];
    const Eigen::Isometry3d& b = path[k];
    const double length = std::max((b.translation() - a.translation()).norm(),
                                   RotationAngle(a.linear().transpose() * b.linear()) * reach);
    const int n = std::max(1, static_cast<int>(std::ceil(length / step)));
    for (int i = 1; i <= n; ++i) poses.push_back(i == n ? b : Interpolate(a, b, 1.0 * i / n));
  }
  return poses;
}

// The given approach path, or straight along the approach axis from approach_distance.
std::vector<Eigen::Isometry3d> ApproachPoses(const SimModel::Data& m, const Eigen::Isometry3d& X_WG,
                                             const std::vector<Eigen::Isometry3d>& approach) {
  const SimParams& p = m.params;
  const GripperDesign& g = m.gripper;
  const Eigen::Vector3d z_W = X_WG.linear().col(2);
  return ApproachPoses(
      approach.empty()
          ? std::vector<Eigen::Isometry3d>{Eigen::Translation3d(-p.approach_distance * z_W) * X_WG,
                                           X_WG}
          : approach,
      p.approach_speed * p.time_step, g.JawLength() + g.tcp_offset);
}

// The up to 4 points of a patch that span it most: the farthest pair, the point farthest
// from their line, then the one farthest from all three. Fewer, spread points keep the
// wrench hull small without losing the patch's resistance to torque.
std::vector<Contact> Spread(std::vector<Contact> points) {
  if (points.size() <= 4) return points;
  std::vector<Contact> out;
  auto take_farthest = [&](auto&& distance) {
    size_t best = 0;
    for (size_t i = 1; i < points.size(); ++i) {
      if (distance(points[i]) > distance(points[best])) best = i;
    }
    out.push_back(points[best]);
    points.erase(points.begin() + static_cast<long>(best));
  };
  const Eigen::Vector3d c = points[0].p;
  take_farthest([&](const Contact& q) { return (q.p - c).norm(); });
  take_farthest([&](const Contact& q) { return (q.p - out[0].p).norm(); });
  const Eigen::Vector3d axis = (out[1].p - out[0].p).normalized();
  take_farthest([&](const Contact& q) {
    const Eigen::Vector3d r = q.p - out[0].p;
    return (r - r.dot(axis) * axis).norm();
  });
  take_farthest([&](const Contact& q) {
    return std::min({(q.p - out[0].p).norm(), (q.p - out[1].p).norm(), (q.p - out[2].p).norm()});
  });
  return out;
}

// The jaw-part contacts, in the object frame O, added to the patches: a manifold keeps at
// most four points and cycles them, so one step shows only part of a patch.
void GatherPatches(Episode* e) {
  const Eigen::Isometry3d X_OW = (e->world.X_WP() * e->m.object.X_OP.inverse()).inverse();
  for (int j = 0; j < 2; ++j) {
    e->world.ForEachTouch(
        e->world.object, e->world.jaws[j], [&](const btManifoldPoint& c, bool object_first) {
          // normalWorldOnB points from B to A: into the object when the object is A.
          const Eigen::Vector3d n_W =
              object_first ? FromBt(c.m_normalWorldOnB) : -FromBt(c.m_normalWorldOnB);
          const Eigen::Vector3d p_W =
              FromBt(object_first ? c.getPositionWorldOnA() : c.getPositionWorldOnB());
          e->patches[j].push_back(
              {X_OW * p_W, (X_OW.linear() * n_W).normalized(), c.m_combinedFriction});
        });
  }
}

// The height (m) after t seconds of a lift to `height` that speeds up at `a` to `v`, goes on
// at v, and slows at `a` to a stop; a short lift never reaches v. Returns `height` after.
double LiftHeight(double t, double height, double v, double a) {
  if (height <= 0) return 0;
  v = std::min(v, std::sqrt(height * a));  // a short lift peaks halfway
  const double ramp = v / a;
  const double total = height / v + ramp;
  if (t >= total) return height;
  if (t < ramp) return a * t * t / 2;
  if (t > total - ramp) return height - a * (total - t) * (total - t) / 2;
  return v * (t - ramp / 2);
}

bool BothJawsTouch(const EpisodeWorld& w) {
  return w.Touches(w.jaws[0], w.object) && w.Touches(w.jaws[1], w.object);
}

}  // namespace

Episode::Episode(const SimModel::Data& model, const WorkspaceShapes& shapes,
                 const GraspRecord& grasp, const std::vector<Eigen::Isometry3d>& approach)
    : m(model),
      p(model.params),
      grasp_id(grasp.id),
      X_WG(model.X_WO * grasp.X_OG),
      approach_poses(ApproachPoses(model, X_WG, approach)),
      world(model, shapes, approach_poses.front(),
            TargetOpening(model.gripper, grasp.width, model.clearance)),
      monitor(model.params, static_cast<int>(approach_poses.size()) - 1),
      max_steps(static_cast<int>(std::ceil(p.max_time / p.time_step))) {}

bool Episode::Step(const Eigen::Isometry3d& X_WG_cmd, double jaw_speed) {
  X_WGt = X_WG_cmd;
  world.Step(X_WG_cmd, jaw_speed, p.time_step);
  ++steps;
  if (trajectory && steps % p.Steps(kTrajectoryInterval) == 0) Record();
  return monitor.Check(world, steps);
}

void Episode::Record() {
  const double t = steps * p.time_step;
  if (!trajectory->times.empty() && trajectory->times.back() == t) return;
  if (trajectory->bodies.empty()) {
    trajectory->bodies = {"part", "gripper", "jaw 1", "jaw 2"};
    for (std::size_t i = 0; i < world.neighbours.size(); ++i) {
      trajectory->bodies.push_back("neighbour " + std::to_string(i + 1));
    }
  }
  // The bodies sit at their principal frames (the jaws' at their com): back to the frames
  // the viewer's meshes are in.
  std::vector<Eigen::Isometry3d> poses = {
      FromBt(world.object->getWorldTransform()) * m.object.X_OP.inverse(),
      FromBt(world.base->getWorldTransform()),
      FromBt(world.jaws[0]->getWorldTransform()) * m.X_JC.inverse(),
      FromBt(world.jaws[1]->getWorldTransform()) * m.X_JC.inverse()};
  for (std::size_t i = 0; i < world.neighbours.size(); ++i) {
    poses.push_back(FromBt(world.neighbours[i]->getWorldTransform()) *
                    m.neighbours[i].X_OP.inverse());
  }
  trajectory->times.push_back(t);
  trajectory->frames.push_back(std::move(poses));
}

bool Episode::StepInTime(const Eigen::Isometry3d& X_WG_cmd, double jaw_speed) {
  if (!Step(X_WG_cmd, jaw_speed)) return false;
  // Out of time: the part never came to rest in the jaws.
  figures.out_of_time = steps >= max_steps;
  return !figures.out_of_time;
}

bool Approach(Episode* e) {
  const double dt = e->p.time_step;
  const std::vector<Eigen::Isometry3d>& poses = e->approach_poses;
  for (size_t i = 1; i < poses.size(); ++i) {
    // The jaws cannot turn by themselves (no rotational freedom): on a turning path they
    // turn with the base, at its angular velocity.
    const Eigen::AngleAxisd turn(poses[i].linear() * poses[i - 1].linear().transpose());
    for (btRigidBody* jaw : e->world.jaws) {
      jaw->setAngularVelocity(ToBt(turn.angle() / dt * turn.axis()));
    }
    if (!e->Step(poses[i], 0.0)) return false;
  }
  for (btRigidBody* jaw : e->world.jaws) jaw->setAngularVelocity(btVector3(0, 0, 0));
  return true;
}

bool Close(Episode* e) {
  e->monitor.set_phase("closing");
  const SimParams& p = e->p;
  const int close_steps = static_cast<int>(std::ceil(p.close_timeout / p.time_step));
  const int rest_steps = p.Steps(p.rest_time);
  int still = 0;
  double last_travel = e->world.JawTravel();
  for (int i = 0; i < close_steps && still <= rest_steps; ++i) {
    if (!e->Step(e->X_WG, -e->m.gripper.max_speed)) return false;
    const double travel = e->world.JawTravel();
    const double rate = std::abs(travel - last_travel) / p.time_step;
    last_travel = travel;
    // Not stalled before the jaws have had the time to get going.
    still = (i > rest_steps && rate < p.rest_speed) ? still + 1 : 0;
  }
  e->figures.missed = !BothJawsTouch(e->world);
  return !e->figures.missed;
}

bool Squeeze(Episode* e) {
  e->monitor.set_phase("squeeze");
  const SimParams& p = e->p;
  const int rest_steps = p.Steps(p.rest_time);
  int still = 0;
  int settle_steps = static_cast<int>(std::ceil(p.settle_time / p.time_step));
  while (settle_steps > 0) {
    if (!e->StepInTime(e->X_WG, -e->m.gripper.max_speed)) return false;
    if (still > rest_steps) {
      --settle_steps;
    } else {
      still = e->world.object->getLinearVelocity().length() < p.rest_speed ? still + 1 : 0;
    }
  }
  return true;
}

bool Lift(Episode* e) {
  e->monitor.set_phase("lift");
  const SimParams& p = e->p;
  e->X_GP_lift = e->X_WG.inverse() * e->world.X_WP();
  for (int i = 1;; ++i) {
    const double z = LiftHeight(i * p.time_step, p.lift_height, p.lift_speed, p.lift_acceleration);
    const Eigen::Isometry3d X_WGt = Eigen::Translation3d(Eigen::Vector3d(0, 0, z)) * e->X_WG;
    if (!e->StepInTime(X_WGt, -e->m.gripper.max_speed)) return false;
    if (z == p.lift_height) return true;
  }
}

bool Hold(Episode* e) {
  e->monitor.set_phase("hold");
  const SimParams& p = e->p;
  const Eigen::Isometry3d X_WGlift = e->X_WGt;
  const int hold_steps = static_cast<int>(std::ceil(p.hold_time / p.time_step));
  const int patch_steps = p.Steps(p.patch_time);
  for (int i = 1; i <= hold_steps; ++i) {
    Eigen::Isometry3d X_WGt = X_WGlift;
    if (p.shake) {
      // Along world x about the lifted pose: a pick-and-place transfer's jolts.
      const double t = i * p.time_step;
      const double x = p.shake_amplitude * std::sin(2 * M_PI * p.shake_frequency * t);
      X_WGt = Eigen::Translation3d(Eigen::Vector3d(x, 0, 0)) * X_WGlift;
    }
    if (!e->StepInTime(X_WGt, -e->m.gripper.max_speed)) return false;
    if (i > hold_steps - patch_steps) GatherPatches(e);
  }
  return true;
}

void Measure(Episode* e) {
  const EpisodeWorld& w = e->world;
  const Thresholds& thresholds = e->m.thresholds;
  const Eigen::Isometry3d X_GP_end = e->X_WGt.inverse() * w.X_WP();
  e->figures.slip = (X_GP_end.translation() - e->X_GP_lift.translation()).norm();
  for (size_t i = 0; i < w.neighbours.size(); ++i) {
    const Eigen::Isometry3d X_end = FromBt(w.neighbours[i]->getWorldTransform());
    const double moved = (X_end.translation() - w.X_WN0[i].translation()).norm();
    const double turned = RotationAngle(w.X_WN0[i].linear().transpose() * X_end.linear());
    // Below 0.1 mm and 0.1 deg a neighbour is at rest: a resting body's contacts, made afresh
    // in each episode's world, let it creep some 10 um, which is nothing the gripper did.
    if (moved < kRestMotion && turned < kRestTurn) continue;
    e->figures.interference +=
        thresholds.translation_weight * moved + thresholds.rotation_weight * turned;
  }
  e->figures.held = BothJawsTouch(w);
  for (int j = 0; j < 2; ++j) {
    for (const Contact& c : Spread(e->patches[j])) e->contacts.push_back(c);
  }
}

EpisodeOutcome Finish(Episode* e) {
  EpisodeOutcome out;
  out.figures = e->figures;
  out.figures.unstable = e->monitor.unstable();
  out.figures.hit_fixed = e->monitor.hit_fixed();
  out.figures.blocked = e->monitor.blocked();
  const EpisodeVerdict verdict = Verdict(out.figures, e->m.thresholds, e->p.slip_limit);
  EpisodeRecord& rec = out.record;
  rec.grasp_id = e->grasp_id;
  rec.outcome = verdict.outcome;
  rec.reason = verdict.reason;
  rec.interference = out.figures.interference;
  rec.slip = out.figures.slip;
  out.contacts = std::move(e->contacts);
  out.X_WO_end = e->world.X_WP() * e->m.object.X_OP.inverse();
  rec.X_GO_end = PoseRecord::Of(e->X_WGt.inverse() * out.X_WO_end);
  out.note = e->monitor.note();
  if (e->trajectory) e->Record();
  out.simulated_time = e->steps * e->p.time_step;
  out.steps = e->steps;
  return out;
}

}  // namespace ge::sim::internal
