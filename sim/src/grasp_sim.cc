#include "ge/sim/grasp_sim.h"

#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <optional>

#include "ge/core/error.h"
#include "ge/core/geometry.h"
#include "ge/core/jaw_mesh.h"
#include "ge/sim/convex_decomposition.h"
#include "voxel_boxes.h"

namespace ge::sim {
namespace {

constexpr double kGravity = 9.81;  // m/s^2
constexpr double kEnvironmentFriction = 0.5;
constexpr btScalar kGuideErp = 0.8f;

// Bullet's Debian build is single precision: values cross over as floats.
btVector3 ToBt(const Eigen::Vector3d& v) {
  return {static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z())};
}
Eigen::Vector3d FromBt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

btTransform ToBt(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  return btTransform(
      btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
      ToBt(X.translation()));
}

Eigen::Isometry3d FromBt(const btTransform& T) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const btMatrix3x3& R = T.getBasis();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) X.linear()(i, j) = R[i][j];
  }
  X.translation() = FromBt(T.getOrigin());
  return X;
}

// Bullet multiplies the two frictions of a contact; a pair of materials is better served by
// their geometric mean, so that jaw 0.4 on part 0.4 grips with 0.4, and 0 on anything is 0.
btScalar GeometricMeanFriction(const btCollisionObject* a, const btCollisionObject* b) {
  return std::sqrt(a->getFriction() * b->getFriction());
}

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

// A rigid body as Bullet wants it: convex hulls in the principal frame P at the com.
struct BodySpec {
  std::vector<std::vector<Eigen::Vector3d>> hulls_P;
  Eigen::Isometry3d X_OP{Eigen::Isometry3d::Identity()};
  double mass{0};
  Eigen::Vector3d inertia_P{Eigen::Vector3d::Zero()};
  double friction{0};
};

BodySpec MakeBodySpec(const ObjectModel& object, const ConvexDecomposition& parts) {
  BodySpec spec;
  spec.mass = object.mass;
  spec.friction = object.friction;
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

// A compound with a fixed contact threshold (SimParams::contact_threshold). Bullet's default
// scales it with each shape's size (1-3 mm here). S moves by at most 0.03 between 2.5 and 5 mm.
class FixedThresholdCompound : public btCompoundShape {
 public:
  explicit FixedThresholdCompound(double threshold, int children = 0)
      : btCompoundShape(/*enableDynamicAabbTree=*/true, children),
        threshold_(static_cast<btScalar>(threshold)) {}
  btScalar getContactBreakingThreshold(btScalar) const override { return threshold_; }

 private:
  btScalar threshold_;
};

// A btBoxShape of half extents `half` (m): the static boxes of the environment and the map.
std::unique_ptr<btBoxShape> MakeBox(const Eigen::Vector3d& half, double margin) {
  auto shape = std::make_unique<btBoxShape>(ToBt(half));
  shape->setMargin(margin);
  return shape;
}

std::unique_ptr<btCompoundShape> MakeCompound(
    const std::vector<std::vector<Eigen::Vector3d>>& hulls, const SimParams& p,
    std::vector<std::unique_ptr<btCollisionShape>>* owned) {
  const double margin = p.collision_margin;
  auto compound =
      std::make_unique<FixedThresholdCompound>(p.contact_threshold, static_cast<int>(hulls.size()));
  for (const std::vector<Eigen::Vector3d>& hull : hulls) {
    auto shape = std::make_unique<btConvexHullShape>();
    for (const Eigen::Vector3d& p : hull) shape->addPoint(ToBt(p), false);
    // The margin first: the cached bounds include the margin of the moment, and with
    // Bullet's 4 cm default every piece's bounds were 4 cm too wide (two neighbouring Dolts
    // then tested nearly all of their 115 x 115 piece pairs every step).
    shape->setMargin(margin);
    shape->recalcLocalAabb();
    // Polyhedral features give whole contact patches instead of single points.
    shape->initializePolyhedralFeatures();
    btTransform identity;
    identity.setIdentity();
    compound->addChildShape(identity, shape.get());
    owned->push_back(std::move(shape));
  }
  compound->setMargin(margin);
  return compound;
}

}  // namespace

