#include "episode_phases.h"

#include <cmath>
#include <limits>

#include "bullet_shapes.h"
#include "ge/core/geometry.h"
#include "ge/core/gripper.h"
#include "ge/metrics/wrench_quality.h"
#include "gtest/gtest.h"
#include "table_scene.h"

namespace ge::sim::internal {
namespace {

using scenes::Flat;
using scenes::TableTask;
using scenes::TopGrasp;

// A 20 mm cube of `mass` (kg) with its centre at p_W.
Neighbour Cube(const Eigen::Vector3d& p_W, double mass) {
  Neighbour n;
  n.object = MakeObjectModel("cube", MakeBoxMesh({0.02, 0.02, 0.02}), mass, 0.5);
  n.X_WN.translation() = p_W;
  return n;
}

// Moves neighbour i by p (m, world frame) and turns it by R about its centre of mass.
void Displace(EpisodeWorld* w, size_t i, const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  Eigen::Isometry3d X = w->X_WN0[i];
  X.linear() = R * X.linear();
  X.translation() += p;
  w->neighbours[i]->setWorldTransform(ToBt(X));
}

// Interference is translation_weight per metre plus rotation_weight per radian, summed over
// the neighbours: one pushed 50 mm (30, 40, 0) and turned 0.3 rad about (1, 2, 2) / 3, one
// lifted 20 mm and turned a quarter turn about z, one left alone.
TEST(MeasureTest, InterferenceSumsEachNeighboursWeightedMotion) {
  TaskSpec task = TableTask(0.5);
  for (const double x : {0.1, -0.1, 0.0}) task.neighbours.push_back(Cube({x, 0.1, 0.01}, 0.1));
  task.thresholds.translation_weight = 2;  // per m
  task.thresholds.rotation_weight = 0.5;   // per rad
  const SimModel model(task, Flat(0.5, 50), "");
  const WorkspaceShapes shapes(model.data());
  {
    Episode still(model.data(), shapes, TopGrasp(), {});
    Measure(&still);
    // Before any step only the float rounding of the start poses shows.
    EXPECT_NEAR(still.figures.interference, 0, 1e-6);
  }
  Episode e(model.data(), shapes, TopGrasp(), {});
  Displace(&e.world, 0, {0.03, 0.04, 0},
           Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 2) / 3).toRotationMatrix());
  Displace(&e.world, 1, {0, 0, 0.02},
           Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix());
  Measure(&e);
  // Bullet keeps poses in floats: 1e-6 is some ten of their roundings at these sizes.
  EXPECT_NEAR(e.figures.interference, 2 * (0.05 + 0.02) + 0.5 * (0.3 + M_PI / 2), 1e-6);
}

// A neighbour the gripper never touches has no interference over a whole episode, even one
// placed by hand 5 mm above the table: the scene settles before the episode starts, and the
// start poses are the settled ones (before, a cube's 1 mm sink into its collision margin
// during the episode read as 0.001 of interference, and with i_max 0 every success failed).
TEST(MeasureTest, AnUntouchedNeighbourDoesNotInterfere) {
  TaskSpec task = TableTask(0.5);
  task.neighbours.push_back(Cube({0.1, 0.1, 0.01}, 0.1));    // on the table
  task.neighbours.push_back(Cube({-0.1, 0.1, 0.015}, 0.1));  // 5 mm above it
  task.thresholds.i_max = 0;
  const SimModel model(task, Flat(0.5, 50), "");
  // Fallen 5 mm, less the margin it rests on; the cube on the table sinks by far less.
  EXPECT_EQ(model.SettlingReport(),
            "at rest after 0.18 s; the part moved 1.0 mm, 0.0 deg; of 2 neighbours, the most one "
            "moved 4.0 mm, 0.0 deg");
  const WorkspaceShapes shapes(model.data());
  Episode e(model.data(), shapes, TopGrasp(), {});
  ASSERT_TRUE(Approach(&e) && Close(&e) && Squeeze(&e) && Lift(&e) && Hold(&e)) << e.monitor.note();
  Measure(&e);
  // Exactly: what the cubes creep on contacts made afresh in the episode's world (some 10 um)
  // is under the 0.1 mm and 0.1 deg at which a body counts as moved.
  EXPECT_EQ(e.figures.interference, 0);
  EXPECT_EQ(Finish(&e).record.outcome, Outcome::kSuccess);
}

// A 50 g lid lying on the box is carried up with it by lift_height: interference without any
// contact between the gripper and a neighbour. Counted by translation only (how far the lid
// turns as it settles after the lift's jolt, some 0.05 rad, is no figure to predict), it is
// that height, within the part's slip and the lid's settling: a few mm.
TaskSpec LidTask() {
  TaskSpec task = TableTask(0.5);
  Neighbour lid;
  lid.object = MakeObjectModel("lid", MakeBoxMesh({0.02, 0.02, 0.01}), 0.05, 0.5);
  lid.X_WN.translation() = Eigen::Vector3d(0, 0, 0.065);  // on the box's top at 60 mm
  task.neighbours.push_back(lid);
  task.thresholds.rotation_weight = 0;
  return task;
}

EpisodeOutcome RunLid(const TaskSpec& task, Eigen::Isometry3d* X_WN_end) {
  const SimModel model(task, Flat(0.5, 50), "");
  const WorkspaceShapes shapes(model.data());
  Episode e(model.data(), shapes, TopGrasp(), {});
  if (Approach(&e) && Close(&e) && Squeeze(&e) && Lift(&e) && Hold(&e)) Measure(&e);
  *X_WN_end = FromBt(e.world.neighbours[0]->getWorldTransform()) *
              model.data().neighbours[0].X_OP.inverse();
  return Finish(&e);
}

