// Episodes per second per core: (a) the bare-engine floor, a close-and-lift written
// directly against Bullet with nothing else, and (b) the pipeline's sim stage running the
// same episode on the same part (a 40 x 40 x 60 mm, 1 kg box on a table, flat jaws, top
// approach), with every check and verdict. Prints the ratio b / a. Then (c) the same
// episode with the table as an occupancy map, flat and noisy, and its cost relative to (b).
// Then (d) the reference scenes with a plain and a cutout jaw: episodes per second per core,
// the costs per target of sampling, planning and epsilon, and an evaluation's speed-up from
// 1 to 2 workers.
//   build/bench/ge_bench_sim

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "ge/core/content_cache.h"
#include "ge/core/gripper_file.h"
#include "ge/core/random.h"
#include "ge/metrics/wrench_quality.h"
#include "ge/pipeline/bin_pick.h"
#include "ge/pipeline/evaluation.h"
#include "ge/pipeline/sampling.h"
#include "ge/planning/approach_planner.h"
#include "ge/sim/grasp_sim.h"

namespace {

constexpr double kDt = 1.0 / 240;
bool held_ = false;  // did the floor's episode lift the part

// (a) The same phases and settings as SimParams' defaults: approach 0.3 m at 1 m/s, close
// at 0.1 m/s under 50 N, squeeze 1.5 s after rest, lift 0.1 m at 0.2 m/s, hold 0.5 s.
int BareEpisode() {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, -9.81));
  world.getSolverInfo().m_numIterations = 20;
  world.getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;

  btStaticPlaneShape plane(btVector3(0, 0, 1), 0);
  btBoxShape part(btVector3(0.02f, 0.02f, 0.03f));
  btBoxShape jaw(btVector3(0.0125f, 0.0025f, 0.05f));
  btBoxShape palm(btVector3(0.02f, 0.055f, 0.015f));
  for (btBoxShape* s : {&part, &jaw, &palm}) {
    s->setMargin(0.001f);
    s->initializePolyhedralFeatures();
  }
  std::vector<std::unique_ptr<btDefaultMotionState>> states;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  auto add = [&](btCollisionShape* shape, const btVector3& at, double mass) {
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(static_cast<btScalar>(mass), inertia);
    states.push_back(
        std::make_unique<btDefaultMotionState>(btTransform(btQuaternion::getIdentity(), at)));
    btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(mass), states.back().get(),
                                                  shape, inertia);
    info.m_friction = 0.5f;
    bodies.push_back(std::make_unique<btRigidBody>(info));
    bodies.back()->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(bodies.back().get());
    return bodies.back().get();
  };
  add(&plane, btVector3(0, 0, 0), 0);
  btRigidBody* box = add(&part, btVector3(0, 0, 0.03f), 1.0);
  const btScalar top = 0.04f + 0.3f;  // TCP height at the pre-approach pose
  btRigidBody* base = add(&palm, btVector3(0, 0, top + 0.095f), 0);
  base->setCollisionFlags(base->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  btRigidBody* jaws[2];
  std::vector<std::unique_ptr<btSliderConstraint>> sliders;
  for (int j = 0; j < 2; ++j) {
    const btScalar side = j == 0 ? 1 : -1;
    jaws[j] = add(&jaw, btVector3(side * 0.0275f, 0, top + 0.03f), 0.1);
    btTransform in_base(btQuaternion(btVector3(0, 0, 1), side > 0 ? 0 : SIMD_PI),
                        btVector3(0, 0, -0.095f + 0.0f));
    btTransform in_jaw(btQuaternion(btVector3(0, 0, 1), side > 0 ? 0 : SIMD_PI),
                       btVector3(-0.0275f, 0, -0.03f));
    auto slider = std::make_unique<btSliderConstraint>(*base, *jaws[j], in_base, in_jaw, true);
    slider->setLowerLinLimit(0);
    slider->setUpperLinLimit(0.05f);
    slider->setLowerAngLimit(0);
    slider->setUpperAngLimit(0);
    slider->setPoweredLinMotor(true);
    slider->setMaxLinMotorForce(50);
    world.addConstraint(slider.get(), true);
    sliders.push_back(std::move(slider));
  }
  int steps = 0;
  auto step = [&](btScalar z, btScalar jaw_speed) {
    for (auto& s : sliders) s->setTargetLinMotorVelocity(jaw_speed);
    base->getMotionState()->setWorldTransform(
        btTransform(btQuaternion::getIdentity(), btVector3(0, 0, z + 0.095f)));
    world.stepSimulation(static_cast<btScalar>(kDt), 0);
    ++steps;
  };
  const int approach = 72, close = 60, squeeze = 360, lift = 120, hold = 120;
  for (int i = 1; i <= approach; ++i) step(top - 0.3f * i / approach, 0);
  for (int i = 0; i < close + squeeze; ++i) step(0.04f, -0.1f);
  for (int i = 1; i <= lift; ++i) step(0.04f + 0.1f * i / lift, -0.1f);
  for (int i = 0; i < hold; ++i) step(0.14f, -0.1f);
  for (auto& s : sliders) world.removeConstraint(s.get());
  for (auto& b : bodies) world.removeRigidBody(b.get());
  held_ = box->getCenterOfMassPosition().z() > 0.1f;
  return steps;
}

