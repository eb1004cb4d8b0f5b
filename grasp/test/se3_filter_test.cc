#include "ge/grasp/se3_filter.h"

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

TEST(Se3FilterTest, RandomGraspsEndPairwiseApartAndMatchBruteForce) {
  std::vector<GraspRecord> grasps;
  Rng rng(5, 0);
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d p(rng.Uniform(0, 0.05), rng.Uniform(0, 0.05), rng.Uniform(0, 0.05));
    const Eigen::Quaterniond q(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1),
                               rng.Uniform(-1, 1));
    grasps.push_back(At(i, p, q.normalized().toRotationMatrix()));
  }
  const FilterParams params{0.01, 0.5};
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

TEST(Se3FilterTest, ZeroDistanceKeepsEverything) {
  const std::vector<GraspRecord> grasps = {At(0, {0, 0, 0}, RotZ(0)), At(1, {0, 0, 0}, RotZ(0))};
  EXPECT_EQ(FilterSe3(grasps, {0.0, 0.3}).size(), 2u);
}

}  // namespace
}  // namespace ge::grasp
