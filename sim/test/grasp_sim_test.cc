#include "ge/sim/grasp_sim.h"

#include <algorithm>
#include <filesystem>

#include "episode_phases.h"
#include "ge/core/geometry.h"
#include "ge/core/random.h"
#include "ge/metrics/wrench_quality.h"
#include "gtest/gtest.h"
#include "table_scene.h"

namespace ge::sim {
namespace {

using scenes::Flat;
using scenes::TableTask;
using scenes::TopGrasp;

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

EpisodeOutcome Simulate(const TaskSpec& task, const GripperDesign& g,
                        const GraspRecord& grasp = TopGrasp()) {
  const SimModel model(task, g, "");
  SimWorkspace ws(model);
  return ws.Run(grasp);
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

TEST(GraspSimTest, ARecordedEpisodeEndsAsTheUnrecordedOneAndItsFramesFollowTheBodies) {
  const TaskSpec task = TableTask(0.5);
  const SimModel model(task, Flat(0.5, 50), "");
  SimWorkspace ws(model);
  const EpisodeOutcome plain = ws.Run(TopGrasp());
  EpisodeTrajectory trajectory;
  const EpisodeOutcome recorded = ws.Run(TopGrasp(), {}, &trajectory);
  // Recording only reads the bodies: the same steps and the same end, bit for bit.
  EXPECT_EQ(recorded.steps, plain.steps);
  EXPECT_TRUE(recorded.X_WO_end.isApprox(plain.X_WO_end, 0));
  ASSERT_EQ(trajectory.bodies.size(), 4u);  // part, gripper, two jaws; no neighbours
  EXPECT_EQ(trajectory.bodies[1], "gripper");
  ASSERT_EQ(trajectory.frames.size(), trajectory.times.size());
  // A frame every kTrajectoryInterval, the first at the start and the last at the end.
  EXPECT_EQ(trajectory.times.front(), 0);
  EXPECT_NEAR(trajectory.times.back(), recorded.simulated_time, 1e-9);
  EXPECT_NEAR(static_cast<double>(trajectory.frames.size()),
              recorded.simulated_time / kTrajectoryInterval, 2);
  for (const std::vector<Eigen::Isometry3d>& frame : trajectory.frames) ASSERT_EQ(frame.size(), 4u);
  // The part starts on the table where the task puts it and ends where the episode says.
  EXPECT_LT((trajectory.frames.front()[0].translation() - task.X_WO.translation()).norm(), 1e-3);
  EXPECT_TRUE(trajectory.frames.back()[0].isApprox(recorded.X_WO_end, 1e-9));
  // The jaws stay on the gripper's closing axis (their sliders give by a tenth of a mm under
  // the squeeze), one on each side of the TCP.
  const Eigen::Isometry3d& X_WG = trajectory.frames.back()[1];
  const Eigen::Vector3d jaw1 = X_WG.inverse() * trajectory.frames.back()[2].translation();
  const Eigen::Vector3d jaw2 = X_WG.inverse() * trajectory.frames.back()[3].translation();
  EXPECT_NEAR(jaw1.x(), 0, 1e-3);
  EXPECT_GT(jaw1.y(), 0);
  EXPECT_LT(jaw2.y(), 0);
  // It was lifted: the gripper ends lift_height above where it closed.
  EXPECT_NEAR(X_WG.translation().z() - (model.data().X_WO * TopGrasp().X_OG).translation().z(),
              SimParams{}.lift_height, 1e-3);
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

// Coulomb: two jaws squeezing with F each hold at most 2 mu F, so the 1 kg box with
// mu = 0.4 hangs only above F = m g / (2 mu) = 12.3 N; while the lift speeds up at a, only
// above m (g + a) / (2 mu) = 13.8 N. Between the two, a rigid part lags behind the jaws at
// (g + a) - 2 mu F / m while they speed up, then catches up at 2 mu F / m - g.
constexpr double kBoxMass = 1.0;   // kg, TableTask's box
constexpr double kGravity = 9.81;  // m/s^2
constexpr double kBoxMu = 0.4;

// The rigid part's slip (m) on a lift that reaches speed v at acceleration a.
double LiftStartSlip(double force, double a) {
  const double v = SimParams{}.lift_speed;
  const double grip = 2 * kBoxMu * force / kBoxMass;  // the most friction can accelerate it
  const double lag = kGravity + a - grip;             // while the jaws speed up
  if (lag <= 0) return 0;
  const double catch_up = grip - kGravity;  // afterwards
  const double t = v / a;
  const double slip_speed = lag * t;
  return lag * t * t / 2 + slip_speed * slip_speed / (2 * catch_up);
}

TEST(GraspSimTest, BelowTheFrictionLimitTheBoxIsDroppedOrSlipped) {
  ASSERT_LT(12.0, kBoxMass * kGravity / (2 * kBoxMu));
  for (const double force : {7.0, 10.0, 12.0}) {
    SCOPED_TRACE("force " + std::to_string(force) + " N");
    const EpisodeOutcome out = Simulate(TableTask(kBoxMu), Flat(kBoxMu, force));
    EXPECT_EQ(out.record.outcome, Outcome::kFailure);
    EXPECT_TRUE(out.record.reason == FailureReason::kDropped ||
                out.record.reason == FailureReason::kSlipped)
        << ToString(out.record.reason) << " " << out.note;
  }
}

// A lift that jumps to full speed makes a rigid part lag v^2 / (2 (2 mu F / m - g)) behind
// the jaws: 4.6, 3.2 and 2.4 mm at 18, 20 and 22 N. The box slips some 20 % less (the jaws'
// contacts give; Bullet's friction is a pyramid, a little stronger than the cone off its
// axes). Nearer the limit the box also turns about the grasp axis as it slips, and the
// rigid figure no longer holds: at 13 N on the default lift it holds with 6 mm of slip.
TEST(GraspSimTest, ALiftThatJumpsToFullSpeedSlipsTheBoxAsFarAsCoulombSays) {
  TaskSpec task = TableTask(kBoxMu);
  task.simulation.lift_acceleration = 1e6;
  for (const double force : {18.0, 20.0, 22.0}) {
    SCOPED_TRACE("force " + std::to_string(force) + " N");
    const EpisodeOutcome out = Simulate(task, Flat(kBoxMu, force));
    const double expected = LiftStartSlip(force, task.simulation.lift_acceleration);
    EXPECT_NEAR(out.record.slip, expected, 0.3 * expected) << out.note;
    EXPECT_EQ(out.record.outcome, Outcome::kSuccess) << out.note;
  }
}

// Above m (g + a) / (2 mu) = 13.8 N the box holds at every force, and a rigid part would not
// slip at all: what slips is the give of the contacts, under a millimetre. (Before the jaws'
// contacts came from the separating-axis test, the box fell at 14, 15 and 30 N.)
TEST(GraspSimTest, AboveTheFrictionLimitTheBoxHolds) {
  for (const double force : {14.0, 16.0, 20.0, 25.0, 30.0, 40.0}) {
    SCOPED_TRACE("force " + std::to_string(force) + " N");
    ASSERT_EQ(LiftStartSlip(force, SimParams{}.lift_acceleration), 0);
    const EpisodeOutcome out = Simulate(TableTask(kBoxMu), Flat(kBoxMu, force));
    EXPECT_EQ(out.record.outcome, Outcome::kSuccess) << ToString(out.record.reason) << out.note;
    EXPECT_LE(out.record.slip, 0.001);
  }
}

// 100 mm beside the box the jaws close on nothing: missed, and the box still stands.
TEST(GraspSimTest, JawsClosingBesideThePartMissIt) {
  GraspRecord aside = TopGrasp();
  aside.X_OG.translation().y() = 0.1;
  const EpisodeOutcome out = Simulate(TableTask(0.5), Flat(0.5, 50), aside);
  EXPECT_EQ(out.record.outcome, Outcome::kFailure);
  EXPECT_EQ(out.record.reason, FailureReason::kMissed) << out.note;
  EXPECT_TRUE(out.figures.missed);
  EXPECT_FALSE(out.figures.held);
  EXPECT_EQ(out.note, "");                                // a verdict, not a stop by the watchdog
  EXPECT_NEAR(out.X_WO_end.translation().z(), 0, 0.002);  // within Bullet's margin
}

// Opened for a 20 mm part (plus the 10 mm clearance), the jaws come down on the 40 mm
// box's top; standing on the table, the box cannot give way: the approach jams.
TEST(GraspSimTest, JawsOpenedTooNarrowAreBlockedByThePartsTop) {
  GraspRecord narrow = TopGrasp();
  narrow.width = 0.02;
  const EpisodeOutcome out = Simulate(TableTask(0.5), Flat(0.5, 50), narrow);
  EXPECT_EQ(out.record.outcome, Outcome::kFailure);
  EXPECT_EQ(out.record.reason, FailureReason::kBlocked) << out.note;
  EXPECT_TRUE(out.figures.blocked);
  EXPECT_FALSE(out.figures.unstable || out.figures.hit_fixed);
  EXPECT_NE(out.note.find("during the approach"), std::string::npos) << out.note;
}

// A part whose inertia is not a number has a non-finite state from the first step: the
// physics has blown up, and the episode stops there.
TEST(GraspSimTest, ANonFiniteStateIsUnstable) {
  TaskSpec task = TableTask(0.5);
  task.object.mass_properties.inertia(0, 0) = std::nan("");
  const EpisodeOutcome out = Simulate(task, Flat(0.5, 50));
  EXPECT_EQ(out.record.outcome, Outcome::kUnstable);
  EXPECT_EQ(out.record.reason, FailureReason::kUnstable);
  EXPECT_EQ(out.steps, 1);
  EXPECT_NE(out.note.find("the part has a non-finite state"), std::string::npos) << out.note;
}

// A body faster than max_body_speed is a crash during the approach (blocked) and a blow-up
// after it (unstable). With max_body_speed 0.25 m/s: an approach at 0.5 m/s moves the jaws
// too fast at once; approaching and closing at 0.05 m/s are slow enough, and then the lift at
// 0.5 m/s carries the jaws and the part too fast.
TEST(GraspSimTest, TooFastIsACrashInTheApproachAndABlowUpAfterIt) {
  TaskSpec task = TableTask(0.5);
  SimParams& p = task.simulation;
  p.max_body_speed = 0.25;
  p.approach_distance = 0.05;
  p.lift_speed = 0.5;
  GripperDesign g = Flat(0.5, 50);
  g.max_speed = 0.05;
  p.approach_speed = 0.5;
  const EpisodeOutcome crash = Simulate(task, g);
  EXPECT_EQ(crash.record.reason, FailureReason::kBlocked) << crash.note;
  EXPECT_NE(crash.note.find(" m/s during the approach"), std::string::npos) << crash.note;
  p.approach_speed = 0.05;
  const EpisodeOutcome blow_up = Simulate(task, g);
  EXPECT_EQ(blow_up.record.outcome, Outcome::kUnstable) << blow_up.note;
  EXPECT_EQ(blow_up.record.reason, FailureReason::kUnstable);
  EXPECT_NE(blow_up.note.find(" m/s during the lift"), std::string::npos) << blow_up.note;
}

}  // namespace
}  // namespace ge::sim

namespace ge::sim {
namespace {

// The flat jaw's face meets each x face of the box over y in [-12.5, 12.5] mm and z from
// its fingertips at z_tip up to the box's top (60 mm): the analytic grasp is that patch's
// four corners on both sides.
std::vector<Contact> AnalyticPatch(double z_tip, double mu) {
  std::vector<Contact> analytic;
  for (double side : {1.0, -1.0}) {
    for (double y : {-0.0125, 0.0125}) {
      for (double z : {z_tip, 0.06}) analytic.push_back({{0.02 * side, y, z}, {-side, 0, 0}, mu});
    }
  }
  return analytic;
}

const metrics::WrenchParams kWrench{6};

double Epsilon(const TaskSpec& task, const std::vector<Contact>& contacts) {
  return metrics::FerrariCannyEpsilon(contacts, task.object.mass_properties.com,
                                      task.object.torque_radius, kWrench);
}

// The simulated contacts are a subset of the patch, so their epsilon may not exceed it,
// and must come within 10 % of it.
TEST(GraspSimTest, EpsilonFromSimulatedContactsMatchesTheAnalyticPatch) {
  const TaskSpec task = TableTask(0.5);
  const EpisodeOutcome out = Simulate(task, Flat(0.5, 50));
  ASSERT_EQ(out.record.outcome, Outcome::kSuccess);
  const double expected = Epsilon(task, AnalyticPatch(0.02, 0.5));
  const double simulated = Epsilon(task, out.contacts);
  ASSERT_GT(expected, 0);
  EXPECT_LE(simulated, 1.02 * expected);
  EXPECT_GE(simulated, 0.9 * expected);
  std::printf("epsilon: simulated %.4f, analytic %.4f (%+.1f %%)\n", simulated, expected,
              100 * (simulated / expected - 1));
}

// The evaluation's verdict once epsilon is known (pipeline: success and interference only).
EpisodeVerdict VerdictWithEpsilon(const TaskSpec& task, const EpisodeOutcome& out) {
  EpisodeFigures figures = out.figures;
  figures.epsilon = Epsilon(task, out.contacts);
  return Verdict(figures, task.thresholds, task.simulation.slip_limit);
}

// Gripped 10 mm below the top instead of 40 mm, the patch is a quarter as tall and resists
// torques about the jaws' axis less: with w_min between the two patches' epsilons, the
// deep grasp succeeds and the shallow one, held just as well, fails by low_wrench.
TEST(GraspSimTest, AShallowGraspBelowWMinIsALowWrenchFailure) {
  TaskSpec task = TableTask(0.5);
  const double deep = Epsilon(task, AnalyticPatch(0.02, 0.5));
  const double shallow = Epsilon(task, AnalyticPatch(0.05, 0.5));
  ASSERT_LT(1.5 * shallow, deep);
  task.thresholds.w_min = std::sqrt(deep * shallow);
  GraspRecord high = TopGrasp();
  high.X_OG.translation().z() = 0.07;  // fingertips at 50 mm
  const EpisodeOutcome deep_out = Simulate(task, Flat(0.5, 50));
  const EpisodeOutcome shallow_out = Simulate(task, Flat(0.5, 50), high);
  // The episode itself knows no epsilon: both succeed until it is known.
  ASSERT_EQ(deep_out.record.outcome, Outcome::kSuccess);
  ASSERT_EQ(shallow_out.record.outcome, Outcome::kSuccess);
  EXPECT_EQ(VerdictWithEpsilon(task, deep_out).outcome, Outcome::kSuccess);
  const EpisodeVerdict low = VerdictWithEpsilon(task, shallow_out);
  EXPECT_EQ(low.outcome, Outcome::kFailure);
  EXPECT_EQ(low.reason, FailureReason::kLowWrench);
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
