#include "ge/planning/approach_planner.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <mutex>
#include <optional>

#include "ge/collision/gripper_geometry.h"
#include "ge/collision/solid_world.h"
#include "ge/core/error.h"
#include "ge/core/geometry.h"
#include "ge/core/random.h"

namespace ge::planning {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

using Clock = std::chrono::steady_clock;
using Pose = Eigen::Isometry3d;
using PoseCheck = std::function<bool(const Pose&)>;
using MotionCheck = std::function<bool(const Pose&, const Pose&)>;

// Fixed effort of the simplifier: a time limit would make the path depend on the load.
constexpr unsigned kReduceSteps = 50;
constexpr unsigned kShortcutSteps = 100;
// Rings of alternative start directions in the cone, ring k holding 6k directions.
constexpr int kStartRings = 4;

// SplitMix64 of a value (it advances a copy).
std::uint64_t Mixed(std::uint64_t x) { return SplitMix64(&x); }

std::uint_fast32_t SubSeed(std::uint64_t stream, std::uint64_t index) {
  return static_cast<std::uint_fast32_t>(Mixed(stream + index) >> 32);
}

// Steps so that no point within `reach` of the TCP moves more than `resolution` per step:
// it moves at most |dp| + reach * angle along the segment.
int SegmentSteps(const Pose& a, const Pose& b, double reach, double resolution) {
  const double travel = (b.translation() - a.translation()).norm() +
                        reach * RotationAngle(a.linear().transpose() * b.linear());
  return std::max(1, static_cast<int>(std::ceil(travel / resolution)));
}

// Checks the poses after `a` up to and including `b`.
bool SegmentIsValid(const Pose& a, const Pose& b, double reach, double resolution,
                    const PoseCheck& valid) {
  const int n = SegmentSteps(a, b, reach, resolution);
  for (int i = 1; i <= n; ++i) {
    if (!valid(i == n ? b : Interpolate(a, b, static_cast<double>(i) / n))) return false;
  }
  return true;
}

Pose ToPose(const ob::State* state) {
  const auto* s = state->as<ob::SE3StateSpace::StateType>();
  const ob::SO3StateSpace::StateType& r = s->rotation();
  Pose X = Pose::Identity();
  X.linear() = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(s->getX(), s->getY(), s->getZ());
  return X;
}

void FromPose(const Pose& X, ob::State* state) {
  auto* s = state->as<ob::SE3StateSpace::StateType>();
  Eigen::Quaterniond q(X.linear());
  // A bin's parts lie where Bullet's floats left them: orthonormal to 1e-7, where OMPL wants
  // a unit quaternion to 1e-9 and rejects the start. Other rotations pass unchanged.
  if (std::abs(q.norm() - 1) >= 1e-9) q.normalize();
  s->setXYZ(X.translation().x(), X.translation().y(), X.translation().z());
  s->rotation().x = q.x();
  s->rotation().y = q.y();
  s->rotation().z = q.z();
  s->rotation().w = q.w();
}

// Orthonormal frame whose third column is the unit `axis`.
Eigen::Matrix3d FrameAbout(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d e1 = axis.unitOrthogonal();
  Eigen::Matrix3d F;
  F << e1, axis.cross(e1), axis;
  return F;
}

// Unit vector at `polar` from the frame's third axis, at `azimuth` about it.
Eigen::Vector3d ConeDirection(const Eigen::Matrix3d& F, double polar, double azimuth) {
  return F * Eigen::Vector3d(std::sin(polar) * std::cos(azimuth),
                             std::sin(polar) * std::sin(azimuth), std::cos(polar));
}

// Samples only rotations whose +z lies in the cone: the others are invalid anyway. Its own
// RNG, seeded per planning call, keeps the samples independent of other threads.
class ConeSampler : public ob::StateSampler {
 public:
  ConeSampler(const ob::StateSpace* space, const Eigen::Vector3d& axis, double cone_angle,
              std::uint_fast32_t seed)
      : ob::StateSampler(space), F_(FrameAbout(axis)), cos_cone_(std::cos(cone_angle)) {
    rng_.setLocalSeed(seed);
  }

