#include "ge/sim/grasp_sim.h"

#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "bullet_shapes.h"
#include "episode_phases.h"
#include "episode_world.h"
#include "ge/core/error.h"
#include "ge/core/geometry.h"
#include "ge/core/jaw_mesh.h"
#include "ge/sim/convex_decomposition.h"
#include "model_data.h"
#include "voxel_boxes.h"

namespace ge::sim {
namespace {

using internal::BodySpec;

// Steps the scene until its bodies have been below rest_speed for 0.1 s, or for max_time.
int StepUntilAtRest(internal::EpisodeWorld* w, const std::vector<const BodySpec*>& specs,
                    const SimParams& p) {
  // At rest for 0.1 s: a cube that fell 5 mm still rocks by 1e-4 rad after rest_time.
  const int rest_steps = p.Steps(0.1);
  const int max_steps = p.Steps(p.max_time);
  int steps = 0;
  for (int still = 0; steps < max_steps && still <= rest_steps; ++steps) {
    w->world.stepSimulation(static_cast<btScalar>(p.time_step), 0);
    bool at_rest = true;
    for (size_t i = 0; i < specs.size(); ++i) {
      const btRigidBody& b = *w->free_bodies[i];
      at_rest = at_rest &&
                b.getLinearVelocity().length() + b.getAngularVelocity().length() * specs[i]->reach <
                    p.rest_speed;
    }
    still = at_rest ? still + 1 : 0;
  }
  return steps;
}

// Lets the part and its neighbours come to rest where the task puts them, for at most
// max_time, and starts every episode there: placed by hand, bodies sink into their margins
// or tip as soon as they are simulated, and an episode would count that as the gripper's
// interference. A pile in a bin is still when it stops going anywhere (StepUntilStill).
// Returns how far they moved, for the report.
std::string SettleScene(SimModel::Data* d) {
  d->X_WO_rest = d->X_WO;
  const SimParams& p = d->params;
  const internal::WorkspaceShapes shapes(*d);
  internal::EpisodeWorld w(*d, shapes);
  std::vector<const BodySpec*> specs{&d->object};
  for (const BodySpec& n : d->neighbours) specs.push_back(&n);
  const int max_steps = p.Steps(p.max_time);
  int steps = 0;
  if (d->pile) {
    steps = internal::StepUntilStill(&w, specs, p, p.max_time);
    if (steps < 0) steps = max_steps;
  } else {
    steps = StepUntilAtRest(&w, specs, p);
  }
  // How far body i moved (mm, deg); its new pose is X_WO_rest or X_WN[i - 1].
  auto moved = [&](size_t i, Eigen::Isometry3d* X_W) {
    const Eigen::Isometry3d X_WP0 = (i == 0 ? d->X_WO : d->X_WN[i - 1]) * specs[i]->X_OP;
    const Eigen::Isometry3d X_WP = internal::FromBt(w.free_bodies[i]->getWorldTransform());
    *X_W = X_WP * specs[i]->X_OP.inverse();
    return Eigen::Vector2d(1e3 * (X_WP.translation() - X_WP0.translation()).norm(),
                           RotationAngle(X_WP0.linear().transpose() * X_WP.linear()) * 180 / M_PI);
  };
  const Eigen::Vector2d part = moved(0, &d->X_WO_rest);
  Eigen::Vector2d most = Eigen::Vector2d::Zero();
  for (size_t i = 1; i < specs.size(); ++i) most = most.cwiseMax(moved(i, &d->X_WN[i - 1]));
  char report[200];
  int n = std::snprintf(report, sizeof report, "%s after %.2f s; the part moved %.1f mm, %.1f deg",
                        steps < max_steps ? "at rest" : "still moving", steps * p.time_step,
                        part[0], part[1]);
  if (specs.size() > 1) {
    std::snprintf(report + n, sizeof report - n,
                  "; of %zu neighbours, the most one moved %.1f mm, %.1f deg", specs.size() - 1,
                  most[0], most[1]);
  }
  return report;
}

}  // namespace

namespace internal {

// Bullet multiplies the two frictions of a contact; a pair of materials is better served by
// their geometric mean, so that jaw 0.4 on part 0.4 grips with 0.4, and 0 on anything is 0.
btScalar GeometricMeanFriction(const btCollisionObject* a, const btCollisionObject* b) {
  return std::sqrt(a->getFriction() * b->getFriction());
}

void UseGeometricMeanFriction() { gCalculateCombinedFrictionCallback = &GeometricMeanFriction; }

BodySpec MakeBodySpec(const ObjectModel& object, const ConvexDecomposition& parts) {
  BodySpec spec;
  spec.mass = object.mass;
  spec.friction = object.friction;
  spec.reach = object.torque_radius;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(object.mass_properties.inertia);
  Eigen::Matrix3d R = eig.eigenvectors();
  if (R.determinant() < 0) R.col(2) = -R.col(2);
  spec.X_OP.linear() = R;
  spec.X_OP.translation() = object.mass_properties.com;
  spec.inertia_P = eig.eigenvalues();
  const Eigen::Isometry3d X_PO = spec.X_OP.inverse();
  for (const std::vector<Eigen::Vector3d>& hull : parts.hulls) {
    std::vector<Eigen::Vector3d>& out = spec.hulls_P.emplace_back();
    for (const Eigen::Vector3d& p : hull) out.push_back(X_PO * p);
  }
  return spec;
}

}  // namespace internal

SimModel::SimModel(const TaskSpec& task, const GripperDesign& gripper, const std::string& cache_dir)
    : data_(std::make_unique<Data>()) {
  const SimParams& params = task.simulation;
  GE_DEMAND(params.IsValid());  // the task file's loader validated it
  internal::UseGeometricMeanFriction();
  Data& d = *data_;
  d.params = params;
  d.clearance = task.sampling.clearance;
  d.gripper = gripper;
  d.thresholds = task.thresholds;
  d.environment = task.environment;
  d.pile = task.bin.has_value();
  const DecompositionParams decomposition;
  const ConvexDecomposition object_parts =
      DecomposeConvex(task.object.mesh, decomposition, cache_dir);
  d.object = internal::MakeBodySpec(task.object, object_parts);
  d.X_WO = task.X_WO;
  size_t hull_vertices = 0;
  for (const auto& hull : object_parts.hulls) hull_vertices += hull.size();
  d.object_report = object_parts.method + ": " + std::to_string(object_parts.hulls.size()) +
                    " convex parts, " + std::to_string(hull_vertices) + " hull vertices";
  for (const Neighbour& n : task.neighbours) {
    d.neighbours.push_back(
        internal::MakeBodySpec(n.object, DecomposeConvex(n.object.mesh, decomposition, cache_dir)));
    d.X_WN.push_back(n.X_WN);
  }
  GE_DEMAND(task.environment.MapResolved());
  d.map_boxes = internal::MergeVoxels(task.environment.map, task.environment.planes);
  if (!task.environment.map.empty()) {
    const double voxel = std::pow(task.environment.map.resolution, 3);
    std::int64_t boxed = 0;
    for (const Eigen::AlignedBox3d& box : d.map_boxes) boxed += std::llround(box.volume() / voxel);
    d.map_report = std::to_string(boxed) + " voxels as " + std::to_string(d.map_boxes.size()) +
                   " boxes; " + std::to_string(task.environment.map.VoxelCount() - boxed) +
                   " under a plane left to it";
  }
  const TriangleMesh jaw = JawMesh(gripper);
  const Eigen::AlignedBox3d bounds = jaw.Bounds();
  if (gripper.HasBoxJaws()) {
    d.jaw_box_size = bounds.sizes();
    d.X_JC.translation() = bounds.center();
  } else {
    const Eigen::Vector3d com = ComputeMassProperties(jaw, 1.0).com;
    d.X_JC.translation() = com;
    // A parametric jaw splits exactly into convex prisms; a jaw mesh is decomposed.
    const std::vector<std::vector<Eigen::Vector3d>> pieces =
        gripper.jaw_mesh ? DecomposeConvex(jaw, decomposition, cache_dir).hulls
                         : JawConvexPieces(gripper.jaw);
    for (const auto& piece : pieces) {
      std::vector<Eigen::Vector3d>& out = d.jaw_hulls_C.emplace_back();
      for (const Eigen::Vector3d& p : piece) out.push_back(p - com);
    }
  }
  d.settling_report = SettleScene(&d);
}

SimModel::~SimModel() = default;
std::string SimModel::ObjectGeometryReport() const { return data_->object_report; }
std::string SimModel::MapGeometryReport() const { return data_->map_report; }
std::string SimModel::SettlingReport() const { return data_->settling_report; }

class SimWorkspace::Impl {
 public:
  explicit Impl(const SimModel& model) : m_(model.data()), shapes_(m_) {}

  EpisodeOutcome Run(const GraspRecord& grasp, const std::vector<Eigen::Isometry3d>& approach,
                     EpisodeTrajectory* trajectory) {
    internal::Episode e(m_, shapes_, grasp, approach);
    e.trajectory = trajectory;
    if (trajectory) e.Record();
    // Each phase runs only if the one before let the episode go on.
    if (Approach(&e) && Close(&e) && Squeeze(&e) && Lift(&e) && Hold(&e)) Measure(&e);
    return Finish(&e);
  }

 private:
  const SimModel::Data& m_;
  const internal::WorkspaceShapes shapes_;
};

SimWorkspace::SimWorkspace(const SimModel& model) : impl_(std::make_unique<Impl>(model)) {}
SimWorkspace::~SimWorkspace() = default;
EpisodeOutcome SimWorkspace::Run(const GraspRecord& grasp,
                                 const std::vector<Eigen::Isometry3d>& approach,
                                 EpisodeTrajectory* trajectory) {
  return impl_->Run(grasp, approach, trajectory);
}

}  // namespace ge::sim