ge::TaskSpec BoxTask() {
  ge::TaskSpec task;
  ge::TriangleMesh box = ge::MakeBoxMesh({0.04, 0.04, 0.06});
  Eigen::Isometry3d up = Eigen::Isometry3d::Identity();
  up.translation() = Eigen::Vector3d(0, 0, 0.03);
  box.Transform(up);
  task.object = ge::MakeObjectModel("box", box, 1.0, 0.5);
  task.environment.planes.push_back({Eigen::Vector3d::UnitZ(), 0.0});
  return task;
}

// A scanned table: 0.6 x 0.6 m of 5 mm voxels, two thick, top at z = 0. With `noisy`, each
// column's top and bottom move by up to a voxel (fixed seed), except that under the part
// the top is never raised, so that the part starts at rest on it.
ge::TaskSpec MapTableTask(bool noisy) {
  ge::TaskSpec task = BoxTask();
  task.environment.planes.clear();
  ge::OccupancyMap& map = task.environment.map;
  map.resolution = 0.005;
  ge::Rng rng(1, 0);
  for (int i = -60; i < 60; ++i) {
    for (int j = -60; j < 60; ++j) {
      const bool under_part = i >= -5 && i < 5 && j >= -5 && j < 5;
      const int bottom = noisy ? -3 + static_cast<int>(rng.Next() % 3) : -2;
      const int top =
          noisy ? std::min(static_cast<int>(rng.Next() % 3) - 1, under_part ? 0 : 1) : 0;
      for (int k = bottom; k < top; ++k) {
        map.cells.push_back({0.005 * (Eigen::Vector3d(i, j, k).array() + 0.5).matrix(), 0.005});
      }
    }
  }
  return task;
}

ge::GripperDesign Flat() {
  ge::GripperDesign g;
  g.jaw.length = 0.1;
  g.jaw.width = 0.025;
  g.jaw.depth = 0.005;
  g.friction = 0.5;
  return g;
}

ge::GraspRecord TopGrasp() {
  ge::GraspRecord grasp;
  grasp.width = 0.04;
  grasp.X_OG.linear() << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  grasp.X_OG.translation() = Eigen::Vector3d(0, 0, 0.04);
  return grasp;
}

template <typename F>
double EpisodesPerSecond(F episode, int n) {
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) episode();
  return n / std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

ge::TaskSpec DataTask(const std::string& name) {
  return ge::LoadTaskFile(std::string(GE_SOURCE_DIR) + "/data/tasks/" + name + ".yaml");
}

