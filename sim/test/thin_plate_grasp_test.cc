#include <string>

#include "episode_phases.h"
#include "ge/core/geometry.h"
#include "ge/core/gripper_file.h"
#include "ge/sim/grasp_sim.h"
#include "gtest/gtest.h"

namespace ge::sim {
namespace {

constexpr double kPlate = 0.005;  // m, the plate's thickness along x

// A 5 x 60 x 60 mm plate (0.2 kg) standing on a table (z = 0), Bullet's margin `margin` (m).
TaskSpec PlateTask(double margin) {
  TaskSpec task;
  TriangleMesh plate = MakeBoxMesh({kPlate, 0.06, 0.06});
  Eigen::Isometry3d up = Eigen::Isometry3d::Identity();
  up.translation() = Eigen::Vector3d(0, 0, 0.03);
  plate.Transform(up);  // base on z = 0 of the part frame
  task.object = MakeObjectModel("plate", plate, 0.2, 0.5);
  task.environment.planes.push_back({Eigen::Vector3d::UnitZ(), 0.0});
  task.simulation.collision_margin = margin;
  return task;
}

// Across the plate, TCP 40 mm up, approach straight down.
GraspRecord AcrossThePlate() {
  GraspRecord grasp;
  grasp.p_O1 = {kPlate / 2, 0, 0.04};
  grasp.p_O2 = {-kPlate / 2, 0, 0.04};
  grasp.n_O1 = {1, 0, 0};
  grasp.n_O2 = {-1, 0, 0};
  grasp.width = kPlate;
  grasp.X_OG.linear() << 0, 1, 0, 1, 0, 0, 0, 0, -1;  // x = y cross z, y = +x, z = down
  grasp.X_OG.translation() = Eigen::Vector3d(0, 0, 0.04);
  return grasp;
}

struct PlateGrasp {
  Outcome outcome{Outcome::kFailure};
  std::string why;  // the reason and the note, for failure messages
  double gap{0};    // m, between the jaws' inner faces at the end of the hold
};

// One episode of a reference jaw on the plate, run phase by phase to read the jaws' gap.
PlateGrasp Grasp(const std::string& jaw, double margin) {
  const SimModel model(
      PlateTask(margin),
      LoadGripperFile(std::string(GE_SOURCE_DIR) + "/data/grippers/" + jaw + ".yaml"), "");
  const internal::WorkspaceShapes shapes(model.data());
  internal::Episode e(model.data(), shapes, AcrossThePlate(), {});
  if (Approach(&e) && Close(&e) && Squeeze(&e) && Lift(&e) && Hold(&e)) Measure(&e);
  const double gap = e.world.JawTravel();
  const EpisodeOutcome out = Finish(&e);
  return {out.record.outcome, std::string(ToString(out.record.reason)) + " " + out.note, gap};
}

TEST(ThinPlateGraspTest, EveryReferenceJawLiftsAFiveMillimetrePlate) {
  for (const char* jaw : {"a_standard", "b_chamfered", "c_flat", "d_square", "e_cutout",
                          "f_chamfered_cutout", "g_clumsy"}) {
    const PlateGrasp g = Grasp(jaw, SimParams{}.collision_margin);
    EXPECT_EQ(g.outcome, Outcome::kSuccess) << jaw << ": " << g.why;
  }
}

// Jaws and part are hulls, which Bullet clips against each other without their margins;
// the jaws carry no margin, so against planes and boxes they are their true size too. Every
// jaw, a box or a decomposed shape, stops at the plate's faces whatever the margin.
TEST(ThinPlateGraspTest, EveryJawStopsAtThePlatesFacesWhateverTheMargin) {
  for (const char* jaw : {"a_standard", "b_chamfered", "c_flat", "e_cutout"}) {
    for (double margin : {0.0005, 0.001, 0.002}) {
      const PlateGrasp g = Grasp(jaw, margin);
      EXPECT_NEAR(g.gap, kPlate, 1e-4) << jaw << ", margin " << margin;
      EXPECT_EQ(g.outcome, Outcome::kSuccess) << jaw << ": " << g.why;
    }
  }
}

}  // namespace
}  // namespace ge::sim
