#include "ge/sim/grasp_sim.h"

#include <algorithm>
#include <filesystem>

#include "episode_phases.h"
#include "ge/core/geometry.h"
#include "ge/core/random.h"
#include "ge/metrics/wrench_quality.h"
#include "gtest/gtest.h"

namespace ge::sim {
namespace {

// A 40 x 40 x 60 mm box (1 kg) standing on a table (z = 0), approached from the top.
TaskSpec TableTask(double part_friction) {
  TaskSpec task;
  TriangleMesh box = MakeBoxMesh({0.04, 0.04, 0.06});
  Eigen::Isometry3d up = Eigen::Isometry3d::Identity();
  up.translation() = Eigen::Vector3d(0, 0, 0.03);
  box.Transform(up);  // base on z = 0 of the part frame
  task.object = MakeObjectModel("box", box, 1.0, part_friction);
  task.environment.planes.push_back({Eigen::Vector3d::UnitZ(), 0.0});
  return task;
}

// The same task on a scanned table: a 0.3 x 0.3 m slab of 5 mm voxels, 10 mm thick, its top
// at z = 0, each column's top and bottom moved by up to a voxel; under the part the top is
// never raised, so that the part starts at rest on it.
TaskSpec MapTableTask() {
  TaskSpec task = TableTask(0.5);
  task.environment.planes.clear();
  OccupancyMap& map = task.environment.map;
  map.resolution = 0.005;
  Rng rng(3, 0);
  for (int i = -30; i < 30; ++i) {
    for (int j = -30; j < 30; ++j) {
      const bool under_part = i >= -5 && i < 5 && j >= -5 && j < 5;
      const int bottom = -3 + static_cast<int>(rng.Next() % 3);
      const int top = std::min(static_cast<int>(rng.Next() % 3) - 1, under_part ? 0 : 1);
      for (int k = bottom; k < top; ++k) {
        map.cells.push_back({0.005 * (Eigen::Vector3d(i, j, k).array() + 0.5).matrix(), 0.005});
      }
    }
  }
  return task;
}

GripperDesign Flat(double friction, double force) {
  GripperDesign g;
  g.name = "flat";
  g.jaw.length = 0.1;
  g.jaw.width = 0.025;
  g.jaw.depth = 0.005;
  g.friction = friction;
  g.max_force = force;
  return g;
}

// Across the x faces, 40 mm wide, TCP 40 mm up the box, approach straight down.
GraspRecord TopGrasp() {
  GraspRecord grasp;
  grasp.id = 7;
  grasp.p_O1 = {0.02, 0, 0.04};
  grasp.p_O2 = {-0.02, 0, 0.04};
  grasp.n_O1 = {1, 0, 0};
  grasp.n_O2 = {-1, 0, 0};
  grasp.width = 0.04;
  grasp.X_OG.linear() << 0, 1, 0, 1, 0, 0, 0, 0, -1;  // x = y cross z, y = +x, z = down
  grasp.X_OG.translation() = Eigen::Vector3d(0, 0, 0.04);
  return grasp;
}

EpisodeOutcome Simulate(const TaskSpec& task, const GripperDesign& g) {
  const SimModel model(task, g, "");
  SimWorkspace ws(model);
  return ws.Run(TopGrasp());
}

TEST(GraspSimTest, FlatJawsLiftABoxFromTheTable) {
  const EpisodeOutcome out = Simulate(TableTask(0.5), Flat(0.5, 50));
  EXPECT_EQ(out.record.outcome, Outcome::kSuccess) << ToString(out.record.reason);
  EXPECT_LT(out.record.slip, 0.01);
  EXPECT_EQ(out.record.grasp_id, 7);
  // The record is the verdict on the stored figures; epsilon is left to metrics.
  EXPECT_TRUE(out.figures.held);
  EXPECT_FALSE(out.figures.missed || out.figures.out_of_time || out.figures.unstable);
  EXPECT_EQ(out.figures.slip, out.record.slip);
  EXPECT_FALSE(out.figures.epsilon.has_value());
  EXPECT_NEAR(out.X_WO_end.translation().z(), SimParams{}.lift_height, 0.01);
  EXPECT_GE(out.contacts.size(), 4u);
  EXPECT_LE(out.contacts.size(), 8u);  // at most four per jaw
  // The jaws' contacts lie on the box's x faces, pushing inwards.
  for (const Contact& c : out.contacts) {
    EXPECT_NEAR(std::abs(c.p.x()), 0.02, 0.003);
    EXPECT_NEAR(std::abs(c.n.x()), 1.0, 0.05);
    EXPECT_LT(c.n.x() * c.p.x(), 0);
    EXPECT_NEAR(c.mu, 0.5, 1e-6);
  }
}

// A planned approach: from 0.3 m up and 0.2 m aside, turned 30 degrees about the world
// x axis, through a waypoint above the box, down onto the grasp.
std::vector<Eigen::Isometry3d> TurningApproach(const Eigen::Isometry3d& X_WG) {
  Eigen::Isometry3d start = X_WG;
  start.linear() = Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitX()) * X_WG.linear();
  start.translation() += Eigen::Vector3d(0, 0.2, 0.3);
  const Eigen::Isometry3d above = Eigen::Translation3d(0, 0, 0.1) * X_WG;
  return {start, above, X_WG};
}

TEST(GraspSimTest, FollowsAGivenApproachPathAndStillLiftsTheBox) {
  const TaskSpec task = TableTask(0.5);
  const SimModel model(task, Flat(0.5, 50), "");
  SimWorkspace ws(model);
  const Eigen::Isometry3d X_WG = task.X_WO * TopGrasp().X_OG;
  const EpisodeOutcome turning = ws.Run(TopGrasp(), TurningApproach(X_WG));
  EXPECT_EQ(turning.record.outcome, Outcome::kSuccess) << turning.note;
  EXPECT_NEAR(turning.X_WO_end.translation().z(), SimParams{}.lift_height, 0.01);
  // The path is longer than the straight 0.3 m, so the approach takes more steps.
  const EpisodeOutcome straight = ws.Run(TopGrasp());
  EXPECT_EQ(straight.record.outcome, Outcome::kSuccess);
  const internal::WorkspaceShapes shapes(model.data());
  EXPECT_GT(internal::Episode(model.data(), shapes, TopGrasp(), TurningApproach(X_WG))
                .approach_poses.size(),
            internal::Episode(model.data(), shapes, TopGrasp(), {}).approach_poses.size());
  // The straight line given as a path is the default approach.
  const Eigen::Isometry3d X_WGpre =
      Eigen::Translation3d(0, 0, SimParams{}.approach_distance) * X_WG;
  const EpisodeOutcome given = ws.Run(TopGrasp(), {X_WGpre, X_WG});
  EXPECT_EQ(given.steps, straight.steps);
  EXPECT_EQ(given.X_WO_end.matrix(), straight.X_WO_end.matrix());
}

TEST(GraspSimTest, AnOccupancyMapTableHoldsThePartLikeAPlane) {
  const EpisodeOutcome plane = Simulate(TableTask(0.5), Flat(0.5, 50));
  const EpisodeOutcome map = Simulate(MapTableTask(), Flat(0.5, 50));
  EXPECT_EQ(map.record.outcome, Outcome::kSuccess) << map.note;
  EXPECT_NEAR(map.X_WO_end.translation().z(), SimParams{}.lift_height, 0.01);
  EXPECT_NEAR(map.record.slip, plane.record.slip, 0.002);
  EXPECT_NEAR(map.steps, plane.steps, 0.05 * plane.steps);  // rest comes a few steps apart
}

TEST(GraspSimTest, JawsDrivenIntoAMapTableHitAFixedObstacle) {
  GraspRecord low = TopGrasp();
  low.X_OG.translation().z() = 0.01;  // the fingertips 10 mm below the table top
  for (const TaskSpec& task : {TableTask(0.5), MapTableTask()}) {
    const SimModel model(task, Flat(0.5, 50), "");
    SimWorkspace ws(model);
    const EpisodeOutcome out = ws.Run(low);
    EXPECT_EQ(out.record.reason, FailureReason::kFixedCollision) << out.note;
    EXPECT_TRUE(out.figures.hit_fixed);
    EXPECT_FALSE(out.figures.held);  // stopped before the hold
    EXPECT_NE(out.note.find("touches a fixed obstacle"), std::string::npos) << out.note;
  }
}

TEST(GraspSimTest, FrictionlessJawsDropThePart) {
  const EpisodeOutcome out = Simulate(TableTask(0.5), Flat(0.0, 50));
  EXPECT_EQ(out.record.outcome, Outcome::kFailure);
  EXPECT_TRUE(out.record.reason == FailureReason::kDropped ||
              out.record.reason == FailureReason::kSlipped)
      << ToString(out.record.reason);
}

TEST(GraspSimTest, HalfANewtonCannotHoldOneKilogram) {
  const EpisodeOutcome out = Simulate(TableTask(0.5), Flat(0.5, 0.5));
  EXPECT_EQ(out.record.outcome, Outcome::kFailure);
}

}  // namespace
}  // namespace ge::sim

