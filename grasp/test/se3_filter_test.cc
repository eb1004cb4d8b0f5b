#include "ge/grasp/se3_filter.h"

#include <cstdio>

#include "ge/core/random.h"
#include "gtest/gtest.h"

namespace ge::grasp {
namespace {

GraspRecord At(std::int64_t id, const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  GraspRecord g;
  g.id = id;
  g.X_OG.linear() = R;
  g.X_OG.translation() = p;
  return g;
}

Eigen::Matrix3d RotZ(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

TEST(Se3FilterTest, HalfTurnAboutTheApproachIsTheSameGrasp) {
  const Eigen::Isometry3d A = At(0, {0, 0, 0}, RotZ(0.1)).X_OG;
  const Eigen::Isometry3d B = At(0, {0, 0, 0}, RotZ(0.1 + M_PI)).X_OG;
  EXPECT_NEAR(GraspAngle(A, B), 0.0, 1e-12);
  const Eigen::Isometry3d C = At(0, {0, 0, 0}, RotZ(0.1 + M_PI / 2)).X_OG;
  EXPECT_NEAR(GraspAngle(A, C), M_PI / 2, 1e-12);
}

TEST(Se3FilterTest, KeepsTheFirstOfNearbyGraspsOnly) {
  const FilterParams params{0.005, 0.2618};
  const std::vector<GraspRecord> grasps = {
      At(0, {0, 0, 0}, RotZ(0)), At(1, {0.003, 0, 0}, RotZ(0.1)),  // near in both: dropped
      At(2, {0.003, 0, 0}, RotZ(0.5)),                             // far in angle: kept
      At(3, {0.006, 0, 0}, RotZ(0.05)),  // far in distance from 0, near 1 (dropped): kept
  };
  const std::vector<GraspRecord> kept = FilterSe3(grasps, params);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_EQ(kept[0].id, 0);
  EXPECT_EQ(kept[1].id, 2);
  EXPECT_EQ(kept[2].id, 3);
}

// Positions uniform in a 50 mm cube; orientations from normalised uniform quaternions.
std::vector<GraspRecord> RandomGrasps(int n, std::uint64_t seed) {
  std::vector<GraspRecord> grasps;
  Rng rng(seed, 0);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p(rng.Uniform(0, 0.05), rng.Uniform(0, 0.05), rng.Uniform(0, 0.05));
    const Eigen::Quaterniond q(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1),
                               rng.Uniform(-1, 1));
    grasps.push_back(At(i, p, q.normalized().toRotationMatrix()));
  }
  return grasps;
}

class Se3FilterShapeTest : public ::testing::TestWithParam<const char*> {};

TEST_P(Se3FilterShapeTest, RandomGraspsEndPairwiseApartAndMatchBruteForce) {
  const std::vector<GraspRecord> grasps = RandomGrasps(3000, 5);
  const FilterParams params{0.01, 0.5, GetParam()};
  const std::vector<GraspRecord> kept = FilterSe3(grasps, params);
  ASSERT_GT(kept.size(), 10u);
  ASSERT_LT(kept.size(), grasps.size());
  for (size_t i = 0; i < kept.size(); ++i) {
    for (size_t j = i + 1; j < kept.size(); ++j) {
      ASSERT_FALSE(TooClose(kept[i], kept[j], params)) << kept[i].id << " " << kept[j].id;
    }
  }
  // The greedy rule, brute force: a grasp is kept iff no earlier kept grasp is too close.
  std::vector<GraspRecord> expected;
  for (const GraspRecord& g : grasps) {
    bool keep = true;
    for (const GraspRecord& k : expected) keep = keep && !TooClose(g, k, params);
    if (keep) expected.push_back(g);
  }
  ASSERT_EQ(kept.size(), expected.size());
  for (size_t i = 0; i < kept.size(); ++i) EXPECT_EQ(kept[i].id, expected[i].id);
}

INSTANTIATE_TEST_SUITE_P(Shapes, Se3FilterShapeTest, ::testing::Values("ball", "box"));

TEST(Se3FilterTest, TheBoxComparesEachPositionAxisAndTheAxisAngleComponents) {
  const FilterParams box{0.005, 0.2618, "box"};
  const GraspRecord a = At(0, {0, 0, 0}, RotZ(0.3));
  // 4 mm along each axis: outside the 5 mm ball (6.9 mm away), inside the box.
  EXPECT_TRUE(TooClose(a, At(1, {0.004, 0.004, 0.004}, RotZ(0.3)), box));
  EXPECT_FALSE(TooClose(a, At(1, {0.004, 0.004, 0.004}, RotZ(0.3)), {0.005, 0.2618, "ball"}));
  EXPECT_FALSE(TooClose(a, At(1, {0.0051, 0, 0}, RotZ(0.3)), box));
  // Same axis, angles 0.2 rad apart: within 15 deg; 0.27 rad apart: not.
  EXPECT_TRUE(TooClose(a, At(1, {0, 0, 0}, RotZ(0.5)), box));
  EXPECT_FALSE(TooClose(a, At(1, {0, 0, 0}, RotZ(0.57)), box));
  // The jaws swapped (half a turn about the approach) is another grasp for the box.
  EXPECT_FALSE(TooClose(a, At(1, {0, 0, 0}, RotZ(0.3 + M_PI)), box));
  // Same angle, axes 0.2 apart in x: above 2 sin(15 deg / 4) = 0.1308.
  const Eigen::Matrix3d tilted =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 0, 1).normalized()).toRotationMatrix();
  EXPECT_FALSE(TooClose(a, At(1, {0, 0, 0}, tilted), box));
}

TEST(Se3FilterTest, TheBallDoesNotDependOnThePartFrameAndTheBoxDoes) {
  // The same grasps written in a part frame turned by R: the ball keeps exactly the same
  // grasps, since distances and relative rotations do not change; the box's axis-angle
  // components do.
  const std::vector<GraspRecord> grasps = RandomGrasps(3000, 6);
  const Eigen::Isometry3d R(Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()));
  std::vector<GraspRecord> turned = grasps;
  for (GraspRecord& g : turned) g.X_OG = R * g.X_OG;
  auto ids = [](const std::vector<GraspRecord>& kept) {
    std::vector<std::int64_t> out;
    for (const GraspRecord& g : kept) out.push_back(g.id);
    return out;
  };
  const FilterParams ball{0.01, 0.5, "ball"}, box{0.01, 0.5, "box"};
  EXPECT_EQ(ids(FilterSe3(grasps, ball)), ids(FilterSe3(turned, ball)));
  const std::vector<std::int64_t> box_ids = ids(FilterSe3(grasps, box));
  const std::vector<std::int64_t> turned_box_ids = ids(FilterSe3(turned, box));
  EXPECT_NE(box_ids, turned_box_ids);
  std::printf("kept of 3000: ball %zu in both frames; box %zu, turned %zu\n",
              FilterSe3(grasps, ball).size(), box_ids.size(), turned_box_ids.size());
}

TEST(Se3FilterTest, ZeroDistanceKeepsEverything) {
  const std::vector<GraspRecord> grasps = {At(0, {0, 0, 0}, RotZ(0)), At(1, {0, 0, 0}, RotZ(0))};
  EXPECT_EQ(FilterSe3(grasps, {0.0, 0.3}).size(), 2u);
}

}  // namespace
}  // namespace ge::grasp