// (d) One reference scene and jaw: the first `episodes` filtered targets of seed 1 planned,
// simulated and scored one after the other on one core; then a whole evaluation of a
// smaller N on 1 and on 2 workers.
void ReferenceCell(const std::string& task_name, const std::string& gripper_name, int episodes) {
  const std::string data = std::string(GE_SOURCE_DIR) + "/data/";
  ge::TaskSpec task = DataTask(task_name);
  const ge::GripperDesign gripper =
      ge::LoadGripperFile(data + "grippers/" + gripper_name + ".yaml");
  const std::string cache = ge::DefaultCacheDir();
  const ge::pipeline::GraspDatabases db =
      ge::pipeline::BuildGraspDatabases(task, gripper, 1, 1, nullptr, 0);
  double sampling = 0;
  for (const auto& [stage, seconds] : db.seconds) sampling += seconds;
  const ge::sim::SimModel model(task, gripper, cache);
  ge::sim::SimWorkspace ws(model);
  const ge::planning::ApproachPlanner planner(task, gripper, task.planning);
  double plan = 0, sim = 0, epsilon = 0;
  int n = 0, scored = 0;
  for (const ge::GraspRecord& target : db.filtered_targets) {
    if (n == episodes) break;
    auto start = std::chrono::steady_clock::now();
    const ge::planning::PlanResult path = planner.Plan(target, 1);
    plan += Seconds(start);
    start = std::chrono::steady_clock::now();
    const ge::sim::EpisodeOutcome out = ws.Run(target, path.path);
    sim += Seconds(start);
    ++n;
    if (out.record.outcome != ge::Outcome::kSuccess) continue;
    start = std::chrono::steady_clock::now();
    ge::metrics::FerrariCannyEpsilon(out.contacts, task.object.mass_properties.com,
                                     task.object.torque_radius, ge::metrics::WrenchParams{6});
    epsilon += Seconds(start);
    ++scored;
  }
  // Scaling: the same evaluation, N / 10 samples, on 1 and on 2 workers.
  task.sampling.n = std::max<std::int64_t>(100, task.sampling.n / 10);
  double workers_seconds[2] = {0, 0};
  for (int workers = 1; workers <= 2; ++workers) {
    ge::pipeline::EvaluationOptions options;
    options.seed = 1;
    options.threads = workers;
    options.cache_dir = cache;
    const auto start = std::chrono::steady_clock::now();
    ge::pipeline::Evaluate(task, gripper, options, nullptr, 0);
    workers_seconds[workers - 1] = Seconds(start);
  }
  const double targets = static_cast<double>(db.filtered_targets.size());
  std::printf("%-16s %-12s %8.1f %9.2f %8.2f %8.2f %8.2f %7.2fx\n", task_name.c_str(),
              gripper_name.c_str(), n / sim, 1e3 * sim / n, 1e3 * sampling / targets,
              1e3 * plan / n, scored > 0 ? 1e3 * epsilon / scored : 0.0,
              workers_seconds[0] / workers_seconds[1]);
}

// (e) The mean cost of an episode (ms) over the first `episodes` filtered targets of seed 1
// for jaw d, each simulated straight in, on one core.
// The cost of the first `episodes` filtered targets' episodes (jaw d, straight in), and
// their verdicts (outcome and reason).
struct EpisodeCost {
  double ms{0};  // per episode
  std::vector<std::pair<ge::Outcome, ge::FailureReason>> verdicts;
};

EpisodeCost Episodes(const ge::TaskSpec& task, int episodes) {
  const ge::GripperDesign gripper =
      ge::LoadGripperFile(std::string(GE_SOURCE_DIR) + "/data/grippers/d_square.yaml");
  const ge::pipeline::GraspDatabases db =
      ge::pipeline::BuildGraspDatabases(task, gripper, 1, 1, nullptr, 0);
  const ge::sim::SimModel model(task, gripper, ge::DefaultCacheDir());
  ge::sim::SimWorkspace ws(model);
  const int n = std::min(episodes, static_cast<int>(db.filtered_targets.size()));
  EpisodeCost cost;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    const ge::EpisodeRecord r = ws.Run(db.filtered_targets[static_cast<std::size_t>(i)]).record;
    cost.verdicts.emplace_back(r.outcome, r.reason);
  }
  cost.ms = n > 0 ? 1e3 * Seconds(start) / n : 0.0;
  return cost;
}

// A bin of `parts` rotor caps (the task's bin, filled with seed 1), its top part the target.
ge::TaskSpec RotorCapBin(int parts) {
  ge::TaskSpec bin = DataTask("bin_rotorcap");
  bin.bin->fill.count = parts;
  return ge::pipeline::PickFromBin(bin, 1, 0, ge::DefaultCacheDir(), nullptr);
}

}  // namespace