struct SimModel::Data {
  SimParams params;
  double clearance{0};
  GripperDesign gripper;
  Thresholds thresholds;
  Environment environment;
  BodySpec object;
  Eigen::Isometry3d X_WO;
  std::vector<BodySpec> neighbours;
  std::vector<Eigen::Isometry3d> X_WN;
  std::vector<Eigen::AlignedBox3d> map_boxes;  // the occupancy map's voxels, merged, W frame
  // The jaw body: a box, or convex hulls, in its frame C at the jaw's com.
  Eigen::Vector3d jaw_box_size{Eigen::Vector3d::Zero()};
  std::vector<std::vector<Eigen::Vector3d>> jaw_hulls_C;
  Eigen::Isometry3d X_JC{Eigen::Isometry3d::Identity()};
  std::string object_report;
  std::string map_report;
};

SimModel::SimModel(const TaskSpec& task, const GripperDesign& gripper, const SimParams& params,
                   double clearance, const std::string& cache_dir)
    : data_(std::make_unique<Data>()) {
  params.ValidateOrThrow();
  gCalculateCombinedFrictionCallback = &GeometricMeanFriction;
  Data& d = *data_;
  d.params = params;
  d.clearance = clearance;
  d.gripper = gripper;
  d.thresholds = task.thresholds;
  d.environment = task.environment;
  const DecompositionParams decomposition;
  const ConvexDecomposition object_parts =
      DecomposeConvex(task.object.mesh, decomposition, cache_dir);
  d.object = MakeBodySpec(task.object, object_parts);
  d.X_WO = task.X_WO;
  size_t hull_vertices = 0;
  for (const auto& hull : object_parts.hulls) hull_vertices += hull.size();
  d.object_report = object_parts.method + ": " + std::to_string(object_parts.hulls.size()) +
                    " convex parts, " + std::to_string(hull_vertices) + " hull vertices";
  for (const Neighbour& n : task.neighbours) {
    d.neighbours.push_back(
        MakeBodySpec(n.object, DecomposeConvex(n.object.mesh, decomposition, cache_dir)));
    d.X_WN.push_back(n.X_WN);
  }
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
}

SimModel::~SimModel() = default;
std::string SimModel::ObjectGeometryReport() const { return data_->object_report; }
std::string SimModel::MapGeometryReport() const { return data_->map_report; }

// ---------------------------------------------------------------------------------------

class SimWorkspace::Impl {
 public:
  explicit Impl(const SimModel& model);
  EpisodeOutcome Run(const GraspRecord& grasp, const std::vector<Eigen::Isometry3d>& approach);

 private:
  // A box of half extents `half` (m) as a convex hull with polyhedral features; owned here.
  btCollisionShape* AddBoxHull(const Eigen::Vector3d& half, double margin);
  // Places `shape` (owned here from now on) in the static environment at X_W.
  void AddStatic(std::unique_ptr<btCollisionShape> shape, const btTransform& X_W);

  // One episode's world. Built afresh for every episode from the workspace's shapes.
  struct World;

  const SimModel::Data& m_;
  std::vector<std::unique_ptr<btTriangleMesh>> triangle_meshes_;  // outlive their shapes
  std::vector<std::unique_ptr<btCollisionShape>> owned_;
  std::unique_ptr<btCompoundShape> object_shape_;
  std::vector<std::unique_ptr<btCompoundShape>> neighbour_shapes_;
  btCollisionShape* jaw_shape_{nullptr};
  std::unique_ptr<btCompoundShape> base_shape_;
  std::vector<btCollisionShape*> static_shapes_;
  std::vector<btTransform> static_poses_;
};

btCollisionShape* SimWorkspace::Impl::AddBoxHull(const Eigen::Vector3d& half, double margin) {
  const Eigen::Vector3d h = half - Eigen::Vector3d::Constant(margin);
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i) {
    corners.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                         (i & 4) ? h.z() : -h.z());
  }
  std::unique_ptr<btCompoundShape> shape = MakeCompound({corners}, m_.params, &owned_);
  btCollisionShape* out = shape.get();
  owned_.push_back(std::move(shape));
  return out;
}

