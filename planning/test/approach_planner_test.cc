#include "ge/planning/approach_planner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "ge/core/error.h"
#include "ge/core/geometry.h"
#include "ge/core/reference.h"

namespace ge::planning {
namespace {

using ::testing::HasSubstr;

constexpr double kConeTolerance = 1e-6;  // rad

// The table scene of nine cylinders (r 20 mm, h 100 mm) without the eight neighbours.
TaskSpec OpenTable() {
  TaskSpec task = ExampleTableTask(100);
  task.neighbours.clear();
  return task;
}

// A grasp from the top of the cylinder, the TCP `height` above its base, closing along
// (cos roll, sin roll, 0) of the object frame.
GraspRecord TopGrasp(double height, double roll) {
  GraspRecord g;
  g.width = 0.04;
  const Eigen::Vector3d z(0, 0, -1), y(std::cos(roll), std::sin(roll), 0);
  g.X_OG.linear() << y.cross(z), y, z;
  g.X_OG.translation() = Eigen::Vector3d(0, 0, height);
  return g;
}

// A plate above the part, offset along +x: the vertical approach hits it, one tilted
// towards -x passes beside it.
TaskSpec Overhang() {
  TaskSpec task = OpenTable();
  Box plate;
  plate.size = Eigen::Vector3d(0.14, 0.2, 0.01);
  plate.X_WB.translation() = Eigen::Vector3d(0.03, 0, 0.225);
  task.environment.boxes.push_back(plate);
  return task;
}

Eigen::Isometry3d GoalOf(const TaskSpec& task, const GraspRecord& g) { return task.X_WO * g.X_OG; }

Eigen::Isometry3d NominalStart(const TaskSpec& task, const GraspRecord& g) {
  const Eigen::Isometry3d X_WG = GoalOf(task, g);
  return Eigen::Translation3d(-task.simulation.approach_distance * X_WG.linear().col(2)) * X_WG;
}

PlannerParams Generous() {
  PlannerParams params;
  params.max_iterations = 50'000;  // far above the few hundred needed
  return params;
}

bool SamePath(const std::vector<Eigen::Isometry3d>& a, const std::vector<Eigen::Isometry3d>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].matrix() != b[i].matrix()) return false;
  }
  return true;
}

TEST(ApproachPlannerTest, OpenTableIsStraight) {
  const TaskSpec task = OpenTable();
  const ApproachPlanner planner(task, ReferenceGrippers()[0], PlannerParams{});
  const GraspRecord g = TopGrasp(0.08, 0.3);
  const PlanResult r = planner.Plan(g, 1);
  ASSERT_EQ(r.status, PlanStatus::kStraight) << r.message;
  ASSERT_EQ(r.path.size(), 2u);
  EXPECT_TRUE(r.path.front().isApprox(NominalStart(task, g)));
  EXPECT_EQ(r.path.back().matrix(), GoalOf(task, g).matrix());
  EXPECT_TRUE(planner.PathIsValid(g, r.path, 0.0005));
  EXPECT_GT(r.seconds, 0);
}

TEST(ApproachPlannerTest, OverhangIsPlannedInsideTheCone) {
  const TaskSpec task = Overhang();
  const ApproachPlanner planner(task, ReferenceGrippers()[0], Generous());
  const GraspRecord g = TopGrasp(0.08, M_PI / 2);
  // The scene is what it claims: the straight line is blocked.
  ASSERT_FALSE(planner.PathIsValid(g, {NominalStart(task, g), GoalOf(task, g)}, 0.002));

  const PlanResult r = planner.Plan(g, 3);
  ASSERT_EQ(r.status, PlanStatus::kPlanned) << r.message;
  ASSERT_GE(r.path.size(), 3u);
  for (const Eigen::Isometry3d& X : r.path) {
    EXPECT_LE(AngleBetween(X.linear().col(2), task.approach.direction),
              task.approach.cone_angle + kConeTolerance);
  }
  EXPECT_TRUE(planner.PathIsValid(g, r.path, 0.0005));
  EXPECT_EQ(r.path.back().matrix(), GoalOf(task, g).matrix());
  EXPECT_TRUE(r.path.front().isApprox(NominalStart(task, g)));
  EXPECT_TRUE(planner.PoseIsValid(g, r.path.front()));
}

// The poses the episode steps through along `path` (sim's ApproachPoses): per segment,
// ceil(length / step) equal steps of Interpolate, where a segment's length is the larger of
// its translation and its turn times `reach`, and its last pose is exactly the next vertex.
std::vector<Eigen::Isometry3d> EpisodePoses(const std::vector<Eigen::Isometry3d>& path, double step,
                                            double reach) {
  std::vector<Eigen::Isometry3d> poses{path.front()};
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Eigen::Isometry3d &a = path[k - 1], &b = path[k];
    const double length = std::max((b.translation() - a.translation()).norm(),
                                   RotationAngle(a.linear().transpose() * b.linear()) * reach);
    const int n = std::max(1, static_cast<int>(std::ceil(length / step)));
    for (int i = 1; i < n; ++i) poses.push_back(Interpolate(a, b, 1.0 * i / n));
    poses.push_back(b);
  }
  return poses;
}