int main() {
  constexpr int kEpisodes = 60;
  int floor_steps = 0;
  const double floor = EpisodesPerSecond([&] { floor_steps = BareEpisode(); }, kEpisodes);
  struct Stage {
    double rate{0};
    int steps{0};
    ge::Outcome outcome{ge::Outcome::kFailure};
    std::string map;
    double setup_ms{0};  // model and workspace
  };
  auto run = [&](const ge::TaskSpec& task) {
    Stage stage;
    const auto start = std::chrono::steady_clock::now();
    const ge::sim::SimModel model(task, Flat(), "");
    ge::sim::SimWorkspace ws(model);
    stage.setup_ms =
        1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stage.map = model.MapGeometryReport();
    stage.rate = EpisodesPerSecond(
        [&] {
          const ge::sim::EpisodeOutcome out = ws.Run(TopGrasp());
          stage.steps = out.steps;
          stage.outcome = out.record.outcome;
        },
        kEpisodes);
    return stage;
  };
  const Stage plane = run(BoxTask());
  std::printf("(a) bare Bullet floor:    %7.1f episodes/s per core (%d steps each, %s)\n", floor,
              floor_steps, held_ ? "held" : "dropped");
  std::printf("(b) pipeline sim stage:   %7.1f episodes/s per core (%d steps each, %s)\n",
              plane.rate, plane.steps, std::string(ge::ToString(plane.outcome)).c_str());
  std::printf("ratio b/a: %.2f\n", plane.rate / floor);
  // (c) The table of (b) as a map: cost relative to the plane, and the one-off setup.
  for (const bool noisy : {false, true}) {
    const Stage map = run(MapTableTask(noisy));
    std::printf("(c) map table, %-6s    %7.1f episodes/s per core (%d steps each, %s)\n",
                noisy ? "noisy:" : "flat:", map.rate, map.steps,
                std::string(ge::ToString(map.outcome)).c_str());
    std::printf("    %s, setup %.1f ms (plane %.1f ms); cost vs plane b/c: %.2f\n", map.map.c_str(),
                map.setup_ms, plane.setup_ms, plane.rate / map.rate);
  }
  std::printf(
      "\n(d) reference scenes, seed 1: episodes on one core; per target: sampling (the\n"
      "    whole N's databases over its filtered targets), planning, epsilon (per\n"
      "    success); 2 workers vs 1 on a whole evaluation of N / 10\n");
  std::printf("%-16s %-12s %8s %9s %8s %8s %8s %8s\n", "scene", "jaw", "ep/s", "ms/ep", "sample",
              "plan", "epsilon", "2 vs 1");
  for (const char* scene : {"belt_rotorcap", "belt_dolt", "table_cylinders"}) {
    for (const char* jaw : {"a_standard", "e_cutout"}) ReferenceCell(scene, jaw, 60);
  }
  std::printf(
      "\n(e) a bin of rotor caps (fill 1, the top part the target, jaw d): ms per episode,\n"
      "    straight in, against the belt scene's (three caps) with the same jaw; the pile\n"
      "    asleep (the default), and at 12 parts awake too, with the verdicts both give\n");
  const double belt = Episodes(DataTask("belt_rotorcap"), 40).ms;
  std::printf("belt_rotorcap    %8.2f ms\n", belt);
  std::printf("%-12s %10s %7s\n", "bin", "ms", "x belt");
  for (const int parts : {1, 4, 8, 12, 20}) {
    ge::TaskSpec bin = RotorCapBin(parts);
    const EpisodeCost asleep = Episodes(bin, 40);
    std::printf("%2d parts     %10.2f %7.2f\n", parts, asleep.ms, asleep.ms / belt);
    if (parts != 12) continue;
    // The same episodes with the whole pile awake: what sleeping saves, and what it changes.
    bin.simulation.sleep = false;
    const EpisodeCost awake = Episodes(bin, 40);
    int same = 0;
    for (std::size_t i = 0; i < awake.verdicts.size(); ++i) {
      same += asleep.verdicts[i] == awake.verdicts[i] ? 1 : 0;
    }
    std::printf("12, awake    %10.2f %7.2f  same verdict in %d of %zu episodes\n", awake.ms,
                awake.ms / belt, same, awake.verdicts.size());
  }
  return 0;
}