void SimWorkspace::Impl::AddStatic(std::unique_ptr<btCollisionShape> shape,
                                   const btTransform& X_W) {
  static_shapes_.push_back(shape.get());
  static_poses_.push_back(X_W);
  owned_.push_back(std::move(shape));
}

SimWorkspace::Impl::Impl(const SimModel& model) : m_(model.data()) {
  const double margin = m_.params.collision_margin;
  object_shape_ = MakeCompound(m_.object.hulls_P, m_.params, &owned_);
  for (const BodySpec& n : m_.neighbours) {
    neighbour_shapes_.push_back(MakeCompound(n.hulls_P, m_.params, &owned_));
  }
  if (m_.gripper.HasBoxJaws()) {
    // A hull of the box's corners, not a btBoxShape: with polyhedral features on both,
    // Bullet's box-versus-hull clipping missed contacts until jaws sank 5 mm into parts.
    // The hull's margin lies outside its points, so the corners come in by the margin.
    jaw_shape_ = AddBoxHull(0.5 * m_.jaw_box_size, margin);
  } else {
    auto compound = MakeCompound(m_.jaw_hulls_C, m_.params, &owned_);
    jaw_shape_ = compound.get();
    owned_.push_back(std::move(compound));
  }
  // The base is a compound so that its body frame can be the gripper frame G itself.
  base_shape_ = std::make_unique<FixedThresholdCompound>(m_.params.contact_threshold);
  base_shape_->addChildShape(ToBt(X_GBase(m_.gripper)),
                             AddBoxHull(0.5 * BaseSize(m_.gripper), margin));
  for (const Plane& plane : m_.environment.planes) {
    AddStatic(std::make_unique<btStaticPlaneShape>(ToBt(plane.normal), plane.offset),
              btTransform::getIdentity());
  }
  for (const Box& box : m_.environment.boxes) {
    AddStatic(MakeBox(0.5 * box.size, margin), ToBt(box.X_WB));
  }
  for (const StaticMesh& mesh : m_.environment.meshes) {
    // Bullet keeps pointers into the index and vertex arrays of the interface.
    auto triangles = std::make_unique<btTriangleMesh>();
    for (const Eigen::Vector3i& f : mesh.mesh.triangles) {
      triangles->addTriangle(ToBt(mesh.mesh.vertices[f[0]]), ToBt(mesh.mesh.vertices[f[1]]),
                             ToBt(mesh.mesh.vertices[f[2]]));
    }
    auto shape = std::make_unique<btBvhTriangleMeshShape>(triangles.get(), true);
    shape->setMargin(margin);
    AddStatic(std::move(shape), ToBt(mesh.X_WM));
    triangle_meshes_.push_back(std::move(triangles));
  }
  if (!m_.map_boxes.empty()) {
    // One static body of boxes: its compound's tree pairs a body with the boxes near it
    // only. A fixed threshold: Bullet's own scales with a shape's extent and a pair takes the
    // smaller of its two, so a small map would shrink every contact's threshold.
    auto map = std::make_unique<FixedThresholdCompound>(m_.params.contact_threshold,
                                                        static_cast<int>(m_.map_boxes.size()));
    for (const Eigen::AlignedBox3d& box : m_.map_boxes) {
      auto child = MakeBox(0.5 * box.sizes(), margin);
      map->addChildShape(btTransform(btQuaternion::getIdentity(), ToBt(box.center())), child.get());
      owned_.push_back(std::move(child));
    }
    map->setMargin(margin);
    AddStatic(std::move(map), btTransform::getIdentity());
  }
}

struct SimWorkspace::Impl::World {
  btDefaultCollisionConfiguration config;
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
  btRigidBody* base{nullptr};
  btRigidBody* jaws[2]{nullptr, nullptr};