// The cone binds the whole approach, not only the planner's vertices: the episode moves the
// gripper through the poses between them, at approach_speed * time_step per step, and
// returns the widest angle of their approach axes from the cone's axis.
double WidestEpisodeAngle(const TaskSpec& task, const GripperDesign& gripper, const PlanResult& r) {
  const double step = task.simulation.approach_speed * task.simulation.time_step;
  const std::vector<Eigen::Isometry3d> poses =
      EpisodePoses(r.path, step, gripper.JawLength() + gripper.tcp_offset);
  // A bent path is longer than the straight pre-approach distance: more steps than that.
  EXPECT_GT(static_cast<double>(poses.size()), task.simulation.approach_distance / step);
  double widest = 0;
  for (const Eigen::Isometry3d& X : poses) {
    widest = std::max(widest, AngleBetween(X.linear().col(2), task.approach.direction));
  }
  return widest;
}

TEST(ApproachPlannerTest, EveryPoseTheEpisodeStepsThroughIsInsideTheCone) {
  // The overhang's plate made 500 mm long towards +x, and a grasp tilted 44.5 deg towards
  // +x, half a degree inside the 45 deg cone: its straight approach crosses the plate, so
  // every path is planned and ends at the cone's edge, where a pose between two checked
  // ones is the likeliest to leave it.
  TaskSpec task = Overhang();
  Box& plate = task.environment.boxes.back();
  plate.size.x() = 0.5;
  plate.X_WB.translation().x() = 0.25 - 0.04;
  const GripperDesign gripper = ReferenceGrippers()[0];
  const ApproachPlanner planner(task, gripper, Generous());
  GraspRecord g = TopGrasp(0.08, M_PI / 2);
  const double tilt = task.approach.cone_angle - M_PI / 360;
  g.X_OG.linear() = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()) * g.X_OG.linear();
  ASSERT_FALSE(planner.PathIsValid(g, {NominalStart(task, g), GoalOf(task, g)}, 0.002));
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const PlanResult r = planner.Plan(g, seed);
    ASSERT_EQ(r.status, PlanStatus::kPlanned) << r.message;
    const double widest = WidestEpisodeAngle(task, gripper, r);
    EXPECT_GE(widest, tilt - 1e-12);  // the goal's own tilt
    EXPECT_LE(widest, task.approach.cone_angle + kConeTolerance);
  }
}

TEST(ApproachPlannerTest, OverhangAsAScannedMapIsPlannedAroundToo) {
  // The same plate as voxels of a scanned map (5 mm, 28 x 40 x 2).
  TaskSpec task = OpenTable();
  task.environment.map.resolution = 0.005;
  for (int i = 0; i < 28; ++i) {
    for (int j = 0; j < 40; ++j) {
      for (int k = 0; k < 2; ++k) {
        const Eigen::Vector3d centre =
            Eigen::Vector3d(-0.04, -0.1, 0.22) + 0.005 * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
        task.environment.map.cells.push_back({centre, 0.005});
      }
    }
  }
  const ApproachPlanner planner(task, ReferenceGrippers()[0], Generous());
  const GraspRecord g = TopGrasp(0.08, M_PI / 2);
  ASSERT_FALSE(planner.PathIsValid(g, {NominalStart(task, g), GoalOf(task, g)}, 0.002));
  const PlanResult r = planner.Plan(g, 3);
  ASSERT_EQ(r.status, PlanStatus::kPlanned) << r.message;
  EXPECT_TRUE(planner.PathIsValid(g, r.path, 0.0005));
  // A grasp with the base inside the plate is an invalid goal.
  const PlanResult in_plate = planner.Plan(TopGrasp(0.22 - 0.08 + 0.02, M_PI / 2), 3);
  EXPECT_EQ(in_plate.status, PlanStatus::kInvalidGoal) << in_plate.message;
}

