// End-to-end: `gripper-eval sample` on the real shared parts, then every stored record is
// checked again from the store alone.

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ge/collision/collision_world.h"
#include "ge/collision/gripper_geometry.h"
#include "ge/core/geometry.h"
#include "ge/core/gripper_file.h"
#include "ge/core/task_spec.h"
#include "ge/grasp/se3_filter.h"
#include "ge/grasp/target_check.h"
#include "ge/store/store.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "temp_files.h"
#include "tool_runner.h"

namespace ge {
namespace {

using ::testing::HasSubstr;

using testing::ReadFile;
using testing::RunResult;
using testing::RunTool;

// Closest distance from p to triangle abc (Ericson, Real-Time Collision Detection 5.1.5).
double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  }
  const double denom = 1 / (va + vb + vc);
  return (p - (a + ab * vb * denom + ac * vc * denom)).norm();
}

double DistanceToMesh(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& f : mesh.triangles) {
    best = std::min(best, PointTriangleDistance(p, mesh.vertices[f[0]], mesh.vertices[f[1]],
                                                mesh.vertices[f[2]]));
  }
  return best;
}

class SampleEndToEnd : public ::testing::TestWithParam<const char*> {};

TEST_P(SampleEndToEnd, EveryStoredRecordHoldsUp) {
  testing::TempDir dir;
  const std::string task_file = std::string("data/tasks/") + GetParam() + ".yaml";
  const std::string gripper_file = "data/grippers/a_standard.yaml";
  const RunResult run = RunTool("sample --task " + task_file + " --gripper " + gripper_file +
                                " --out " + dir.Path("out") + " --samples 1500 --seed 3");
  ASSERT_EQ(run.exit_code, 0) << run.output;

  const nlohmann::json summary = nlohmann::json::parse(ReadFile(dir.Path("out/summary.json")));
  for (const char* key :
       {"samples", "targets", "cone_rejected", "filtered_samples", "filtered_targets"}) {
    EXPECT_GT(summary["counts"][key].get<int>(), 0) << key;
  }
  // N counts targets (the tasks' default): the sampler drew until the 1500th.
  EXPECT_EQ(summary["counts"]["targets"].get<int>(), 1500);
  EXPECT_GT(summary["counts"]["samples"].get<int>(), 1500);

  const TaskSpec task = LoadTaskFile(task_file);
  const GripperDesign gripper = LoadGripperFile(gripper_file);
  std::unique_ptr<store::Store> db = store::Store::Open(dir.Path("out/study.sqlite"));
  EXPECT_EQ(db->Status(1), store::RunStatus::kComplete);
  const auto samples = db->ReadGrasps(1, "samples");
  const auto targets = db->ReadGrasps(1, "targets");
  const auto filtered_samples = db->ReadGrasps(1, "filtered_samples");
  const auto filtered_targets = db->ReadGrasps(1, "filtered_targets");
  ASSERT_EQ(targets.size(), 1500u);
  EXPECT_EQ(samples.size(), summary["counts"]["samples"].get<size_t>());

  for (const GraspRecord& g : samples) {
    ASSERT_LE(DistanceToMesh(task.object.mesh, g.p_O1), 1e-6) << g.id;
    ASSERT_LE(DistanceToMesh(task.object.mesh, g.p_O2), 1e-6) << g.id;
    ASSERT_LE(AngleBetween(g.n_O2, -g.n_O1), task.sampling.normal_tolerance + 1e-9) << g.id;
    ASSERT_LE(g.width, gripper.max_opening) << g.id;
    const Eigen::Vector3d z_W = task.X_WO.linear() * g.X_OG.linear().col(2);
    ASSERT_LE(AngleBetween(z_W, task.approach.direction), task.approach.cone_angle + 1e-9);
  }
  const collision::GripperGeometry geometry(gripper);
  // The targets are exactly the samples where the open gripper is free of the part and
  // the belt, and the last draw is the last target.
  const grasp::TargetChecker checker(task, geometry);
  std::vector<std::int64_t> free_ids;
  for (const GraspRecord& g : samples) {
    if (!checker.Collides(g)) free_ids.push_back(g.id);
  }
  std::vector<std::int64_t> target_ids;
  for (const GraspRecord& g : targets) target_ids.push_back(g.id);
  EXPECT_EQ(target_ids, free_ids);
  EXPECT_EQ(samples.back().id, targets.back().id);
  const std::pair<const std::vector<GraspRecord>*, const FilterParams*> filtered[] = {
      {&filtered_samples, &task.coverage_filter}, {&filtered_targets, &task.filter}};
  for (const auto& [grasps, params] : filtered) {
    for (size_t i = 0; i < grasps->size(); ++i) {
      for (size_t j = i + 1; j < grasps->size(); ++j) {
        ASSERT_FALSE(grasp::TooClose((*grasps)[i], (*grasps)[j], *params))
            << (*grasps)[i].id << " " << (*grasps)[j].id;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(RealParts, SampleEndToEnd,
                         ::testing::Values("belt_rotorcap", "belt_dolt"));

// Everything but the timings, which come last in the summary.
std::string WithoutTimings(const std::string& summary) {
  return summary.substr(0, summary.find("\"timings_s\""));
}

TEST(SampleDeterminism, SameSeedSameSummaryForAnyThreadCount) {
  testing::TempDir dir;
  const std::string args =
      "sample --task data/tasks/belt_rotorcap.yaml --gripper data/grippers/c_flat.yaml "
      "--samples 2000 --seed 11 ";
  ASSERT_EQ(RunTool(args + "--threads 1 --out " + dir.Path("one")).exit_code, 0);
  ASSERT_EQ(RunTool(args + "--threads 2 --out " + dir.Path("two")).exit_code, 0);
  ASSERT_EQ(RunTool("sample --task data/tasks/belt_rotorcap.yaml --gripper "
                    "data/grippers/c_flat.yaml --samples 2000 --seed 12 --out " +
                    dir.Path("other"))
                .exit_code,
            0);
  const std::string one = ReadFile(dir.Path("one/summary.json"));
  ASSERT_NE(one.find("\"timings_s\""), std::string::npos);
  EXPECT_EQ(WithoutTimings(one), WithoutTimings(ReadFile(dir.Path("two/summary.json"))));
  EXPECT_NE(WithoutTimings(one), WithoutTimings(ReadFile(dir.Path("other/summary.json"))));
}

// Bad input: exit 2, a message naming the file and the line or key, and no summary.
class BadInput : public ::testing::Test {
 protected:
  BadInput() {
    object_ = dir_.Write("cap.yaml", "mesh: " + testing::SharedData("meshes/rotorcap.stl") + "\n");
    task_ = dir_.Write("task.yaml", "object: cap.yaml\nsampling: {n: 50}\n");
    gripper_ = dir_.Write("g.yaml", ReadFile("data/grippers/a_standard.yaml"));
  }
  void ExpectRejected(const std::string& task, const std::string& gripper,
                      const std::string& message) {
    const RunResult run =
        RunTool("sample --task " + task + " --gripper " + gripper + " --out " + dir_.Path("out"));
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_THAT(run.output, HasSubstr(message));
    EXPECT_FALSE(std::filesystem::exists(dir_.Path("out/summary.json")));
  }
  testing::TempDir dir_;
  std::string object_, task_, gripper_;
};

TEST_F(BadInput, MissingMeshFile) {
  dir_.Write("cap.yaml", "mesh: gone.stl\n");
  ExpectRejected(task_, gripper_, "cap.yaml:1:7: mesh: ");
}

TEST_F(BadInput, KeyTypo) {
  const std::string g = dir_.Write("typo.yaml",
                                   "jaw: {length_mm: 100, width_mm: 20, depth_mm: 25}\n"
                                   "max_opening_mm: 100\nmax_froce: 50\n");
  ExpectRejected(task_, g, "typo.yaml:3:1: unknown key max_froce (did you mean max_force?)");
}

TEST_F(BadInput, NegativeJawLength) {
  const std::string g =
      dir_.Write("neg.yaml",
                 "jaw: {length_mm: -100, width_mm: 20, depth_mm: 25}\nmax_opening_mm: 100\n"
                 "max_force: 50\n");
  ExpectRejected(task_, g, "neg.yaml:1:18: jaw.length_mm (-100) must be positive");
}

TEST_F(BadInput, NanInAPose) {
  const std::string t =
      dir_.Write("nan.yaml", "object: cap.yaml\nobject_pose: {rpy_deg: [0, .nan, 0]}\n");
  ExpectRejected(t, gripper_, "nan.yaml:2:24: object_pose.rpy_deg");
}

TEST_F(BadInput, EmptyStl) {
  dir_.Write("empty.stl", "solid nothing\nendsolid nothing\n");
  dir_.Write("cap.yaml", "mesh: empty.stl\n");
  ExpectRejected(task_, gripper_, "empty.stl");
}

TEST_F(BadInput, BadCommandLine) {
  const RunResult run = RunTool("sample --task " + task_ + " --out " + dir_.Path("out"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("--gripper"));
}

}  // namespace
}  // namespace ge