  void sampleUniform(ob::State* state) override {
    const ob::RealVectorBounds& b = space_->as<ob::SE3StateSpace>()->getBounds();
    const Eigen::Vector3d p(rng_.uniformReal(b.low[0], b.high[0]),
                            rng_.uniformReal(b.low[1], b.high[1]),
                            rng_.uniformReal(b.low[2], b.high[2]));
    // Uniform on the spherical cap: cos(polar) uniform in [cos(cone), 1].
    const double polar = std::acos(rng_.uniformReal(cos_cone_, 1.0));
    const double azimuth = rng_.uniformReal(0, 2 * M_PI);
    const Eigen::Vector3d tilt_axis(-std::sin(azimuth), std::cos(azimuth), 0);
    Pose X = Pose::Identity();
    X.linear() = F_ * Eigen::AngleAxisd(polar, tilt_axis).toRotationMatrix() *
                 Eigen::AngleAxisd(rng_.uniformReal(0, 2 * M_PI), Eigen::Vector3d::UnitZ());
    X.translation() = p;
    FromPose(X, state);
  }

  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    Perturb(state, near, [&] { return rng_.uniformReal(-distance, distance); });
  }

  void sampleGaussian(ob::State* state, const ob::State* mean, double std_dev) override {
    Perturb(state, mean, [&] { return rng_.gaussian(0, std_dev); });
  }

 private:
  // Moves each coordinate and rotates about each axis by draw() (m, rad).
  void Perturb(ob::State* state, const ob::State* centre, const std::function<double()>& draw) {
    Pose X = ToPose(centre);
    const Eigen::Vector3d dp(draw(), draw(), draw());
    const Eigen::Vector3d dr(draw(), draw(), draw());
    X.translation() += dp;
    if (dr.norm() > 0) X.linear() = Eigen::AngleAxisd(dr.norm(), dr.normalized()) * X.linear();
    FromPose(X, state);
    space_->enforceBounds(state);
  }

  Eigen::Matrix3d F_;
  double cos_cone_;
};

class PoseValidityChecker : public ob::StateValidityChecker {
 public:
  PoseValidityChecker(const ob::SpaceInformationPtr& si, PoseCheck valid)
      : ob::StateValidityChecker(si), valid_(std::move(valid)) {}
  bool isValid(const ob::State* state) const override { return valid_(ToPose(state)); }

 private:
  PoseCheck valid_;
};

// Replaces OMPL's discrete motion check, whose resolution is a fraction of the space's
// extent applied per subspace, by steps in metres of gripper motion.
class GripperMotionValidator : public ob::MotionValidator {
 public:
  GripperMotionValidator(const ob::SpaceInformationPtr& si, PoseCheck valid, double reach,
                         double resolution)
      : ob::MotionValidator(si),
        pose_valid_(std::move(valid)),
        reach_(reach),
        resolution_(resolution) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = SegmentIsValid(ToPose(s1), ToPose(s2), reach_, resolution_, pose_valid_);
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const Pose a = ToPose(s1), b = ToPose(s2);
    const int n = SegmentSteps(a, b, reach_, resolution_);
    for (int i = 1; i <= n; ++i) {
      if (!pose_valid_(Interpolate(a, b, static_cast<double>(i) / n))) {
        last_valid.second = static_cast<double>(i - 1) / n;
        if (last_valid.first != nullptr) {
          FromPose(Interpolate(a, b, last_valid.second), last_valid.first);
        }
        ++invalid_;
        return false;
      }
    }
    ++valid_;
    return true;
  }

 private:
  PoseCheck pose_valid_;
  double reach_;
  double resolution_;
};

// OMPL's planners and simplifier draw from a protected RNG seeded from a process-wide
// sequence; these reseed it per instance.
template <class Planner>
class SeededPlanner : public Planner {
 public:
  SeededPlanner(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : Planner(si) {
    this->rng_.setLocalSeed(seed);
    // Exact and insertion-ordered: GNAT's default picks its pivots from an unseeded RNG.
    // This also runs the planner's setup().
    this->template setNearestNeighbors<ompl::NearestNeighborsLinear>();
  }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed)
      : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

std::string Degrees(double rad) { return std::to_string(rad * 180 / M_PI) + " deg"; }

}  // namespace

std::string_view ToString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kStraight:
      return "straight";
    case PlanStatus::kPlanned:
      return "planned";
    case PlanStatus::kNoPathInTime:
      return "no_path_in_time";
    case PlanStatus::kInvalidStart:
      return "invalid_start";
    case PlanStatus::kInvalidGoal:
      return "invalid_goal";
  }
  return "unknown";
}

