#include "ge/core/task_spec.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "temp_files.h"

namespace ge {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

class TaskSpecTest : public ::testing::Test {
 protected:
  TaskSpecTest() {
    dir_.Write("parts/cap.yaml",
               "mesh: " + testing::SharedData("meshes/rotorcap.stl") + "\nmass: 1.0\n");
  }
  std::string Task(const std::string& body) const { return dir_.Write("task.yaml", body); }
  testing::TempDir dir_;
};

TEST_F(TaskSpecTest, ReadsEverySection) {
  const TaskSpec task = LoadTaskFile(Task(R"(name: belt
object: parts/cap.yaml
object_pose: {xyz_mm: [0, 0, 10], rpy_deg: [0, 0, 90]}
environment:
  planes: [{normal: [0, 0, 1], offset: 0}]
  boxes: [{size_mm: [500, 100, 20], pose: {xyz: [0, 0, -0.01]}}]
neighbours:
  - {object: parts/cap.yaml, pose: {xyz_mm: [75, 0, 0]}}
approach: {direction: [0, -1, 0], cone_deg: 45}
thresholds: {w_min: 0.01, i_max: 0.05}
sampling: {n: 500, normal_tolerance_deg: 10, clearance_mm: 5}
filter: {distance_mm: 5, angle_deg: 15}
seed: 42
)"));
  EXPECT_EQ(task.name, "belt");
  EXPECT_EQ(task.object.name, "cap");
  EXPECT_NEAR(task.X_WO.translation().z(), 0.01, 1e-15);
  EXPECT_TRUE(task.X_WO.linear().col(0).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  ASSERT_EQ(task.environment.planes.size(), 1u);
  ASSERT_EQ(task.environment.boxes.size(), 1u);
  EXPECT_NEAR(task.environment.boxes[0].size.x(), 0.5, 1e-15);
  ASSERT_EQ(task.neighbours.size(), 1u);
  EXPECT_NEAR(task.neighbours[0].X_WN.translation().x(), 0.075, 1e-15);
  EXPECT_TRUE(task.approach.direction.isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(task.approach.cone_angle, M_PI / 4, 1e-15);
  EXPECT_DOUBLE_EQ(task.thresholds.i_max, 0.05);
  EXPECT_EQ(task.sampling.n, 500);
  EXPECT_NEAR(task.sampling.clearance, 0.005, 1e-15);
  EXPECT_NEAR(task.filter.distance, 0.005, 1e-15);
  EXPECT_EQ(task.seed, 42u);
}

TEST_F(TaskSpecTest, NanInAPoseNamesTheLine) {
  const std::string path = Task("object: parts/cap.yaml\nobject_pose: {xyz: [0, .nan, 0]}\n");
  EXPECT_THAT([&] { LoadTaskFile(path); },
              ThrowsMessage<InputError>(HasSubstr("task.yaml:2:20: object_pose.xyz")));
}

TEST_F(TaskSpecTest, MissingObjectFileNamesTheKey) {
  const std::string path = Task("object: parts/none.yaml\n");
  EXPECT_THAT([&] { LoadTaskFile(path); },
              ThrowsMessage<InputError>(AllOf(HasSubstr("task.yaml:1:9: object (parts/none.yaml)"),
                                              HasSubstr("existing object file"))));
}

// A name the file system refuses outright (longer than a path may be) is a missing file,
// not the filesystem_error it threw (found by the task file's fuzzer).
TEST_F(TaskSpecTest, AFileNameTooLongForTheSystemIsAMissingFile) {
  const std::string name(5000, 'a');
  EXPECT_THAT([&] { LoadTaskFile(Task("object: " + name + "\n")); },
              ThrowsMessage<InputError>(HasSubstr("task.yaml:1:9: object (" + name + ")")));
  EXPECT_THAT([&] { LoadTaskFile(dir_.Path(name)); },
              ThrowsMessage<InputError>(HasSubstr("file not found")));
}

TEST_F(TaskSpecTest, ImpossibleValuesAreRejected) {
  const std::string zero_n = Task("object: parts/cap.yaml\nsampling: {n: 0}\n");
  EXPECT_THAT([&] { LoadTaskFile(zero_n); },
              ThrowsMessage<InputError>(HasSubstr("task.yaml:2:15: sampling.n (0) must be")));
  const std::string cone = Task("object: parts/cap.yaml\napproach: {cone_deg: 200}\n");
  EXPECT_THAT([&] { LoadTaskFile(cone); },
              ThrowsMessage<InputError>(HasSubstr("approach.cone_deg (200) must be")));
  const std::string box =
      Task("object: parts/cap.yaml\nenvironment:\n  boxes: [{size: [1, -1, 1]}]\n");
  EXPECT_THAT([&] { LoadTaskFile(box); },
              ThrowsMessage<InputError>(HasSubstr("environment.boxes[0].size")));
}

TEST_F(TaskSpecTest, SimulationSettingsAreReadAndChecked) {
  const TaskSpec task = LoadTaskFile(Task(
      "object: parts/cap.yaml\nsimulation: {time_step: 0.002, lift_height_mm: 50, shake: true}\n"));
  EXPECT_DOUBLE_EQ(task.simulation.time_step, 0.002);
  EXPECT_NEAR(task.simulation.lift_height, 0.05, 1e-15);
  EXPECT_TRUE(task.simulation.shake);
  const std::string bad = Task("object: parts/cap.yaml\nsimulation: {time_step: 0.5}\n");
  EXPECT_THAT([&] { LoadTaskFile(bad); },
              ThrowsMessage<InputError>(
                  HasSubstr("task.yaml:2:25: simulation.time_step (0.5) must be in (0, 0.02] s")));
  const std::string typo = Task("object: parts/cap.yaml\nsimulation: {hold_tim: 1}\n");
  EXPECT_THAT([&] { LoadTaskFile(typo); },
              ThrowsMessage<InputError>(HasSubstr("did you mean simulation.hold_time?")));
}

TEST_F(TaskSpecTest, PlanningSettingsAreReadAndChecked) {
  EXPECT_TRUE(LoadTaskFile(Task("object: parts/cap.yaml\n")).planning.enabled);
  const TaskSpec task = LoadTaskFile(
      Task("object: parts/cap.yaml\nplanning: {enabled: false, planner: rrt, max_iterations: 9, "
           "resolution_mm: 1}\n"));
  EXPECT_FALSE(task.planning.enabled);
  EXPECT_EQ(task.planning.planner, "rrt");
  EXPECT_EQ(task.planning.max_iterations, 9);
  EXPECT_NEAR(task.planning.resolution, 0.001, 1e-15);
  const std::string bad = Task("object: parts/cap.yaml\nplanning: {max_iterations: 0}\n");
  EXPECT_THAT([&] { LoadTaskFile(bad); },
              ThrowsMessage<InputError>(
                  HasSubstr("task.yaml:2:28: planning.max_iterations (0) must be at least 1")));
  const std::string planner = Task("object: parts/cap.yaml\nplanning: {planner: prm}\n");
  EXPECT_THAT([&] { LoadTaskFile(planner); },
              ThrowsMessage<InputError>(HasSubstr("planning.planner (prm) must be one of")));
}

TEST_F(TaskSpecTest, RobustnessAndQualitySettingsAreReadAndChecked) {
  const TaskSpec defaults = LoadTaskFile(Task("object: parts/cap.yaml\n"));
  EXPECT_EQ(defaults.robustness.n, 50);
  EXPECT_EQ(defaults.quality.combine, "geometric");
  EXPECT_EQ(defaults.quality.alignment, 0);
  const TaskSpec task = LoadTaskFile(
      Task("object: parts/cap.yaml\nrobustness: {n: 20, position_sigma_mm: 2, angle_sigma_deg: 5}\n"
           "quality: {combine: sum, success: 2, volume: 0, wrench_full: 0.2}\n"));
  EXPECT_EQ(task.robustness.n, 20);
  EXPECT_NEAR(task.robustness.position_sigma, 0.002, 1e-15);
  EXPECT_NEAR(task.robustness.angle_sigma, 5 * M_PI / 180, 1e-15);
  EXPECT_EQ(task.quality.combine, "sum");
  EXPECT_EQ(task.quality.success, 2);
  EXPECT_EQ(task.quality.volume, 0);
  EXPECT_EQ(task.quality.wrench_full, 0.2);
  EXPECT_THAT([&] { LoadTaskFile(Task("object: parts/cap.yaml\nquality: {stress: -1}\n")); },
              ThrowsMessage<InputError>(HasSubstr(
                  "task.yaml:2:19: quality.stress (-1) must be zero or more, with some weight")));
  EXPECT_THAT(
      [&] {
        LoadTaskFile(
            Task("object: parts/cap.yaml\nquality: {success: 0, coverage: 0, wrench: 0, "
                 "robustness: 0, stress: 0, volume: 0}\n"));
      },
      ThrowsMessage<InputError>(HasSubstr("with some weight above zero")));
  EXPECT_THAT([&] { LoadTaskFile(Task("object: parts/cap.yaml\nquality: {combine: product}\n")); },
              ThrowsMessage<InputError>(HasSubstr("quality.combine (product) must be one of")));
  EXPECT_THAT([&] { LoadTaskFile(Task("object: parts/cap.yaml\nrobustness: {n: -1}\n")); },
              ThrowsMessage<InputError>(HasSubstr("task.yaml:2:17: robustness.n (-1) must be")));
}

TEST_F(TaskSpecTest, InlineObjectResolvesItsMeshBesideTheTask) {
  const TaskSpec task = LoadTaskFile(
      Task("object:\n  name: inline\n  mesh: " + testing::SharedData("meshes/rotorcap.stl") +
           "\n  mass: 2\n"));
  EXPECT_EQ(task.object.name, "inline");
  EXPECT_DOUBLE_EQ(task.object.mass, 2.0);
}

TEST_F(TaskSpecTest, BadObjectFileErrorsComeFromThatFile) {
  dir_.Write("parts/bad.yaml", "mesh: x.stl\nmass: 0\n");
  const std::string path = Task("object: parts/bad.yaml\n");
  EXPECT_THAT([&] { LoadTaskFile(path); },
              ThrowsMessage<InputError>(HasSubstr("bad.yaml:2:7: mass (0) must be positive")));
}

}  // namespace
TEST_F(TaskSpecTest, ReadsACaptureBlockWithFilesRelativeToTheTask) {
  dir_.Write("scans/table.pcd", "not read here");
  const TaskSpec task = LoadTaskFile(Task(R"(object: parts/cap.yaml
environment:
  capture:
    cloud: scans/table.pcd
    sensor_pose: {xyz: [0, 0, 1], rpy_deg: [180, 0, 0]}
    crop: {min: [-1, -1, 0], max_mm: [1000, 1000, 2000]}
    voxel_mm: 4
    outlier_neighbours: 10
    level: false
    resolution_mm: 8
)"));
  ASSERT_TRUE(task.environment.capture.has_value());
  const CaptureSettings& c = *task.environment.capture;
  EXPECT_EQ(c.cloud, dir_.Path("scans/table.pcd"));
  EXPECT_TRUE(c.depth.empty());
  ASSERT_TRUE(c.X_AS.has_value());
  EXPECT_NEAR(c.X_AS->translation().z(), 1.0, 1e-15);
  EXPECT_TRUE(c.X_AS->linear().col(2).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  ASSERT_TRUE(c.crop.has_value());
  EXPECT_NEAR(c.crop->max().z(), 2.0, 1e-15);
  EXPECT_NEAR(c.voxel_size, 0.004, 1e-15);
  EXPECT_EQ(c.outlier_neighbours, 10);
  EXPECT_FALSE(c.level);
  EXPECT_NEAR(c.resolution, 0.008, 1e-15);
  EXPECT_TRUE(task.environment.octomap_file.empty());
}

TEST_F(TaskSpecTest, BadCaptureBlocksNameTheFieldAndValue) {
  dir_.Write("scan.pcd", "x");
  dir_.Write("depth.png", "x");
  dir_.Write("scene.bt", "x");
  const std::pair<std::string, std::string> cases[] = {
      {"  capture: {cloud: scan.pcd, resolution: 0}\n",
       "task.yaml:3:42: environment.capture.resolution (0) must be positive (m)"},
      {"  capture: {cloud: scan.pcd, resolution_mm: -5}\n",
       "task.yaml:3:45: environment.capture.resolution_mm (-5) must be positive"},
      {"  capture: {cloud: nope.pcd}\n", "capture.cloud (nope.pcd) must name an existing point"},
      {"  capture: {depth: depth.png}\n", "capture.intrinsics"},
      {"  capture: {cloud: scan.pcd, depth: depth.png}\n", "not both"},
      {"  capture: {cloud: scan.pcd, level: maybe}\n", "capture.level (maybe) must be true"},
      {"  capture: {cloud: scan.pcd, crop: {min: [0, 0, 0], max: [1, -1, 1]}}\n",
       "task.yaml:3:36: environment.capture.crop ({min: [0, 0, 0], max: [1, -1, 1]}) must have max "
       "above min"},
      {"  octomap: scene.bt\n  capture: {cloud: scan.pcd}\n", "be left out when octomap"},
      {"  octomap: missing.bt\n", "octomap (missing.bt) must name an existing OctoMap"},
  };
  for (const auto& [body, message] : cases) {
    const std::string path = Task("object: parts/cap.yaml\nenvironment:\n" + body);
    EXPECT_THAT([&] { LoadTaskFile(path); }, ThrowsMessage<InputError>(HasSubstr(message))) << body;
    EXPECT_THAT([&] { LoadTaskFile(path); }, ThrowsMessage<InputError>(HasSubstr("task.yaml:")))
        << body;
  }
}

TEST_F(TaskSpecTest, ReadsLocateAndAGlobOfRecordings) {
  dir_.Write("frames/b_depth.png", "x");
  dir_.Write("frames/a_depth.png", "x");
  dir_.Write("frames/camera.yaml", "x");
  const TaskSpec task = LoadTaskFile(Task(R"(name: cell
object: parts/cap.yaml
locate:
  fit: box
  near_mm: [100, -50, 0]
  size: {min_mm: [100, 60, 50], max_mm: [300, 200, 200]}
  cluster_tolerance_mm: 10
  others: movable
environment:
  capture: {depth: frames/*_depth.png, intrinsics: frames/camera.yaml}
)"));
  ASSERT_TRUE(task.locate.has_value());
  const LocateSettings& l = *task.locate;
  EXPECT_EQ(l.fit, "box");
  EXPECT_TRUE(l.HasNear());
  EXPECT_TRUE(l.near.isApprox(Eigen::Vector3d(0.1, -0.05, 0)));
  ASSERT_TRUE(l.size.has_value());
  EXPECT_NEAR(l.size->max().x(), 0.3, 1e-15);
  EXPECT_NEAR(l.cluster_tolerance, 0.01, 1e-15);
  EXPECT_EQ(l.others, "movable");
  EXPECT_TRUE(task.X_WO.isApprox(Eigen::Isometry3d::Identity()));

  // One task per recording, in sorted order, named after the file.
  const std::vector<TaskSpec> frames = ExpandRecordings(task);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].name, "cell@a_depth");
  EXPECT_EQ(frames[1].name, "cell@b_depth");
  EXPECT_EQ(frames[0].environment.capture->depth, dir_.Path("frames/a_depth.png"));
  EXPECT_EQ(frames[1].recording, dir_.Path("frames/b_depth.png"));
  EXPECT_EQ(frames[1].template_name, "cell");
  EXPECT_TRUE(frames[1].environment.capture->recordings.empty());
  EXPECT_THAT([&] { SingleRecording(task); },
              ThrowsMessage<InputError>(HasSubstr(
                  "task.yaml:10:20: environment.capture.depth (frames/*_depth.png) matches 2 "
                  "recordings; this command runs one")));
  // A task without a glob is itself.
  const TaskSpec one = LoadTaskFile(
      Task("object: parts/cap.yaml\nobject_pose: {xyz: [0, 0, 0]}\nenvironment:\n  capture: "
           "{depth: frames/a_depth.png, intrinsics: frames/camera.yaml}\n"));
  EXPECT_EQ(ExpandRecordings(one).size(), 1u);
  EXPECT_EQ(SingleRecording(one).name, "task");
}

TEST_F(TaskSpecTest, BadLocateBlocksNameTheFieldAndValue) {
  dir_.Write("scan.pcd", "x");
  const std::string capture = "environment:\n  capture: {cloud: scan.pcd}\n";
  const std::pair<std::string, std::string> cases[] = {
      {"locate: {fit: circle}\n" + capture, "locate.fit (circle) must be one of"},
      {"locate: {count: 2}\n" + capture,
       "locate.count (2) must be between 1 and 100, and 1 unless fit is mesh"},
      {"locate: {fit: mesh, count: 0}\n" + capture, "locate.count (0) must be between 1"},
      {"locate: {size: {min: [0.3, 0.1, 0.1], max: [0.2, 0.2, 0.2]}}\n" + capture,
       "locate.size ({min: [0.3, 0.1, 0.1], max: [0.2, 0.2, 0.2]}) must have max at least min"},
      {"locate: {min_fitness: 1.5, fit: mesh}\n" + capture, "locate.min_fitness (1.5) must be"},
      {"locate: {cluster_tolerance_mm: 0}\n" + capture,
       "locate.cluster_tolerance_mm (0) must be positive"},
      {"locate: {others: glued}\n" + capture, "locate.others (glued) must be one of"},
      {"locate: {fit: box}\nobject_pose: {xyz: [0, 0, 0]}\n" + capture,
       "task.yaml:3:14: object_pose ({xyz: [0, 0, 0]}) must be left out: locate finds the part"},
      {"locate: {fit: box}\n",
       "task.yaml:2:9: locate ({fit: box}) must come with a scan to find the part in"},
      {"object_pose: {xyz: [0, 0, 0]}\nenvironment:\n  capture: {cloud: scans/*.pcd}\n",
       "environment.capture.cloud (scans/*.pcd) matches no file"},
  };
  for (const auto& [body, message] : cases) {
    const std::string path = Task("object: parts/cap.yaml\n" + body);
    EXPECT_THAT([&] { LoadTaskFile(path); }, ThrowsMessage<InputError>(HasSubstr(message))) << body;
    EXPECT_THAT([&] { LoadTaskFile(path); }, ThrowsMessage<InputError>(HasSubstr("task.yaml:")))
        << body;
  }
}

TEST_F(TaskSpecTest, IntrinsicsMayGiveTheImageSize) {
  const CameraIntrinsics k = LoadIntrinsicsFile(
      dir_.Write("k.yaml", "fx: 525\nfy: 525\ncx: 320\ncy: 240\nwidth: 640\nheight: 480\n"));
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  const std::string bad = dir_.Write("k.yaml", "fx: 5\nfy: 5\ncx: 3\ncy: 2\nwidth: -4\n");
  EXPECT_THAT([&] { LoadIntrinsicsFile(bad); },
              ThrowsMessage<InputError>(HasSubstr("k.yaml:5:8: width (-4) must be a number")));
}

TEST_F(TaskSpecTest, ABinBecomesItsWallsFloorAndPart) {
  const std::string path = Task(
      "bin:\n  inner_mm: [300, 200, 150]\n  wall_mm: 10\n  pose: {xyz_mm: [0, 0, 10]}\n"
      "  fill: {object: parts/cap.yaml, count: 12, drop_height_mm: 250}\n  pick: all\n");
  const TaskSpec task = LoadTaskFile(path);
  ASSERT_TRUE(task.bin.has_value());
  EXPECT_EQ(task.bin->fill.count, 12);
  EXPECT_DOUBLE_EQ(task.bin->fill.drop_height, 0.25);
  EXPECT_EQ(task.bin->params.Pick(), BinPickRule::kAll);
  EXPECT_THAT(task.bin->location, HasSubstr("task.yaml:2:3"));
  EXPECT_EQ(task.object.mesh.triangles.size(), 684u);  // the fill's part
  EXPECT_TRUE(task.neighbours.empty());
  // The floor and four walls: the floor's top face is the bin frame's z = 0 (10 mm up), the
  // walls' inner faces 150 and 100 mm from the centre, their rims 160 mm up.
  ASSERT_EQ(task.environment.boxes.size(), 5u);
  const Box& floor = task.environment.boxes[0];
  EXPECT_NEAR(floor.X_WB.translation().z() + floor.size.z() / 2, 0.010, 1e-12);
  for (std::size_t i = 1; i < 5; ++i) {
    const Box& wall = task.environment.boxes[i];
    const Eigen::Vector3d c = wall.X_WB.translation();
    const double inner =
        i < 3 ? std::abs(c.x()) - wall.size.x() / 2 : std::abs(c.y()) - wall.size.y() / 2;
    EXPECT_NEAR(inner, i < 3 ? 0.150 : 0.100, 1e-12) << i;
    EXPECT_NEAR(c.z() + wall.size.z() / 2, 0.160, 1e-12) << i;
  }
  EXPECT_TRUE(task.bin->Inside({0.1, 0.05, 0.05}));
  EXPECT_FALSE(task.bin->Inside({0.16, 0, 0.05}));
  EXPECT_FALSE(task.bin->Inside({0, 0, 0.005}));
}

TEST_F(TaskSpecTest, BadBinsNameTheFieldAndTheReason) {
  const std::string fill = "  fill: {object: parts/cap.yaml, count: 12, drop_height_mm: 250}\n";
  const std::pair<std::string, std::string> cases[] = {
      {"  inner_mm: [300, 200, 150]\n  fill: {object: parts/cap.yaml, count: 0}\n",
       "task.yaml:3:41: bin.fill.count (0) must be from 1 to 200"},
      {"  inner_mm: [300, 200, 150]\n  wall_mm: 0\n" + fill,
       "task.yaml:3:12: bin.wall_mm (0) must be over zero"},
      {"  inner_mm: [100, 30, 40]\n" + fill,
       "bin.inner_mm ([100, 30, 40]) must hold the part (the bin is 100 x 30 x 40 mm inside; the "
       "part's bounding box is 45 x 45 x 115 mm)"},
      {"  inner_mm: [130, 100, 100]\n" + fill,
       "bin.fill.count (12) must fit in the bin (12 parts' bounding boxes take 2.8 l; the bin "
       "holds 1.3 l)"},
      {"  inner_mm: [300, 200, 150]\n  fill: {object: parts/cap.yaml, drop_height_mm: 20}\n",
       "bin.fill.drop_height_mm (20) must be over the part's half diagonal (66 mm)"},
      {"  inner_mm: [300, 200, 150]\n  pick: first\n" + fill, "bin.pick (first) must be one of"},
      {"  inner_mm: [300, 200, 150]\n", "bin.fill"},
  };
  for (const auto& [body, message] : cases) {
    const std::string path = Task("bin:\n" + body);
    EXPECT_THAT([&] { LoadTaskFile(path); }, ThrowsMessage<InputError>(HasSubstr(message))) << body;
  }
  const std::string both =
      Task("object: parts/cap.yaml\nbin:\n  inner_mm: [300, 200, 150]\n" + fill);
  EXPECT_THAT([&] { LoadTaskFile(both); },
              ThrowsMessage<InputError>(HasSubstr("object (parts/cap.yaml) must be left out: the "
                                                  "bin's fill gives it")));
}

TEST_F(TaskSpecTest, IntrinsicsFileNeedsEveryKey) {
  const std::string good = dir_.Write("k.yaml", "fx: 525\nfy: 525\ncx: 319.5\ncy: 239.5\n");
  const CameraIntrinsics k = LoadIntrinsicsFile(good);
  EXPECT_DOUBLE_EQ(k.fx, 525);
  EXPECT_DOUBLE_EQ(k.cy, 239.5);
  const std::string missing = dir_.Write("k2.yaml", "fx: 525\nfy: 525\ncx: 319.5\n");
  EXPECT_THAT([&] { LoadIntrinsicsFile(missing); },
              ThrowsMessage<InputError>(HasSubstr("k2.yaml:1:1: cy")));
  const std::string negative = dir_.Write("k3.yaml", "fx: -1\nfy: 525\ncx: 0\ncy: 0\n");
  EXPECT_THAT([&] { LoadIntrinsicsFile(negative); },
              ThrowsMessage<InputError>(HasSubstr("k3.yaml:1:5: fx (-1) must be a positive")));
}

// Each task section blames a bad value on the line and column of that value, not of the
// section's mapping.
TEST_F(TaskSpecTest, ABadFieldIsBlamedOnItsOwnLine) {
  dir_.Write("scan.pcd", "x");
  const std::pair<std::string, std::string> cases[] = {
      {"sampling:\n  n: 500\n  normal_tolerance_deg: 95\n",
       "task.yaml:4:25: sampling.normal_tolerance_deg (95) must be between 0 and 90 degrees"},
      {"filter:\n  distance_mm: 5\n  angle_deg: -1\n",
       "task.yaml:4:14: filter.angle_deg (-1) must be between 0 and 180 degrees"},
      {"approach:\n  cone_deg: 45\n  direction: [0, 0, 0]\n",
       "task.yaml:4:14: approach.direction ([0, 0, 0]) must be a non-zero vector"},
      {"thresholds:\n  w_min: 0\n  i_max: -0.1\n",
       "task.yaml:4:10: thresholds.i_max (-0.1) must be zero or more"},
      {"simulation:\n  time_step: 0.002\n  contact_threshold_mm: 1\n",
       "task.yaml:4:25: simulation.contact_threshold_mm (1) must be at least touch_distance"},
      {"planning:\n  planner: rrt\n  workspace_margin_mm: -1\n",
       "task.yaml:4:24: planning.workspace_margin_mm (-1) must be zero or more (m)"},
      {"planning:\n  push_depth_mm: -5\n",
       "task.yaml:3:18: planning.push_depth_mm (-5) must be zero or more (m)"},
      {"environment:\n  capture:\n    cloud: scan.pcd\n    outlier_stddev: 0\n",
       "task.yaml:5:21: environment.capture.outlier_stddev (0) must be positive"},
      {"environment:\n  capture:\n    cloud: scan.pcd\n    crop:\n      min: [0, 0, 0]\n"
       "      max: [1, 1, x]\n",
       "task.yaml:7:12: environment.capture.crop.max ([1, 1, x]) must be a list of three numbers"},
      {"environment:\n  planes:\n    - offset: 0\n      normal: [0, 0, 0]\n",
       "task.yaml:5:15: environment.planes[0].normal ([0, 0, 0]) must be a non-zero vector"},
      {"environment:\n  boxes:\n    - pose: {xyz: [0, 0, 0]}\n      size_mm: [10, 0, 10]\n",
       "task.yaml:5:16: environment.boxes[0].size_mm ([10, 0, 10]) must hold three positive"},
  };
  for (const auto& [body, message] : cases) {
    const std::string path = Task("object: parts/cap.yaml\n" + body);
    EXPECT_THAT([&] { LoadTaskFile(path); }, ThrowsMessage<InputError>(HasSubstr(message))) << body;
  }
}

// A default that another field makes invalid has no line of its own: the section is blamed.
TEST_F(TaskSpecTest, ADefaultMadeInvalidIsBlamedOnTheSection) {
  const std::string path = Task("object: parts/cap.yaml\nsimulation:\n  touch_distance_mm: 3\n");
  EXPECT_THAT([&] { LoadTaskFile(path); },
              ThrowsMessage<InputError>(
                  HasSubstr("task.yaml:3:3: simulation.contact_threshold (0.0025, the default) "
                            "must be at least touch_distance")));
}

TEST_F(TaskSpecTest, ALengthInMetresAndInMillimetresBothIsRefused) {
  const std::string path =
      Task("object: parts/cap.yaml\nsampling:\n  clearance: 0.01\n  clearance_mm: 10\n");
  EXPECT_THAT([&] { LoadTaskFile(path); },
              ThrowsMessage<InputError>(HasSubstr("task.yaml:4:17: sampling.clearance_mm (10) "
                                                  "must not be given together with "
                                                  "sampling.clearance")));
}

TEST_F(TaskSpecTest, AnUnknownSectionKeyGetsASuggestion) {
  const std::string path = Task("object: parts/cap.yaml\nfilter:\n  distanse_mm: 5\n");
  EXPECT_THAT(
      [&] { LoadTaskFile(path); },
      ThrowsMessage<InputError>(HasSubstr(
          "task.yaml:3:3: unknown key filter.distanse_mm (did you mean filter.distance_mm?)")));
}

// Every SimParams field has its own key now, lengths in m or mm.
TEST_F(TaskSpecTest, EverySimulationFieldIsReadable) {
  const TaskSpec task = LoadTaskFile(Task(R"(object: parts/cap.yaml
simulation:
  close_timeout: 3
  rest_speed: 0.002
  rest_time: 0.03
  max_body_speed: 9
  max_penetration_mm: 4
  penetration_time: 0.02
  crash_time: 0.06
  touch_distance_mm: 1.5
  contact_threshold: 0.003
  patch_time: 0.2
  shake_amplitude_mm: 10
  shake_frequency: 3
  collision_margin_mm: 2
  jaw_mass: 0.2
)"));
  const SimParams& s = task.simulation;
  EXPECT_EQ(s.close_timeout, 3);
  EXPECT_EQ(s.rest_speed, 0.002);
  EXPECT_EQ(s.rest_time, 0.03);
  EXPECT_EQ(s.max_body_speed, 9);
  EXPECT_EQ(s.max_penetration, 1e-3 * 4);
  EXPECT_EQ(s.penetration_time, 0.02);
  EXPECT_EQ(s.crash_time, 0.06);
  EXPECT_EQ(s.touch_distance, 1e-3 * 1.5);
  EXPECT_EQ(s.contact_threshold, 0.003);
  EXPECT_EQ(s.patch_time, 0.2);
  EXPECT_EQ(s.shake_amplitude, 1e-3 * 10);
  EXPECT_EQ(s.shake_frequency, 3);
  EXPECT_EQ(s.collision_margin, 1e-3 * 2);
  EXPECT_EQ(s.jaw_mass, 0.2);
  EXPECT_EQ(s.time_step, SimParams{}.time_step);
}

// The file's units become SI by one multiplication each, bit for bit as they always have.
TEST_F(TaskSpecTest, UnitsConvertBitForBit) {
  const TaskSpec task = LoadTaskFile(
      Task("object: parts/cap.yaml\napproach: {direction: [0, 3, 4], cone_deg: 33}\n"
           "sampling: {normal_tolerance_deg: 7, clearance_mm: 3}\nfilter: {angle_deg: 11}\n"));
  EXPECT_EQ(task.approach.cone_angle, M_PI / 180.0 * 33);
  EXPECT_EQ(task.approach.direction, Eigen::Vector3d(0, 3, 4).normalized());
  EXPECT_EQ(task.sampling.normal_tolerance, M_PI / 180.0 * 7);
  EXPECT_EQ(task.sampling.clearance, 1e-3 * 3);
  EXPECT_EQ(task.filter.angle, M_PI / 180.0 * 11);
  EXPECT_EQ(task.filter.distance, FilterParams{}.distance);
}

}  // namespace ge
