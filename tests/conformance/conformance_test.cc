// Engine conformance (issue 18): the open gripper swept across a contact boundary, through the
// checks that pass targets (FCL, as the target check and the planner use it) and through the
// episode's Bullet world as its first step sees it. Outside a margin stated per case from what
// the two code paths do differently, both must say the same: contact, or none.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "engines.h"
#include "ge/core/gripper_file.h"
#include "ge/core/object_model.h"
#include "ge/core/reference.h"
#include "ge/core/task_spec.h"
#include "ge/scene_capture/scene_capture.h"
#include "ge/sim/convex_decomposition.h"
#include "gtest/gtest.h"

namespace ge::conformance {
namespace {

constexpr double kStep = 0.05e-3;  // m, between the samples of a sweep
// Where both engines are exact, what is left is Bullet's single precision and a sample on the
// boundary itself, which either may call touching: two steps.
constexpr double kNumerical = 2 * kStep;
// Bullet's margin on the part and the obstacles (none on the jaws and the base).
const double kMargin = SimParams{}.collision_margin;

const Eigen::Vector3d kX = Eigen::Vector3d::UnitX();
const Eigen::Vector3d kY = Eigen::Vector3d::UnitY();
const Eigen::Vector3d kZ = Eigen::Vector3d::UnitZ();

std::string Data(const std::string& file) { return std::string(GE_SOURCE_DIR) + "/data/" + file; }

GripperDesign Gripper(const std::string& name) {
  return LoadGripperFile(Data("grippers/" + name + ".yaml"));
}

// The gripper with its TCP at p_W (m), approaching along z_W and closing along y_W.
Eigen::Isometry3d GripperAt(const Eigen::Vector3d& p_W, const Eigen::Vector3d& y_W,
                            const Eigen::Vector3d& z_W) {
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear() << y_W.cross(z_W), y_W, z_W;
  X_WG.translation() = p_W;
  return X_WG;
}

// The table scene's target alone: the cylinder (r 20 mm, h 100 mm, 32 sides, a corner on
// +x) standing on the table at the origin, approached from the top.
TaskSpec TableCylinder() {
  TaskSpec task = LoadTaskFile(Data("tasks/table_cylinders.yaml"));
  task.neighbours.clear();
  return task;
}

// The same cylinder standing alone on the belt, approached from the side.
TaskSpec BeltCylinder() {
  TaskSpec task = LoadTaskFile(Data("tasks/belt_rotorcap.yaml"));
  task.object = LoadObjectFile(Data("objects/cylinder.yaml"));
  task.neighbours.clear();
  return task;
}

// A straight line of gripper poses across contact boundaries.
struct Sweep {
  const char* name;
  Eigen::Isometry3d X_WG0;  // at d = 0
  Eigen::Vector3d u_G;      // the direction of d, gripper frame (unit)
  double width{0};          // m, the grasp's: the jaws open to TargetOpening(width)
  double from{0};           // m, d's range; at `from` nothing touches
  double to{0};
  std::vector<double> changes;  // m, where the geometry starts or ends contact...
  double tolerance{0};          // m, ...as far as the case knows it
  double margin{0};             // m, about each of FCL's changes, where Bullet may differ
};

std::string Mm(double m) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f mm", m * 1e3);
  return text;
}

// Samples the sweep every kStep through both engines. FCL's verdicts change where the
// geometry says; Bullet's agree with them farther than the margin from every change.
void CheckSweep(const Engines& engines, const Sweep& s) {
  const int n = static_cast<int>(std::lround((s.to - s.from) / kStep)) + 1;
  std::vector<double> d(n), depth(n);
  std::vector<bool> fcl(n);
  GraspRecord grasp;
  grasp.width = s.width;
  const Eigen::Isometry3d X_OW = engines.task().X_WO.inverse();
  for (int i = 0; i < n; ++i) {
    d[i] = s.from + i * kStep;
    const Eigen::Isometry3d X_WG = s.X_WG0 * Eigen::Translation3d(d[i] * s.u_G);
    grasp.X_OG = X_OW * X_WG;
    fcl[i] = engines.TargetCheckCollides(grasp);
    EXPECT_EQ(engines.PlannerRejects(grasp), fcl[i]) << s.name << " at d = " << Mm(d[i]);
    depth[i] = engines.BulletDepth(grasp, X_WG);
  }
  ASSERT_FALSE(fcl.front()) << s.name;

  // Changes of verdict, halfway between the samples either side.
  auto changes = [&](auto&& contact) {
    std::vector<double> at;
    for (int i = 1; i < n; ++i) {
      if (contact(i) != contact(i - 1)) at.push_back(d[i] - kStep / 2);
    }
    return at;
  };
  const std::vector<double> fcl_changes = changes([&](int i) { return fcl[i]; });
  const std::vector<double> bullet_changes = changes([&](int i) { return depth[i] > 0; });
  ASSERT_EQ(fcl_changes.size(), s.changes.size()) << s.name;
  for (size_t k = 0; k < s.changes.size(); ++k) {
    EXPECT_NEAR(fcl_changes[k], s.changes[k], s.tolerance) << s.name << ", change " << k;
  }

  int inside = 0, inside_disagree = 0, outside_disagree = 0;
  double deepest_clear = 0;  // Bullet's, where FCL sees no contact
  std::ostringstream first;
  for (int i = 0; i < n; ++i) {
    const bool bullet = depth[i] > 0;
    if (!fcl[i]) deepest_clear = std::max(deepest_clear, depth[i]);
    const bool near = std::any_of(fcl_changes.begin(), fcl_changes.end(),
                                  [&](double c) { return std::abs(d[i] - c) <= s.margin; });
    if (near) {
      ++inside;
      inside_disagree += bullet != fcl[i];
    } else if (bullet != fcl[i] && outside_disagree++ == 0) {
      first << "d = " << Mm(d[i]) << ": FCL " << (fcl[i] ? "contact" : "clear")
            << ", Bullet's deepest penetration " << Mm(depth[i]);
    }
  }
  EXPECT_EQ(outside_disagree, 0) << s.name << ", margin " << Mm(s.margin) << ", first at "
                                 << first.str();
  std::string fcl_at, bullet_at;
  for (double c : fcl_changes) fcl_at += " " + Mm(c);
  for (double c : bullet_changes) bullet_at += " " + Mm(c);
  std::printf(
      "[conformance] %s: margin %s; contact changes at FCL%s, Bullet%s; %d of %d samples "
      "inside the margin disagree; Bullet's deepest penetration where FCL is clear %s\n",
      s.name, Mm(s.margin).c_str(), fcl_at.c_str(), bullet_at.c_str(), inside_disagree, inside,
      Mm(deepest_clear).c_str());
}

// Box jaws (FCL's box primitive, Bullet's hull of its corners; no margin on either side).
TEST(ConformanceTest, BoxJaw) {
  const Engines engines(TableCylinder(), Gripper("a_standard"), "");
  // Jaw 1's inner face onto the cylinder's +x edge, the jaws open 50 mm at mid-height: two
  // exact hulls, which Bullet clips without their margins.
  CheckSweep(engines, {"box jaw onto the part's side",
                       GripperAt({-0.005, 0, 0.06}, kX, -kZ),
                       -kY,
                       0.04,
                       -5e-3,
                       5e-3,
                       {0.0},
                       kStep,
                       kNumerical});
  // The tips, open 20 mm, down onto the cylinder's top face. The episode's part rests on its
  // margin (Bullet's hull-plane contact keeps it), one margin higher than the task puts it.
  CheckSweep(engines, {"box jaw onto the part's top",
                       GripperAt({0, 0, 0.12}, kX, -kZ),
                       kZ,
                       0.01,
                       -5e-3,
                       5e-3,
                       {0.0},
                       kStep,
                       kMargin + kNumerical});
  // The tips down onto the table beside the part: FCL's half-space, Bullet's plane, and a jaw
  // without margin.
  CheckSweep(engines, {"box jaw onto the table",
                       GripperAt({0.15, 0, 0.02}, kX, -kZ),
                       kZ,
                       0.04,
                       -5e-3,
                       5e-3,
                       {0.0},
                       kStep,
                       kNumerical});
}

// The V cutout (10 mm deep, 120 deg, at the TCP): FCL's jaw mesh, Bullet's convex prisms.
TEST(ConformanceTest, CutoutJaw) {
  // The belt scene with the cylinder as its part: from the side, the groove runs up the jaw,
  // along the standing cylinder, which sinks into it until it meets both flanks.
  const TaskSpec task = BeltCylinder();
  const GripperDesign gripper = Gripper("e_cutout");
  const Engines engines(task, gripper, "");
  // d is how far the cylinder's +x edge is past the jaw's inner face. A flank, whose normal
  // lies 90 deg - half the V's angle from x, meets the polygon at its support r_n along that
  // normal, with the centre r_n / sin(half angle) from the V's apex.
  const JawCutout& cut = gripper.jaw.cutout;
  const double r = 0.02, half = cut.angle / 2;
  double r_n = 0;
  for (int i = 0; i < 32; ++i) {
    r_n = std::max(r_n, r * std::cos(2 * M_PI * i / 32 - (M_PI / 2 - half)));
  }
  CheckSweep(engines, {"cutout jaw around the part's side",
                       GripperAt({-0.005, 0, 0.05}, kX, kY),
                       -kY,
                       0.04,
                       -2e-3,
                       12e-3,
                       {r + cut.depth - r_n / std::sin(half)},
                       kStep,
                       kNumerical});
}

// The 25 mm x 45 deg chamfer on the tip's outer edge: FCL's jaw mesh, Bullet's convex prisms.
TEST(ConformanceTest, ChamferJaw) {
  const GripperDesign gripper = Gripper("b_chamfered");
  const Engines engines(TableCylinder(), gripper, "");
  // Beside the part, the tips 10 mm below its top: jaw 1's chamfer, 10 mm out from the knife
  // edge there, onto the top rim's -x corner (a box jaw would meet it 15 mm earlier). The rim
  // stands one margin higher in the episode (see BoxJaw), which the chamfer meets
  // margin / tan(angle) earlier.
  CheckSweep(engines, {"chamfer jaw onto the part's rim",
                       GripperAt({-0.055, 0, 0.11}, kX, -kZ),
                       kY,
                       0.04,
                       -5e-3,
                       5e-3,
                       {0.0},
                       kStep,
                       kMargin / std::tan(gripper.jaw.chamfer_angle) + kNumerical});
}

// The Dolt's stem, a scanned plate 5.8 mm thick (x from -5.0 to 0.8 mm) standing on the belt:
// FCL's mesh, Bullet's HACD hulls, which may stand off the surface by up to the
// decomposition's concavity.
TEST(ConformanceTest, ThinPlate) {
  TaskSpec task = LoadTaskFile(Data("tasks/belt_dolt.yaml"));
  task.neighbours.clear();
  const double thickness = 0.0058, concavity = sim::DecompositionParams{}.concavity;
  // From the side, 90 mm up, above the T's bar; at d = 0 jaw 1's inner face (the jaws open to
  // the plate plus the clearance) is at the stem's +x face. The scan's faces are rough.
  const Eigen::Isometry3d X_WG0 =
      GripperAt({0.0008 - (thickness + task.sampling.clearance) / 2, -0.01, 0.09}, kX, kY);
  const double rough = 0.5e-3;
  {
    const Engines engines(task, Gripper("a_standard"), "");
    CheckSweep(engines, {"box jaw onto the plate",
                         X_WG0,
                         -kY,
                         thickness,
                         -4e-3,
                         4e-3,
                         {0.0},
                         rough,
                         concavity + kNumerical});
  }
  {
    // A 5 mm jaw through the plate and out of it: contact begins and ends.
    const GripperDesign flat = Gripper("c_flat");
    const Engines engines(task, flat, "");
    CheckSweep(engines, {"flat jaw through the plate",
                         X_WG0,
                         -kY,
                         thickness,
                         -4e-3,
                         15e-3,
                         {0.0, thickness + flat.JawDepth()},
                         rough,
                         concavity + kNumerical});
  }
}

// The gripper's base (FCL's box primitive, Bullet's hull of its corners in a kinematic body).
TEST(ConformanceTest, Base) {
  const TaskSpec task = BeltCylinder();
  const GripperDesign gripper = Gripper("a_standard");
  const Engines engines(task, gripper, "");
  // From the side, beside the part: the base, 40 mm tall, down onto the belt; the jaws, 20 mm
  // tall, meet it 10 mm later.
  CheckSweep(engines, {"base down onto the belt",
                       GripperAt({0.15, 0, gripper.base.width / 2}, kX, kY),
                       -kX,
                       0.04,
                       -5e-3,
                       15e-3,
                       {0.0},
                       kStep,
                       kNumerical});
}

// A fixed box of the cell (table_shelf's shelf board): FCL's box primitive, Bullet's hull of
// its corners without margin (a btBoxShape with its margin lost contacts deeper than 1 mm
// into boxes under 10 mm: see VoxelMap).
TEST(ConformanceTest, FixedBox) {
  TaskSpec task = LoadTaskFile(Data("tasks/table_shelf.yaml"));
  task.neighbours.clear();
  const Engines engines(task, Gripper("a_standard"), "");
  // The tips down onto the board's top face (z = 270 mm), away from its edges, and 15 mm into
  // the 20 mm board.
  CheckSweep(engines, {"box jaws down onto the shelf",
                       GripperAt({-0.2, 0, 0.29}, kX, -kZ),
                       kZ,
                       0.04,
                       -5e-3,
                       15e-3,
                       {0.0},
                       kStep,
                       kNumerical});
}

// The scanned table's 5 mm map: FCL's octree of the occupied cells, Bullet's merged boxes of
// the same voxels as hulls without margin. As btBoxShapes with the margin, Bullet lost the
// jaw's contact once it was 1 mm into a voxel and found it again 4 mm further (GJK and EPA):
// jaws passed through a scanned map unseen.
TEST(ConformanceTest, VoxelMap) {
  TaskSpec task =
      ExampleScanTask(1, std::string(GE_SOURCE_DIR) +
                             "/../shared/data/clouds/pcl_table_scene_mug_stereo_textured.pcd");
  scene::ResolveMap(&task, "");
  ASSERT_FALSE(task.environment.map.empty());
  const Engines engines(task, Gripper("a_standard"), "");
  // The jaws, open 55 mm and closing along x over the scanned mug's axis, come down into its
  // wall (r 42 mm; under the jaws, voxels up to 100 mm) from 30 mm above it. Their faces lie
  // between the voxels' planes: a face on one touches a voxel's face without overlap, which
  // FCL counts as contact and Bullet does not.
  const double voxel = task.environment.map.resolution;
  CheckSweep(engines, {"box jaws down into the scanned mug",
                       GripperAt({-0.01, -0.1125, 0.15}, kX, -kZ),
                       kZ,
                       0.045,
                       0,
                       40e-3,
                       {0.03},
                       voxel,
                       kNumerical});
  // Inside the mug, open 10 mm, the tips 20 mm below the rim: jaw 2's back out into the wall,
  // which leans in there, 2.5 mm away.
  CheckSweep(engines, {"box jaw out into the scanned mug's wall",
                       GripperAt({-0.0025, -0.1125, 0.1}, kX, -kZ),
                       -kY,
                       0.0,
                       0,
                       20e-3,
                       {0.0025},
                       voxel,
                       kNumerical});
}

}  // namespace
}  // namespace ge::conformance