namespace ge::sim {
namespace {

// The flat jaw's face meets each x face of the box over y in [-12.5, 12.5] mm and z in
// [20, 60] mm: the analytic grasp is that patch's four corners on both sides. The
// simulated contacts are a subset of that patch, so their epsilon may not exceed it, and
// must come within 10 % of it.
TEST(GraspSimTest, EpsilonFromSimulatedContactsMatchesTheAnalyticPatch) {
  const TaskSpec task = TableTask(0.5);
  const EpisodeOutcome out = Simulate(task, Flat(0.5, 50));
  ASSERT_EQ(out.record.outcome, Outcome::kSuccess);
  std::vector<Contact> analytic;
  for (double side : {1.0, -1.0}) {
    for (double y : {-0.0125, 0.0125}) {
      for (double z : {0.02, 0.06}) {
        analytic.push_back({{0.02 * side, y, z}, {-side, 0, 0}, 0.5});
      }
    }
  }
  const metrics::WrenchParams params{6};
  const Eigen::Vector3d& com = task.object.mass_properties.com;
  const double r = task.object.torque_radius;
  const double expected = metrics::FerrariCannyEpsilon(analytic, com, r, params);
  const double simulated = metrics::FerrariCannyEpsilon(out.contacts, com, r, params);
  ASSERT_GT(expected, 0);
  EXPECT_LE(simulated, 1.02 * expected);
  EXPECT_GE(simulated, 0.9 * expected);
  std::printf("epsilon: simulated %.4f, analytic %.4f (%+.1f %%)\n", simulated, expected,
              100 * (simulated / expected - 1));
}

TEST(GraspSimTest, SameGraspSameOutcomeWhateverRanBefore) {
  const TaskSpec task = TableTask(0.5);
  const SimModel model(task, Flat(0.5, 50), "");
  SimWorkspace fresh(model), used(model);
  GraspRecord other = TopGrasp();
  other.X_OG.translation().z() = 0.05;
  used.Run(other);
  const EpisodeOutcome a = fresh.Run(TopGrasp());
  const EpisodeOutcome b = used.Run(TopGrasp());
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.record.slip, b.record.slip);
  EXPECT_TRUE(a.X_WO_end.isApprox(b.X_WO_end, 0));
}

}  // namespace
}  // namespace ge::sim