TEST(ApproachPlannerTest, EnclosedPartHasNoPath) {
  TaskSpec task = OpenTable();
  // A closed box of six 10 mm walls, 400 mm wide and 250 mm high inside, around the part.
  auto wall = [&](const Eigen::Vector3d& size, const Eigen::Vector3d& centre) {
    Box b;
    b.size = size;
    b.X_WB.translation() = centre;
    task.environment.boxes.push_back(b);
  };
  wall({0.42, 0.42, 0.01}, {0, 0, -0.005});
  wall({0.42, 0.42, 0.01}, {0, 0, 0.255});
  wall({0.01, 0.42, 0.26}, {0.205, 0, 0.125});
  wall({0.01, 0.42, 0.26}, {-0.205, 0, 0.125});
  wall({0.42, 0.01, 0.26}, {0, 0.205, 0.125});
  wall({0.42, 0.01, 0.26}, {0, -0.205, 0.125});
  const ApproachPlanner planner(task, ReferenceGrippers()[0], PlannerParams{});
  const PlanResult r = planner.Plan(TopGrasp(0.08, 0), 1);
  EXPECT_EQ(r.status, PlanStatus::kNoPathInTime) << r.message;
  EXPECT_THAT(r.message, HasSubstr("no path"));
  EXPECT_THAT(r.message, HasSubstr("within 5000 iterations"));
  EXPECT_TRUE(r.path.empty());
}

TEST(ApproachPlannerTest, SameSeedSamePathOnAnyThread) {
  const TaskSpec task = Overhang();
  const ApproachPlanner planner(task, ReferenceGrippers()[0], Generous());
  const GraspRecord g = TopGrasp(0.08, M_PI / 2);
  const PlanResult first = planner.Plan(g, 11);
  ASSERT_EQ(first.status, PlanStatus::kPlanned) << first.message;
  EXPECT_TRUE(SamePath(first.path, planner.Plan(g, 11).path));

  PlanResult a, b;
  std::thread ta([&] { a = planner.Plan(g, 11); });
  std::thread tb([&] { b = planner.Plan(g, 11); });
  ta.join();
  tb.join();
  EXPECT_TRUE(SamePath(first.path, a.path));
  EXPECT_TRUE(SamePath(first.path, b.path));
}

TEST(ApproachPlannerTest, GoalInsideNeighbourIsInvalidGoal) {
  TaskSpec task = OpenTable();
  Neighbour n;
  n.object = task.object;
  n.X_WN.translation() = Eigen::Vector3d(0, 0.06, 0);  // through jaw 1 (y in 25..50 mm)
  task.neighbours.push_back(n);
  const ApproachPlanner planner(task, ReferenceGrippers()[0], PlannerParams{});
  const PlanResult r = planner.Plan(TopGrasp(0.08, M_PI / 2), 1);
  EXPECT_EQ(r.status, PlanStatus::kInvalidGoal);
  EXPECT_THAT(r.message, HasSubstr("collides"));
}

// The same goal, jaw 1 in the neighbour's top 20-30 mm: a push over the last 40 mm of the
// approach reaches it straight; over the last 10 mm the jaw meets the neighbour too early.
TEST(ApproachPlannerTest, AGoalInsideANeighbourIsReachedByPushingItOverThePushDepth) {
  TaskSpec task = OpenTable();
  Neighbour n;
  n.object = task.object;
  n.X_WN.translation() = Eigen::Vector3d(0, 0.06, 0);
  task.neighbours.push_back(n);
  PlannerParams params;
  params.push_depth = 0.04;
  const GraspRecord g = TopGrasp(0.08, M_PI / 2);
  const PlanResult pushed = ApproachPlanner(task, ReferenceGrippers()[0], params).Plan(g, 1);
  EXPECT_EQ(pushed.status, PlanStatus::kStraight) << pushed.message;
  params.push_depth = 0.01;
  const ApproachPlanner short_push(task, ReferenceGrippers()[0], params);
  EXPECT_TRUE(short_push.PoseIsValid(g, GoalOf(task, g)));
  EXPECT_FALSE(short_push.PathIsValid(g, {NominalStart(task, g), GoalOf(task, g)}, 0.002));
  const PlanResult blocked = short_push.Plan(g, 1);
  EXPECT_EQ(blocked.status, PlanStatus::kNoPathInTime) << blocked.message;
}

TEST(ApproachPlannerTest, GoalOutsideTheConeIsInvalidGoal) {
  const TaskSpec task = OpenTable();
  const ApproachPlanner planner(task, ReferenceGrippers()[0], PlannerParams{});
  GraspRecord g = TopGrasp(0.08, 0);
  g.X_OG.linear() = Eigen::AngleAxisd(M_PI / 3, Eigen::Vector3d::UnitY()) * g.X_OG.linear();
  const PlanResult r = planner.Plan(g, 1);
  EXPECT_EQ(r.status, PlanStatus::kInvalidGoal);
  EXPECT_THAT(r.message, HasSubstr("outside"));
}

// A part held up high and grasped from below: the nominal start is under the table.
TaskSpec FromBelow(double tcp_height) {
  TaskSpec task = OpenTable();
  task.approach.direction = Eigen::Vector3d::UnitZ();
  task.X_WO.translation() = Eigen::Vector3d(0, 0, tcp_height - 0.05);
  return task;
}