class ApproachPlanner::Impl {
 public:
  Impl(const TaskSpec& task, const GripperDesign& gripper, const PlannerParams& params)
      : params_(params),
        X_WO_(task.X_WO),
        axis_(task.approach.direction.normalized()),
        cone_angle_(task.approach.cone_angle),
        distance_(task.simulation.approach_distance),
        clearance_(task.sampling.clearance),
        geometry_(gripper) {
    GE_DEMAND(params_.IsValid());
    static std::once_flag quiet;
    // OMPL logs every solve at INFO; the outcome is in the result instead.
    std::call_once(quiet, [] { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); });

    solids_.AddEnvironment(task.environment);
    collision::SolidWorld& neighbours = params_.push_depth > 0 ? pushable_ : solids_;
    for (const Neighbour& n : task.neighbours) neighbours.AddMesh(n.object.mesh, n.X_WN);
    solids_.AddMesh(task.object.mesh, task.X_WO);

    // Reach: the farthest gripper point from the TCP, fully open.
    const Eigen::AlignedBox3d jaw_box = JawMesh(gripper).Bounds();
    const Eigen::AlignedBox3d base_box(-BaseSize(gripper) / 2, BaseSize(gripper) / 2);
    for (int c = 0; c < 8; ++c) {
      const auto corner = static_cast<Eigen::AlignedBox3d::CornerType>(c);
      for (const Pose& X_GJ :
           {X_GJ1(gripper, gripper.max_opening), X_GJ2(gripper, gripper.max_opening)}) {
        reach_ = std::max(reach_, (X_GJ * jaw_box.corner(corner)).norm());
      }
      reach_ = std::max(reach_, (X_GBase(gripper) * base_box.corner(corner)).norm());
    }