TEST(MeasureTest, ALidCarriedUpWithThePartIsInterference) {
  TaskSpec task = LidTask();
  const double lift = task.simulation.lift_height;
  task.thresholds.i_max = lift / 2;
  Eigen::Isometry3d X_WN_end;
  const EpisodeOutcome out = RunLid(task, &X_WN_end);
  EXPECT_NEAR(X_WN_end.translation().z(), 0.065 + lift, 0.005);
  EXPECT_NEAR(out.record.interference, lift, 0.005);
  EXPECT_EQ(out.record.interference, out.figures.interference);
  EXPECT_EQ(out.record.outcome, Outcome::kInterference) << out.note;
  EXPECT_EQ(out.record.reason, FailureReason::kNone);
  // A grasp too weak fails whatever it did to the neighbours.
  EpisodeFigures figures = out.figures;
  figures.epsilon = metrics::FerrariCannyEpsilon(out.contacts, task.object.mass_properties.com,
                                                 task.object.torque_radius, {6});
  Thresholds strict = task.thresholds;
  strict.w_min = 2 * *figures.epsilon;
  const EpisodeVerdict weak = Verdict(figures, strict, task.simulation.slip_limit);
  EXPECT_EQ(weak.outcome, Outcome::kFailure);
  EXPECT_EQ(weak.reason, FailureReason::kLowWrench);
}

// i_max is the most interference a success may have: the same episode (the simulation is
// deterministic) succeeds with i_max at its interference and interferes just below it.
TEST(MeasureTest, IMaxSplitsInterferenceFromSuccessAtTheLimit) {
  TaskSpec task = LidTask();
  Eigen::Isometry3d X_WN_end;
  const double interference = RunLid(task, &X_WN_end).record.interference;
  ASSERT_GT(interference, 0);
  task.thresholds.i_max = interference;
  EXPECT_EQ(RunLid(task, &X_WN_end).record.outcome, Outcome::kSuccess);
  task.thresholds.i_max = std::nextafter(interference, 0.0);
  EXPECT_EQ(RunLid(task, &X_WN_end).record.outcome, Outcome::kInterference);
}

// In a pile, a neighbour sleeps (fixed, no mass) until a body that may touch it stirs: the
// part once it has moved by 1 mm, whose box overlaps the cube beside it, then the gripper,
// whose box comes over the far cube. Before that, steps wake nothing; and a woken cube
// sleeps again once it and the part have been still for 0.25 s.
TEST(SleepTest, APilesPartsSleepUntilAMovedPartOrTheGripperComesNear) {
  TaskSpec task = TableTask(0.5);
  task.neighbours.push_back(Cube({0, 0.031, 0.01}, 0.1));  // 1 mm beside the part
  task.neighbours.push_back(Cube({0.1, 0.1, 0.01}, 0.1));  // far from it
  const SimModel model(task, Flat(0.5, 50), "");
  SimModel::Data pile = model.data();
  pile.pile = true;
  const WorkspaceShapes shapes(pile);
  EpisodeWorld w(pile, shapes, Eigen::Translation3d(0, 0, 0.3) * TopGrasp().X_OG, 0.06);
  const Eigen::Isometry3d X_WG_far = Eigen::Translation3d(0, 0, 0.3) * TopGrasp().X_OG;
  for (int k = 0; k < 10; ++k) w.Step(X_WG_far, 0, pile.params.time_step);
  EXPECT_EQ(w.Sleeping(), 2);
  EXPECT_EQ(w.neighbours[0]->getInvMass(), 0);

  btTransform X = w.object->getWorldTransform();
  X.getOrigin() += btVector3(0.002, 0, 0);
  w.object->setWorldTransform(X);
  w.Step(X_WG_far, 0, pile.params.time_step);
  EXPECT_EQ(w.Sleeping(), 1);
  EXPECT_FLOAT_EQ(w.neighbours[0]->getInvMass(), 10);  // 0.1 kg, its own again
  EXPECT_EQ(w.neighbours[1]->getInvMass(), 0);
  // Once the part and the woken cube have been still for 0.25 s, the cube sleeps again.
  const int window = pile.params.Steps(0.25);
  for (int k = 1; k < window; ++k) w.Step(X_WG_far, 0, pile.params.time_step);
  EXPECT_EQ(w.Sleeping(), 1);
  w.Step(X_WG_far, 0, pile.params.time_step);
  EXPECT_EQ(w.Sleeping(), 2);
  EXPECT_EQ(w.neighbours[0]->getInvMass(), 0);
  EXPECT_EQ(w.neighbours[0]->getLinearVelocity().length(), 0);

  // The base moved onto the far cube (a kinematic body goes where it is told at once) wakes
  // it, and not the cube beside the part, which nothing stirring comes near now.
  w.Step(Eigen::Translation3d(0.1, 0.1, 0.01) * X_GBase(pile.gripper).inverse(), 0,
         pile.params.time_step);
  EXPECT_EQ(w.Sleeping(), 1);
  EXPECT_FLOAT_EQ(w.neighbours[1]->getInvMass(), 10);
  // Asleep or not, a pile's parts are measured from their start: the far cube has not moved.
  EXPECT_LT((FromBt(w.neighbours[1]->getWorldTransform()).translation() - w.X_WN0[1].translation())
                .norm(),
            1e-4);
}

}  // namespace
}  // namespace ge::sim::internal