GraspRecord MidGraspFromBelow() {
  GraspRecord g;
  g.width = 0.04;
  g.X_OG.translation() = Eigen::Vector3d(0, 0, 0.05);  // G's +z is the object's +z
  return g;
}

TEST(ApproachPlannerTest, StartUnderTheTableMovesInsideTheCone) {
  const TaskSpec task = FromBelow(0.33);
  const ApproachPlanner planner(task, ReferenceGrippers()[0], Generous());
  const GraspRecord g = MidGraspFromBelow();
  ASSERT_FALSE(planner.PoseIsValid(g, NominalStart(task, g)));

  const PlanResult r = planner.Plan(g, 1);
  ASSERT_TRUE(r.status == PlanStatus::kStraight || r.status == PlanStatus::kPlanned) << r.message;
  EXPECT_THAT(r.message, HasSubstr("alternative start"));
  const Eigen::Isometry3d& X_start = r.path.front();
  EXPECT_TRUE(planner.PoseIsValid(g, X_start));
  EXPECT_NEAR((X_start.translation() - GoalOf(task, g).translation()).norm(),
              task.simulation.approach_distance, 1e-12);
  EXPECT_LE(AngleBetween(X_start.linear().col(2), task.approach.direction),
            task.approach.cone_angle + kConeTolerance);
  EXPECT_TRUE(planner.PathIsValid(g, r.path, 0.0005));
}

TEST(ApproachPlannerTest, NoStartAboveTheTableIsInvalidStart) {
  // Every start 300 mm back within 45 degrees lies below z = 0.2 - 0.3 cos(45 deg) < 0.
  const TaskSpec task = FromBelow(0.2);
  const ApproachPlanner planner(task, ReferenceGrippers()[0], PlannerParams{});
  const GraspRecord g = MidGraspFromBelow();
  ASSERT_TRUE(planner.PoseIsValid(g, GoalOf(task, g)));
  const PlanResult r = planner.Plan(g, 1);
  EXPECT_EQ(r.status, PlanStatus::kInvalidStart);
  EXPECT_THAT(r.message, HasSubstr("start poses"));
}

TEST(PlannerParamsTest, DefaultsValidate) {
  EXPECT_TRUE(PlannerParams{}.IsValid());
  EXPECT_NO_THROW(PlannerParams{}.ValidateOrThrow());
}

TEST(PlannerParamsTest, RejectsBadValuesNamingTheField) {
  auto message = [](const PlannerParams& p) {
    try {
      p.ValidateOrThrow();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  PlannerParams p;
  p.resolution = 0;
  EXPECT_THAT(message(p), HasSubstr("planning.resolution (0) must be positive"));
  p = PlannerParams{};
  p.time_budget = -1;
  EXPECT_THAT(message(p), HasSubstr("planning.time_budget (-1) must be positive"));
  p = PlannerParams{};
  p.max_iterations = 0;
  EXPECT_THAT(message(p), HasSubstr("planning.max_iterations (0) must be at least 1"));
  p = PlannerParams{};
  p.planner = "prm";
  EXPECT_THAT(message(p), HasSubstr("planning.planner (prm) must be one of: rrtconnect, rrt"));
  p.planner = "rrt";
  EXPECT_NO_THROW(p.ValidateOrThrow());
  EXPECT_TRUE(p.IsValid());
  p.resolution = -0.001;
  EXPECT_FALSE(p.IsValid());
}

// The task loader validates the settings; the planner only demands that it did.
TEST(PlannerParamsDeathTest, UnvalidatedParamsAreAnInvariant) {
  PlannerParams p;
  p.resolution = -0.001;
  EXPECT_DEATH(ApproachPlanner(OpenTable(), ReferenceGrippers()[0], p), "params_.IsValid()");
}

// Unidirectional RRT rarely enters the narrow tube of a goal with the jaws around the part
// (nor gets under the overhang's plate): here the jaws stop just above the part and a bar
// high above blocks the vertical approach.
TEST(ApproachPlannerTest, RrtPlansAroundABar) {
  TaskSpec task = OpenTable();
  Box bar;
  bar.size = Eigen::Vector3d(0.04, 0.3, 0.02);
  bar.X_WB.translation() = Eigen::Vector3d(0, 0, 0.45);
  task.environment.boxes.push_back(bar);
  task.simulation.approach_distance = 0.5;
  PlannerParams params = Generous();
  params.planner = "rrt";
  const ApproachPlanner planner(task, ReferenceGrippers()[0], params);
  const GraspRecord g = TopGrasp(0.125, M_PI / 2);
  const PlanResult r = planner.Plan(g, 5);
  ASSERT_EQ(r.status, PlanStatus::kPlanned) << r.message;
  EXPECT_TRUE(planner.PathIsValid(g, r.path, 0.0005));
  EXPECT_EQ(r.path.back().matrix(), GoalOf(task, g).matrix());
}

}  // namespace
}  // namespace ge::planning