    // Alternative start directions: rings in the cone, just inside its edge.
    const Eigen::Matrix3d F = FrameAbout(axis_);
    start_directions_.push_back(axis_);
    for (int k = 1; k <= kStartRings; ++k) {
      const double polar = std::max(0.0, cone_angle_ * k / kStartRings - 1e-6);
      for (int j = 0; j < 6 * k; ++j) {
        start_directions_.push_back(ConeDirection(F, polar, 2 * M_PI * j / (6 * k)));
      }
    }
  }

  bool InCone(const Pose& X_WG) const {
    return AngleBetween(X_WG.linear().col(2), axis_) <= cone_angle_;
  }

  // What the checks of one target's approach need: the opening, and where the TCP ends.
  struct Approach {
    double opening;
    Eigen::Vector3d goal_W;
  };

  Approach ApproachOf(const GraspRecord& target) const {
    return {TargetOpening(geometry_.design(), target.width, clearance_),
            (X_WO_ * target.X_OG).translation()};
  }

  // Whether the gripper at X_WG may push the movable neighbours: within push_depth of the goal.
  bool Pushes(const Pose& X_WG, const Approach& a) const {
    return params_.push_depth > 0 && (X_WG.translation() - a.goal_W).norm() <= params_.push_depth;
  }

  // Without a push depth the neighbours are among the solids and pushable_ is empty: it is not
  // asked, as this runs for every pose the planner checks.
  bool Clear(const Pose& X_WG, const Approach& a) const {
    const std::vector<collision::PlacedShape> gripper = geometry_.Place(X_WG, a.opening);
    if (solids_.Collides(gripper)) return false;
    return params_.push_depth == 0 || Pushes(X_WG, a) || !pushable_.Collides(gripper);
  }

  // Valid for a path's interior: continuity from a valid end rules out the enclosed case.
  bool Valid(const Pose& X_WG, const Approach& a) const { return InCone(X_WG) && Clear(X_WG, a); }

  // A path's ends can lie wholly inside a mesh (the part, a neighbour), which the surface
  // collision test misses.
  bool Enclosed(const Pose& X_WG, const Approach& a) const {
    const std::vector<Eigen::Vector3d> points = geometry_.InteriorPoints(X_WG, a.opening);
    return solids_.Encloses(points) || (!Pushes(X_WG, a) && pushable_.Encloses(points));
  }

  bool EndValid(const Pose& X_WG, const Approach& a) const {
    return Valid(X_WG, a) && !Enclosed(X_WG, a);
  }

  bool PathIsValid(const std::vector<Pose>& path, const Approach& a, double resolution) const {
    if (path.empty()) return false;
    if (!EndValid(path.front(), a) || !EndValid(path.back(), a)) return false;
    const PoseCheck valid = [&](const Pose& X) { return Valid(X, a); };
    for (size_t i = 1; i < path.size(); ++i) {
      if (!SegmentIsValid(path[i - 1], path[i], reach_, resolution, valid)) return false;
    }
    return true;
  }

  PlanResult Plan(const GraspRecord& target, std::uint64_t seed) const {
    const Clock::time_point t0 = Clock::now();
    PlanResult result = PlanUntimed(target, seed, t0);
    result.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return result;
  }

 private:
  PlanResult PlanUntimed(const GraspRecord& target, std::uint64_t seed,
                         Clock::time_point t0) const {
    const Approach approach = ApproachOf(target);
    const Pose X_WG = X_WO_ * target.X_OG;
    const Eigen::Vector3d z_W = X_WG.linear().col(2);
    if (!InCone(X_WG)) {
      return {PlanStatus::kInvalidGoal,
              "the grasp's approach axis is " + Degrees(AngleBetween(z_W, axis_)) +
                  " from the cone's axis, outside its " + Degrees(cone_angle_),
              {}};
    }
    if (!EndValid(X_WG, approach)) {
      return {PlanStatus::kInvalidGoal, "the open gripper at the grasp pose collides", {}};
    }

    // The nominal pre-approach first, then the cone's directions nearest to the grasp's axis.
    std::vector<Eigen::Vector3d> directions = start_directions_;
    std::stable_sort(directions.begin(), directions.end(),
                     [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
                       return a.dot(z_W) > b.dot(z_W);
                     });
    directions.insert(directions.begin(), z_W);
    std::optional<Pose> start;
    for (const Eigen::Vector3d& u : directions) {
      Pose X = Pose::Identity();
      X.linear() = Eigen::Quaterniond::FromTwoVectors(z_W, u).toRotationMatrix() * X_WG.linear();
      X.translation() = X_WG.translation() - distance_ * u;
      if (u == z_W) X.linear() = X_WG.linear();  // bitwise the grasp's rotation
      if (EndValid(X, approach)) {
        start = X;
        break;
      }
    }
    if (!start) {
      return {PlanStatus::kInvalidStart,
              "none of " + std::to_string(directions.size()) + " start poses " +
                  std::to_string(distance_) + " m back within the cone is valid",
              {}};
    }
    const double tilt = AngleBetween(start->linear().col(2), z_W);
    const std::string from =
        tilt == 0 ? std::string("the pre-approach pose")
                  : "an alternative start " + Degrees(tilt) + " off the grasp's axis";

    const PoseCheck valid = [&](const Pose& X) { return Valid(X, approach); };
    if (SegmentIsValid(*start, X_WG, reach_, params_.resolution, valid)) {
      return {PlanStatus::kStraight, "straight line from " + from, {*start, X_WG}};
    }
    return PlanSampled(*start, X_WG, approach, seed ^ Mixed(target.id), t0, from);
  }

  PlanResult PlanSampled(const Pose& X_start, const Pose& X_goal, const Approach& approach,
                         std::uint64_t stream, Clock::time_point t0,
                         const std::string& from) const {
    auto space = std::make_shared<ob::SE3StateSpace>();
    ob::RealVectorBounds bounds(3);
    for (int i = 0; i < 3; ++i) {
      bounds.setLow(i, std::min(X_start.translation()[i], X_goal.translation()[i]) -
                           params_.workspace_margin);
      bounds.setHigh(i, std::max(X_start.translation()[i], X_goal.translation()[i]) +
                            params_.workspace_margin);
    }
    space->setBounds(bounds);
    // Samplers are allocated in a fixed order within one call: number them.
    auto samplers = std::make_shared<std::uint64_t>(0);
    space->setStateSamplerAllocator([this, stream, samplers](const ob::StateSpace* s) {
      return std::make_shared<ConeSampler>(s, axis_, cone_angle_,
                                           SubSeed(stream, 100 + (*samplers)++));
    });

    auto si = std::make_shared<ob::SpaceInformation>(space);
    const PoseCheck valid = [this, approach](const Pose& X) { return Valid(X, approach); };
    si->setStateValidityChecker(std::make_shared<PoseValidityChecker>(si, valid));
    si->setMotionValidator(
        std::make_shared<GripperMotionValidator>(si, valid, reach_, params_.resolution));
    si->setup();

    ob::ScopedState<ob::SE3StateSpace> start(space), goal(space);
    FromPose(X_start, start.get());
    FromPose(X_goal, goal.get());
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(start, goal);

    ob::PlannerPtr planner;
    if (params_.planner == "rrt") {
      planner = std::make_shared<SeededPlanner<og::RRT>>(si, SubSeed(stream, 1));
    } else {
      planner = std::make_shared<SeededPlanner<og::RRTConnect>>(si, SubSeed(stream, 1));
    }
    planner->setProblemDefinition(pdef);
    const Clock::time_point deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                                                std::chrono::duration<double>(params_.time_budget));
    // The planner asks once per iteration. Counting iterations, not time, keeps the verdict
    // the same on a loaded or a slower machine; the clock only guards against a stall.
    int iterations = 0;
    const ob::PlannerStatus status = planner->solve(ob::PlannerTerminationCondition(
        [&] { return ++iterations > params_.max_iterations || Clock::now() > deadline; }));
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      return {PlanStatus::kNoPathInTime,
              params_.planner + " found no path from " + from + " within " +
                  std::to_string(std::min(iterations, params_.max_iterations)) + " iterations",
              {}};
    }

    auto& raw = *pdef->getSolutionPath()->as<og::PathGeometric>();
    og::PathGeometric simplified(raw);
    SeededSimplifier simplifier(si, SubSeed(stream, 2));
    simplifier.reduceVertices(simplified, kReduceSteps);
    simplifier.shortcutPath(simplified, kShortcutSteps);
    simplifier.collapseCloseVertices(simplified);

    // The ends exactly as given, and every segment re-checked, else the planner's own path.
    for (const og::PathGeometric* path : {&simplified, &raw}) {
      std::vector<Pose> poses;
      for (unsigned i = 0; i < path->getStateCount(); ++i) {
        poses.push_back(ToPose(path->getState(i)));
      }
      poses.front() = X_start;
      poses.back() = X_goal;
      if (PathIsValid(poses, approach, params_.resolution)) {
        return {
            PlanStatus::kPlanned,
            params_.planner + " path of " + std::to_string(poses.size()) + " poses from " + from,
            std::move(poses)};
      }
    }
    return {PlanStatus::kNoPathInTime,
            params_.planner + " path failed its re-check at " + std::to_string(params_.resolution) +
                " m",
            {}};
  }

  PlannerParams params_;
  Pose X_WO_;
  Eigen::Vector3d axis_;
  double cone_angle_;
  double distance_;
  double clearance_;
  collision::SolidWorld solids_;
  collision::SolidWorld pushable_;  // the neighbours, when the gripper may push them
  collision::GripperGeometry geometry_;
  double reach_{0};
  std::vector<Eigen::Vector3d> start_directions_;
};

ApproachPlanner::ApproachPlanner(const TaskSpec& task, const GripperDesign& gripper,
                                 const PlannerParams& params)
    : impl_(std::make_unique<Impl>(task, gripper, params)) {}

ApproachPlanner::~ApproachPlanner() = default;
ApproachPlanner::ApproachPlanner(ApproachPlanner&&) noexcept = default;
ApproachPlanner& ApproachPlanner::operator=(ApproachPlanner&&) noexcept = default;

PlanResult ApproachPlanner::Plan(const GraspRecord& target, std::uint64_t seed) const {
  return impl_->Plan(target, seed);
}

bool ApproachPlanner::PathIsValid(const GraspRecord& target,
                                  const std::vector<Eigen::Isometry3d>& path,
                                  double resolution) const {
  GE_DEMAND(resolution > 0);
  return impl_->PathIsValid(path, impl_->ApproachOf(target), resolution);
}

bool ApproachPlanner::PoseIsValid(const GraspRecord& target, const Eigen::Isometry3d& X_WG) const {
  return impl_->EndValid(X_WG, impl_->ApproachOf(target));
}

}  // namespace ge::planning
