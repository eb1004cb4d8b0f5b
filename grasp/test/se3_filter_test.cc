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

// A grasp uniform in one region of grasp space: the TCP in the 20 mm cube at `corner`, the
// approach turned about z by up to a quarter turn (less than the half turn that swaps the
// jaws, so no two orientations of the region are the same grasp).
GraspRecord InRegion(std::int64_t id, const Eigen::Vector3d& corner, Rng* rng) {
  const Eigen::Vector3d p(rng->Uniform(0, 0.02), rng->Uniform(0, 0.02), rng->Uniform(0, 0.02));
  return At(id, corner + p, RotZ(rng->Uniform(0, M_PI / 2)));
}

TEST_P(Se3FilterShapeTest, KeptCountsFollowTheVolumeNotTheSamplingDensity) {
  // Two regions of equal volume, 100 mm apart (far beyond the filter's reach); region A is
  // drawn 10 times as often as B, interleaved as a biased sampler would produce them.
  const Eigen::Vector3d a_corner(0, 0, 0), b_corner(0.1, 0, 0);
  Rng rng(19, 0);
  std::vector<GraspRecord> grasps;
  std::int64_t drawn_in_a = 0;
  for (std::int64_t id = 0; id < 330'000; ++id) {
    const bool in_a = rng.Uniform() < 10.0 / 11.0;
    drawn_in_a += in_a;
    grasps.push_back(InRegion(id, in_a ? a_corner : b_corner, &rng));
  }
  const std::int64_t drawn_in_b = static_cast<std::int64_t>(grasps.size()) - drawn_in_a;
  ASSERT_NEAR(static_cast<double>(drawn_in_a) / static_cast<double>(drawn_in_b), 10.0, 0.5);

  const FilterParams params{0.005, 0.2618, GetParam()};
  std::int64_t kept_in_a = 0, kept_in_b = 0;
  for (const GraspRecord& g : FilterSe3(grasps, params)) {
    (g.X_OG.translation().x() < 0.05 ? kept_in_a : kept_in_b) += 1;
  }
  // The filter stops keeping grasps in a region once no new one fits between the kept ones:
  // the kept set is then a packing, whose size is set by the region's volume in grasp space
  // (same cube, same turn range, same filter) and not by how often it was drawn, so the 10:1
  // bias of the draws must shrink to about 1:1 (the bound: within 20 %). The greedy
  // filter nears its packing slowly in these four dimensions (with B at 10 draws per kept
  // grasp, A keeps a third more): B gets about a hundred.
  ASSERT_GT(kept_in_b, 100);
  EXPECT_LT(kept_in_b * 100, drawn_in_b);
  std::printf("drawn %lld : %lld, kept %lld : %lld\n", static_cast<long long>(drawn_in_a),
              static_cast<long long>(drawn_in_b), static_cast<long long>(kept_in_a),
              static_cast<long long>(kept_in_b));
  const double ratio = static_cast<double>(kept_in_a) / static_cast<double>(kept_in_b);
  EXPECT_GT(ratio, 1 / 1.2);
  EXPECT_LT(ratio, 1.2);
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
