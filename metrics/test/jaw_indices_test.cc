#include "ge/metrics/jaw_indices.h"

#include <cmath>

#include "ge/core/jaw_mesh.h"
#include "gtest/gtest.h"

namespace ge::metrics {
namespace {

constexpr double kForce = 50;  // N

JawParams BoxJaw() {
  JawParams jaw;
  jaw.length = 0.1;
  jaw.width = 0.02;
  jaw.depth = 0.025;
  return jaw;
}

JawParams VCutJaw(double cut_depth) {
  JawParams jaw = BoxJaw();
  jaw.cutout.type = CutoutType::kPrismatic;
  jaw.cutout.depth = cut_depth;
  jaw.cutout.angle = M_PI / 2;
  jaw.cutout.position = 0.03;
  return jaw;
}

constexpr double kTcp = 0.02;  // m behind the tip

// A plain box jaw peaks at its base with the beam formula's 6 F a / (W D^2), a the load's
// lever.
TEST(JawStressTest, APlainBoxJawMatchesTheBeamFormula) {
  const JawParams jaw = BoxJaw();
  const JawStress s = CantileverStress(MakeJawMesh(jaw), kForce, kTcp);
  const double beam = 6 * kForce * (jaw.length - kTcp) / (jaw.width * jaw.depth * jaw.depth);
  EXPECT_NEAR(s.max, beam, 0.01 * beam);
  EXPECT_LE(s.max, beam);
  EXPECT_NEAR(s.at, -jaw.length, 0.001);
  // Stress is linear in the force.
  EXPECT_NEAR(CantileverStress(MakeJawMesh(jaw), 2 * kForce, kTcp).max, 2 * s.max, 1e-9 * s.max);
}

// A knife-edge chamfer (jaw b's) thins only the sections ahead of the TCP, where the
// bending moment is small: loaded at the TCP it is as strong as the box. Loaded at the
// knife's edge itself the stress has no bound, and grows as the sections get nearer it.
TEST(JawStressTest, AKnifeEdgeIsAsStrongAsTheBoxBehindTheTcp) {
  JawParams knife = BoxJaw();
  knife.chamfer_depth = knife.depth;
  knife.chamfer_angle = M_PI / 4;
  const double box = CantileverStress(MakeJawMesh(BoxJaw()), kForce, kTcp).max;
  EXPECT_NEAR(CantileverStress(MakeJawMesh(knife), kForce, kTcp).max, box, 1e-9 * box);
  const double coarse = CantileverStress(MakeJawMesh(knife), kForce, 0, 100).max;
  const double fine = CantileverStress(MakeJawMesh(knife), kForce, 0, 400).max;
  EXPECT_GT(coarse, box);
  EXPECT_GT(fine, 3 * coarse);
}

// A cutout thins the sections it crosses: a deeper one raises the stress, and one deep
// enough moves the peak from the base to the cut, where the beam formula holds on what is
// left of the jaw's depth.
TEST(JawStressTest, ADeeperCutoutRaisesTheStress) {
  const JawStress shallow = CantileverStress(MakeJawMesh(VCutJaw(0.010)), kForce, 0);
  const JawStress deep = CantileverStress(MakeJawMesh(VCutJaw(0.015)), kForce, 0);
  const JawStress box = CantileverStress(MakeJawMesh(BoxJaw()), kForce, 0);
  EXPECT_NEAR(shallow.max, box.max, 1e-9 * box.max);  // the base still governs
  EXPECT_GT(deep.max, 1.5 * box.max);
  EXPECT_NEAR(deep.at, -0.03, 0.002);
  const double left = 0.025 - 0.015;
  const double at_cut = 6 * kForce * 0.03 / (0.02 * left * left);
  EXPECT_NEAR(deep.max, at_cut, 0.05 * at_cut);
}

TEST(JawStressTest, IndicesFallFromOneToZeroAtTheirLimits) {
  EXPECT_DOUBLE_EQ(StressIndex(0, 25e6), 1);
  EXPECT_DOUBLE_EQ(StressIndex(10e6, 25e6), 0.6);
  EXPECT_DOUBLE_EQ(StressIndex(30e6, 25e6), 0);
  // A pair of 100 x 20 x 25 mm jaws is 100 cm^3, as their mesh says.
  const double pair = 2 * MakeJawMesh(BoxJaw()).SignedVolume();
  EXPECT_NEAR(pair, 100e-6, 1e-12);
  EXPECT_NEAR(VolumeIndex(pair, 200e-6), 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(VolumeIndex(pair, 50e-6), 0);
}

// A gripper's indices: its jaw at its force on its TCP, against its limits.
TEST(JawStressTest, AGrippersIndicesUseItsForceTcpAndLimits) {
  GripperDesign g;
  g.jaw = BoxJaw();
  g.max_force = kForce;
  g.tcp_offset = kTcp;
  g.stress_limit = 25e6;
  g.volume_limit = 200e-6;
  const JawIndices indices = JawIndicesOf(g);
  EXPECT_DOUBLE_EQ(indices.stress.max, CantileverStress(MakeJawMesh(g.jaw), kForce, kTcp).max);
  EXPECT_DOUBLE_EQ(indices.stress_index, StressIndex(indices.stress.max, 25e6));
  EXPECT_NEAR(indices.stress_index, 1 - 1.92e6 / 25e6, 1e-3);
  EXPECT_NEAR(indices.volume, 100e-6, 1e-12);
  EXPECT_NEAR(indices.volume_index, 0.5, 1e-9);
}

}  // namespace
}  // namespace ge::metrics