  World(const SimParams& p, bool separating_axis_test) {
    // The faster GJK-and-clipping contacts misjudge depths across the inner faces of a jaw
    // made of several convex pieces (a part pressed into a V groove read 5-7 mm deep);
    // the separating-axis test finds the true axis, at about 1.5 times the cost.
    world.getDispatchInfo().m_enableSatConvex = separating_axis_test;
    world.setGravity(btVector3(0, 0, -kGravity));
    btContactSolverInfo& info = world.getSolverInfo();
    info.m_numIterations = p.solver_iterations;
    // With one friction direction an object squeezed between two jaws drops (NOTES-deps).
    info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  }

  ~World() {
    if (coupling) world.removeConstraint(coupling.get());
    for (auto& c : sliders) world.removeConstraint(c.get());
    for (auto& b : bodies) world.removeRigidBody(b.get());
  }

  btRigidBody* Add(btCollisionShape* shape, const btTransform& X, double mass,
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
};

namespace {

// Closing travel state of the coupled jaws: each jaw's inner face distance from the TCP.
double HalfOpening(const btSliderConstraint& slider) { return slider.getLinearPos(); }

bool Finite(const btRigidBody& b) {
  const btVector3& p = b.getCenterOfMassPosition();
  const btVector3& v = b.getLinearVelocity();
  const btVector3& w = b.getAngularVelocity();
  return std::isfinite(p.x() + p.y() + p.z() + v.x() + v.y() + v.z() + w.x() + w.y() + w.z());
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

}  // namespace

EpisodeOutcome SimWorkspace::Impl::Run(const GraspRecord& grasp,
                                       const std::vector<Eigen::Isometry3d>& approach) {
  const SimParams& p = m_.params;
  const GripperDesign& g = m_.gripper;
  EpisodeOutcome out;
  EpisodeRecord& rec = out.record;
  rec.grasp_id = grasp.id;
  World w(p, m_.jaw_hulls_C.size() > 1);

  for (size_t i = 0; i < static_shapes_.size(); ++i) {
    btRigidBody* body =
        w.Add(static_shapes_[i], static_poses_[i], 0, btVector3(0, 0, 0), kEnvironmentFriction);
    w.fixed.push_back(body);
  }
  const Eigen::Isometry3d X_WP0 = m_.X_WO * m_.object.X_OP;
  w.object = w.Add(object_shape_.get(), ToBt(X_WP0), m_.object.mass, ToBt(m_.object.inertia_P),
                   m_.object.friction);
  std::vector<Eigen::Isometry3d> X_WN0;
  for (size_t i = 0; i < m_.neighbours.size(); ++i) {
    const BodySpec& n = m_.neighbours[i];
    X_WN0.push_back(m_.X_WN[i] * n.X_OP);
    w.neighbours.push_back(w.Add(neighbour_shapes_[i].get(), ToBt(X_WN0.back()), n.mass,
                                 ToBt(n.inertia_P), n.friction));
  }

  // The gripper: a kinematic base in frame G, two jaws on sliders along its y axis.
  const Eigen::Isometry3d X_WG = m_.X_WO * grasp.X_OG;
  const Eigen::Vector3d z_W = X_WG.linear().col(2);
  const std::vector<Eigen::Isometry3d> approach_poses = ApproachPoses(
      approach.empty()
          ? std::vector<Eigen::Isometry3d>{Eigen::Translation3d(-p.approach_distance * z_W) * X_WG,
                                           X_WG}
          : approach,
      p.approach_speed * p.time_step, g.JawLength() + g.tcp_offset);
  const Eigen::Isometry3d& X_WGpre = approach_poses.front();
  const double opening = TargetOpening(g, grasp.width, m_.clearance);
  w.base = w.Add(base_shape_.get(), ToBt(X_WGpre), 0, btVector3(0, 0, 0), g.friction);
  w.base->setCollisionFlags(w.base->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  // The guides hold a jaw's orientation exactly: a zero inertia tells Bullet the jaws cannot
  // turn by themselves (the soft angular rows of the slider let contact torques twist light
  // jaws and loosen the grip); they turn only with the base, on a turning approach.
  const btVector3 jaw_inertia(0, 0, 0);
  for (int j = 0; j < 2; ++j) {
    const Eigen::Isometry3d X_GJ = j == 0 ? X_GJ1(g, opening) : X_GJ2(g, opening);
    w.jaws[j] =
        w.Add(jaw_shape_, ToBt(X_WGpre * X_GJ * m_.X_JC), p.jaw_mass, jaw_inertia, g.friction);
    // Slider frames: the slider axis is x of each frame. In the base, x points out of the
    // jaw's side (+y of G for jaw 1, -y for jaw 2) from the TCP's plane; the slider
    // position is then the jaw's half opening.
    Eigen::Isometry3d frame_G = Eigen::Isometry3d::Identity();
    const double side = j == 0 ? 1.0 : -1.0;
    frame_G.linear() << 0, -side, 0, side, 0, 0, 0, 0, 1;
    frame_G.translation() = Eigen::Vector3d(0, 0, g.tcp_offset);
    const Eigen::Isometry3d X_CG = (X_GJ * m_.X_JC).inverse();
    Eigen::Isometry3d frame_C = X_CG * frame_G;
    frame_C.translation() = X_CG * Eigen::Vector3d(0, side * opening / 2, g.tcp_offset);
    auto slider = std::make_unique<btSliderConstraint>(*w.base, *w.jaws[j], ToBt(frame_G),
                                                       ToBt(frame_C), true);
    slider->setLowerLinLimit(0);
    slider->setUpperLinLimit(g.max_opening / 2);
    slider->setLowerAngLimit(0);
    slider->setUpperAngLimit(0);
    // Stiff guides: with the default error reduction the jaws tilt under the squeeze and
    // touch with one edge only.
    for (int axis : {1, 2, 4, 5}) slider->setParam(BT_CONSTRAINT_STOP_ERP, kGuideErp, axis);
    slider->setPoweredLinMotor(true);
    slider->setMaxLinMotorForce(g.max_force);
    w.world.addConstraint(slider.get(), /*disableCollisionsBetweenLinkedBodies=*/true);
    w.sliders.push_back(std::move(slider));
  }
  w.coupling = std::make_unique<JawCoupling>(w.base, w.jaws[0], w.jaws[1]);
  w.world.addConstraint(w.coupling.get(), /*disableCollisionsBetweenLinkedBodies=*/false);

  // --- Stepping, with the physics checks every step. ---------------------------------
  const double dt = p.time_step;
  const int approach_steps = static_cast<int>(approach_poses.size()) - 1;
  const int max_steps = static_cast<int>(std::ceil(p.max_time / dt));
  const int rest_steps = p.Steps(p.rest_time);
  auto speed = [](const btRigidBody* b) { return b->getLinearVelocity().length(); };
  // Calls visit(point, a_is_body0) for every point closer than touch_distance between a, b.
  auto for_each_touch = [&](const btCollisionObject* a, const btCollisionObject* b, auto&& visit) {
    for (int i = 0; i < w.dispatcher.getNumManifolds(); ++i) {
      const btPersistentManifold* m = w.dispatcher.getManifoldByIndexInternal(i);
      const bool a_first = m->getBody0() == a && m->getBody1() == b;
      if (!a_first && !(m->getBody0() == b && m->getBody1() == a)) continue;
      for (int k = 0; k < m->getNumContacts(); ++k) {
        const btManifoldPoint& c = m->getContactPoint(k);
        if (c.getDistance() < p.touch_distance) visit(c, a_first);
      }
    }
  };
  auto touches = [&](const btCollisionObject* a, const btCollisionObject* b) {
    bool any = false;
    for_each_touch(a, b, [&](const btManifoldPoint&, bool) { any = true; });
    return any;
  };
  bool unstable = false;
  bool hit_fixed = false;
  bool blocked = false;
  const int deep_limit = p.Steps(p.penetration_time);
  int deep_steps = 0;        // consecutive steps with a penetration deeper than the limit
  bool deep_is_jam = false;  // that run of steps is the gripper jamming, not the physics
  const char* phase = "approach";
  auto name = [&](const btCollisionObject* o) -> std::string {
    if (o == w.object) return "the part";
    if (o == w.base) return "the base";
    if (o == w.jaws[0]) return "jaw 1";
    if (o == w.jaws[1]) return "jaw 2";
    for (size_t i = 0; i < w.neighbours.size(); ++i) {
      if (o == w.neighbours[i]) return "neighbour " + std::to_string(i + 1);
    }
    return "a fixed obstacle";
  };
  // The approach and the few steps in which a crash at its end still shows.
  const int crash_steps = p.Steps(p.crash_time);
  auto in_approach = [&] { return out.steps <= approach_steps + crash_steps; };
  auto is_neighbour = [&](const btCollisionObject* o) {
    return std::find(w.neighbours.begin(), w.neighbours.end(), o) != w.neighbours.end();
  };
  // Keeps the first reason an episode had to stop, for the report.
  auto flag = [&](bool* which, const std::string& what) {
    if (out.note.empty()) {
      out.note = what + " during the " + phase +
                 " at t = " + std::to_string(out.steps * p.time_step) + " s";
    }
    *which = true;
  };
  std::vector<const btRigidBody*> free_bodies{w.object, w.jaws[0], w.jaws[1]};
  free_bodies.insert(free_bodies.end(), w.neighbours.begin(), w.neighbours.end());
  auto step = [&](const Eigen::Isometry3d& X_WGt, double jaw_speed_cmd) {
    // Both jaw motors run at the commanded speed; the coupling keeps them together.
    w.sliders[0]->setTargetLinMotorVelocity(jaw_speed_cmd);
    w.sliders[1]->setTargetLinMotorVelocity(jaw_speed_cmd);
    w.base->getMotionState()->setWorldTransform(ToBt(X_WGt));
    w.world.stepSimulation(dt, 0);
    ++out.steps;
    for (const btRigidBody* b : free_bodies) {
      if (!Finite(*b)) flag(&unstable, name(b) + " has a non-finite state");
      if (speed(b) > p.max_body_speed) {
        // Flung by a crash of the approaching gripper, or the physics blowing up.
        flag(in_approach() ? &blocked : &unstable,
             name(b) + " moves at " + std::to_string(speed(b)) + " m/s");
      }
    }
    double deepest = 0;
    const btPersistentManifold* deepest_manifold = nullptr;  // named only when reported
    for (int i = 0; i < w.dispatcher.getNumManifolds(); ++i) {
      const btPersistentManifold* m = w.dispatcher.getManifoldByIndexInternal(i);
      const bool gripper0 =
          m->getBody0() == w.base || m->getBody0() == w.jaws[0] || m->getBody0() == w.jaws[1];
      const bool gripper1 =
          m->getBody1() == w.base || m->getBody1() == w.jaws[0] || m->getBody1() == w.jaws[1];
      const bool fixed0 = std::count(w.fixed.begin(), w.fixed.end(), m->getBody0()) > 0;
      const bool fixed1 = std::count(w.fixed.begin(), w.fixed.end(), m->getBody1()) > 0;
      for (int k = 0; k < m->getNumContacts(); ++k) {
        const double d = m->getContactPoint(k).getDistance();
        if (d < deepest) {
          deepest = d;
          deepest_manifold = m;
        }
        if (d < 0 && ((gripper0 && fixed1) || (gripper1 && fixed0))) {
          flag(&hit_fixed,
               name(gripper0 ? m->getBody0() : m->getBody1()) + " touches a fixed obstacle");
        }
      }
    }
    // A jaw slamming onto an edge as the part slips out can overshoot for a step; a
    // penetration the solver cannot undo within penetration_time is a blow-up.
    deep_steps = deepest < -p.max_penetration ? deep_steps + 1 : 0;
    // A crash shows in the contacts a few steps after the base stops: count those steps
    // as the approach's. The scene starts at rest, so neighbours pressed into something
    // are always the gripper's doing, whatever the phase: a jam, too.
    if (deep_steps == 1) {
      deep_is_jam = in_approach() || is_neighbour(deepest_manifold->getBody0()) ||
                    is_neighbour(deepest_manifold->getBody1());
    }
    if (deep_steps >= deep_limit) {
      // A jam is the kinematic gripper driving into a body it cannot push out of the way:
      // an obstacle in its path, not a failure of the physics.
      flag(deep_is_jam ? &blocked : &unstable,
           "penetration of " + std::to_string(-deepest * 1000) + " mm between " +
               name(deepest_manifold->getBody0()) + " and " + name(deepest_manifold->getBody1()) +
               " for " + std::to_string(deep_limit) + " steps");
    }
    return !unstable && !hit_fixed && !blocked;
  };
  auto finish = [&](Outcome outcome, FailureReason reason) {
    rec.outcome = outcome;
    rec.reason = reason;
    out.simulated_time = out.steps * dt;
    out.X_WO_end = FromBt(w.object->getWorldTransform()) * m_.object.X_OP.inverse();
    return out;
  };
  auto stopped = [&]() -> std::optional<EpisodeOutcome> {
    if (unstable) return finish(Outcome::kUnstable, FailureReason::kUnstable);
    if (hit_fixed) return finish(Outcome::kFailure, FailureReason::kFixedCollision);
    if (blocked) return finish(Outcome::kFailure, FailureReason::kBlocked);
    // Out of time: the part never came to rest in the jaws.
    if (out.steps >= max_steps) return finish(Outcome::kFailure, FailureReason::kSlipped);
    return std::nullopt;
  };

  // The jaw-part contacts, in the object frame O, gathered over the last steps of the hold:
  // a manifold keeps at most four points and cycles them, so one step shows only part of
  // a patch.
  std::vector<Contact> patches[2];
  auto gather_patches = [&] {
    const Eigen::Isometry3d X_OW =
        (FromBt(w.object->getWorldTransform()) * m_.object.X_OP.inverse()).inverse();
    for (int j = 0; j < 2; ++j) {
      for_each_touch(w.object, w.jaws[j], [&](const btManifoldPoint& c, bool object_first) {
        // normalWorldOnB points from B to A: into the object when the object is A.
        const Eigen::Vector3d n_W =
            object_first ? FromBt(c.m_normalWorldOnB) : -FromBt(c.m_normalWorldOnB);
        const Eigen::Vector3d p_W =
            FromBt(object_first ? c.getPositionWorldOnA() : c.getPositionWorldOnB());
        patches[j].push_back(
            {X_OW * p_W, (X_OW.linear() * n_W).normalized(), c.m_combinedFriction});
      });
    }
  };

  // Approach with the jaws held open.
  for (int i = 1; i <= approach_steps; ++i) {
    // The jaws cannot turn by themselves (no rotational freedom): on a turning path they
    // turn with the base, at its angular velocity.
    const Eigen::AngleAxisd turn(approach_poses[i].linear() *
                                 approach_poses[i - 1].linear().transpose());
    for (btRigidBody* jaw : w.jaws) jaw->setAngularVelocity(ToBt(turn.angle() / dt * turn.axis()));
    if (!step(approach_poses[i], 0.0)) return *stopped();
  }
  for (btRigidBody* jaw : w.jaws) jaw->setAngularVelocity(btVector3(0, 0, 0));
  // Close until the jaws stall.
  phase = "closing";
  const int close_steps = static_cast<int>(std::ceil(p.close_timeout / dt));
  int still = 0;
  double last_sum = HalfOpening(*w.sliders[0]) + HalfOpening(*w.sliders[1]);
  for (int i = 0; i < close_steps && still <= rest_steps; ++i) {
    if (!step(X_WG, -g.max_speed)) return *stopped();
    const double sum = HalfOpening(*w.sliders[0]) + HalfOpening(*w.sliders[1]);
    const double rate = std::abs(sum - last_sum) / dt;
    last_sum = sum;
    // Not stalled before the jaws have had the time to get going.
    still = (i > rest_steps && rate < p.rest_speed) ? still + 1 : 0;
  }
  if (!touches(w.jaws[0], w.object) || !touches(w.jaws[1], w.object)) {
    return finish(Outcome::kFailure, FailureReason::kMissed);
  }
  // Squeeze until the part rests, then a while longer.
  phase = "squeeze";
  still = 0;
  int settle_steps = static_cast<int>(std::ceil(p.settle_time / dt));
  while (settle_steps > 0) {
    if (!step(X_WG, -g.max_speed)) return *stopped();
    if (still > rest_steps) {
      --settle_steps;
    } else {
      still = speed(w.object) < p.rest_speed ? still + 1 : 0;
    }
    if (auto s = stopped()) return *s;
  }
  // Lift along world +z, then hold (and shake).
  phase = "lift";
  const Eigen::Isometry3d X_GO_start = X_WG.inverse() * FromBt(w.object->getWorldTransform());
  const int lift_steps =
      std::max(1, static_cast<int>(std::ceil(p.lift_height / p.lift_speed / dt)));
  Eigen::Isometry3d X_WGt = X_WG;
  for (int i = 1; i <= lift_steps; ++i) {
    X_WGt = Eigen::Translation3d(Eigen::Vector3d(0, 0, p.lift_height * i / lift_steps)) * X_WG;
    if (!step(X_WGt, -g.max_speed)) return *stopped();
    if (auto s = stopped()) return *s;
  }
  const Eigen::Isometry3d X_WGlift = X_WGt;
  phase = "hold";
  const int hold_steps = static_cast<int>(std::ceil(p.hold_time / dt));
  const int patch_steps = p.Steps(p.patch_time);
  for (int i = 1; i <= hold_steps; ++i) {
    X_WGt = X_WGlift;
    if (p.shake) {
      // Along world x about the lifted pose: a pick-and-place transfer's jolts.
      const double t = i * dt;
      const double x = p.shake_amplitude * std::sin(2 * M_PI * p.shake_frequency * t);
      X_WGt = Eigen::Translation3d(Eigen::Vector3d(x, 0, 0)) * X_WGlift;
    }
    if (!step(X_WGt, -g.max_speed)) return *stopped();
    if (auto s = stopped()) return *s;
    if (i > hold_steps - patch_steps) gather_patches();
  }

  // --- Verdict. ------------------------------------------------------------------------
  const Eigen::Isometry3d X_WP = FromBt(w.object->getWorldTransform());
  const Eigen::Isometry3d X_GO_end = X_WGt.inverse() * X_WP;
  rec.slip = (X_GO_end.translation() - X_GO_start.translation()).norm();
  for (size_t i = 0; i < w.neighbours.size(); ++i) {
    const Eigen::Isometry3d X_end = FromBt(w.neighbours[i]->getWorldTransform());
    rec.interference +=
        m_.thresholds.translation_weight * (X_end.translation() - X_WN0[i].translation()).norm() +
        m_.thresholds.rotation_weight *
            RotationAngle(X_WN0[i].linear().transpose() * X_end.linear());
  }
  const bool held = touches(w.jaws[0], w.object) && touches(w.jaws[1], w.object);
  for (int j = 0; j < 2; ++j) {
    for (const Contact& c : Spread(patches[j])) out.contacts.push_back(c);
  }
  if (!held) return finish(Outcome::kFailure, FailureReason::kDropped);
  if (rec.slip >= p.slip_limit) return finish(Outcome::kFailure, FailureReason::kSlipped);
  if (rec.interference > m_.thresholds.i_max) {
    return finish(Outcome::kInterference, FailureReason::kNone);
  }
  return finish(Outcome::kSuccess, FailureReason::kNone);
}

SimWorkspace::SimWorkspace(const SimModel& model) : impl_(std::make_unique<Impl>(model)) {}
SimWorkspace::~SimWorkspace() = default;
EpisodeOutcome SimWorkspace::Run(const GraspRecord& grasp,
                                 const std::vector<Eigen::Isometry3d>& approach) {
  return impl_->Run(grasp, approach);
}

}  // namespace ge::sim
