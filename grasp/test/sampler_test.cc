#include "ge/grasp/sampler.h"

#include "ge/core/geometry.h"
#include "ge/core/reference.h"
#include "gtest/gtest.h"

namespace ge::grasp {
namespace {

ObjectModel Box() { return MakeObjectModel("box", MakeBoxMesh({0.04, 0.06, 0.08}), 1, 0.5); }

// n samples.
SamplerParams Params(std::int64_t n) {
  SamplerParams p;
  p.n = n;
  p.count = "samples";
  return p;
}

ApproachSpec AnyDirection() {
  ApproachSpec a;
  a.cone_angle = M_PI;
  return a;
}

TEST(SamplerTest, BoxGraspsAreAntipodalFacePairs) {
  const SampleSet set =
      SampleGrasps(Box(), Eigen::Isometry3d::Identity(), AnyDirection(), Params(300), 0.1, 1, 2);
  ASSERT_EQ(set.grasps.size(), 300u);
  EXPECT_FALSE(set.exhausted);
  for (const GraspRecord& g : set.grasps) {
    EXPECT_NEAR(g.n_O1.dot(g.n_O2), -1.0, 1e-12);
    EXPECT_NEAR((g.p_O1 - g.p_O2).norm(), g.width, 1e-12);
    // Box widths are its three sizes.
    const double w = g.width;
    EXPECT_TRUE(std::abs(w - 0.04) < 1e-9 || std::abs(w - 0.06) < 1e-9 || std::abs(w - 0.08) < 1e-9)
        << w;
    const Eigen::Matrix3d R = g.X_OG.linear();
    EXPECT_TRUE((R.transpose() * R).isIdentity(1e-12));
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_TRUE(R.col(1).isApprox(g.n_O1, 1e-12));  // +y towards contact 1
    EXPECT_TRUE(g.X_OG.translation().isApprox(0.5 * (g.p_O1 + g.p_O2), 1e-12));
  }
}

TEST(SamplerTest, OpeningRejectsWideGrasps) {
  const SampleSet set =
      SampleGrasps(Box(), Eigen::Isometry3d::Identity(), AnyDirection(), Params(200), 0.05, 1, 1);
  for (const GraspRecord& g : set.grasps) EXPECT_NEAR(g.width, 0.04, 1e-9);
  EXPECT_GT(set.counts.too_wide, 0);
}

TEST(SamplerTest, ConeKeepsApproachesInsideAndCountsTheRest) {
  ApproachSpec top;  // straight down within 30 degrees
  top.cone_angle = M_PI / 6;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const SampleSet set = SampleGrasps(Box(), X_WO, top, Params(200), 0.1, 3, 2);
  ASSERT_EQ(set.grasps.size(), 200u);
  for (const GraspRecord& g : set.grasps) {
    EXPECT_LE(AngleBetween(X_WO.linear() * g.X_OG.linear().col(2), top.direction),
              top.cone_angle + 1e-12);
  }
  const SamplerCounts& c = set.counts;
  EXPECT_GT(c.outside_cone, 0);
  EXPECT_EQ(c.draws, c.accepted + c.no_exit + c.not_opposed + c.too_wide + c.outside_cone);
}

TEST(SamplerTest, SameSeedSameGraspsForAnyThreadCount) {
  const ObjectModel box = Box();
  const SampleSet one =
      SampleGrasps(box, Eigen::Isometry3d::Identity(), AnyDirection(), Params(500), 0.1, 9, 1);
  const SampleSet two =
      SampleGrasps(box, Eigen::Isometry3d::Identity(), AnyDirection(), Params(500), 0.1, 9, 2);
  const SampleSet other =
      SampleGrasps(box, Eigen::Isometry3d::Identity(), AnyDirection(), Params(500), 0.1, 10, 2);
  ASSERT_EQ(one.grasps.size(), two.grasps.size());
  for (size_t i = 0; i < one.grasps.size(); ++i) {
    EXPECT_EQ(one.grasps[i].id, two.grasps[i].id);
    EXPECT_EQ(one.grasps[i].X_OG.matrix(), two.grasps[i].X_OG.matrix());
  }
  EXPECT_NE(one.grasps[0].X_OG.matrix(), other.grasps[0].X_OG.matrix());
}

TEST(SamplerTest, WidthsOfABoxFollowTheAreasOfItsFacePairs) {
  // On the 40 x 60 x 80 mm box every draw is a sample: the ray from a face along its inward
  // normal leaves through the opposite face, anti-parallel, at most 80 mm away (the opening
  // is 100 mm), and the cone takes any approach. The width is the box's size along the face's
  // normal, so with points uniform by area each width's share is its face pair's share of
  // the surface: 40 mm on the 60 x 80 faces, 60 mm on 40 x 80, 80 mm on 40 x 60, i.e.
  // 4800 : 3200 : 2400 = 6/13 : 4/13 : 3/13 (0.462, 0.308, 0.231).
  const std::int64_t n = 100'000;
  const SampleSet set =
      SampleGrasps(Box(), Eigen::Isometry3d::Identity(), AnyDirection(), Params(n), 0.1, 19, 2);
  ASSERT_EQ(set.counts.accepted, n);
  EXPECT_EQ(set.counts.draws, n);
  const double widths[3] = {0.04, 0.06, 0.08};
  const double expected_share[3] = {6.0 / 13, 4.0 / 13, 3.0 / 13};
  std::int64_t count[3] = {0, 0, 0};
  for (const GraspRecord& g : set.grasps) {
    for (int k = 0; k < 3; ++k) count[k] += std::abs(g.width - widths[k]) < 1e-9;
  }
  EXPECT_EQ(count[0] + count[1] + count[2], n);
  // Within 3 % of each share: more than 5 binomial standard deviations at this n (the
  // smallest share's is sqrt(3/13 * 10/13 / n) = 0.0013, 0.6 % of it).
  for (int k = 0; k < 3; ++k) {
    const double share = static_cast<double>(count[k]) / static_cast<double>(n);
    EXPECT_NEAR(share, expected_share[k], 0.03 * expected_share[k]) << widths[k];
  }
}

TEST(SamplerTest, ImpossibleConeExhaustsTheBudget) {
  ApproachSpec cone;
  cone.cone_angle = 0;  // a single direction: no draw lands exactly on it
  SamplerParams p = Params(10);
  p.max_draws_per_sample = 20;
  const SampleSet set = SampleGrasps(Box(), Eigen::Isometry3d::Identity(), cone, p, 0.1, 1, 1);
  EXPECT_TRUE(set.exhausted);
  EXPECT_EQ(set.counts.draws, 200);
}

// A 40 x 60 x 80 mm box standing on a table (z = 0), grasped by the standard jaws.
struct BoxOnTable {
  ObjectModel box = Box();
  Eigen::Isometry3d X_WO{Eigen::Translation3d(0, 0, 0.04)};
  Environment table{{Plane{Eigen::Vector3d::UnitZ(), 0}}, {}, {}, "", std::nullopt, {}};
  collision::GripperGeometry gripper{ReferenceGrippers()[0]};
  TargetChecker checker{box, X_WO, table, gripper, 0.01};
};

TEST(SamplerTest, WithACheckerTheTargetsAreTheFreeSamplesInOrder) {
  const BoxOnTable scene;
  const SampleSet set =
      SampleGrasps(scene.box, scene.X_WO, AnyDirection(), Params(400), 0.1, 4, 2, &scene.checker);
  ASSERT_EQ(set.grasps.size(), 400u);
  std::vector<std::int64_t> free_ids;
  for (const GraspRecord& g : set.grasps) {
    if (!scene.checker.Collides(g)) free_ids.push_back(g.id);
  }
  std::vector<std::int64_t> target_ids;
  for (const GraspRecord& g : set.targets) target_ids.push_back(g.id);
  EXPECT_EQ(target_ids, free_ids);
  EXPECT_EQ(set.counts.targets, static_cast<std::int64_t>(set.targets.size()));
  // Every approach from below has the jaws in the table: some samples are not targets.
  EXPECT_LT(set.targets.size(), set.grasps.size());
  EXPECT_GT(set.targets.size(), 0u);
}

TEST(SamplerTest, CountingTargetsStopsAtTheNthTargetAndMatchesTheSampleRun) {
  const BoxOnTable scene;
  SamplerParams p = Params(150);
  p.count = "targets";
  const SampleSet by_targets =
      SampleGrasps(scene.box, scene.X_WO, AnyDirection(), p, 0.1, 4, 2, &scene.checker);
  ASSERT_EQ(by_targets.targets.size(), 150u);
  EXPECT_FALSE(by_targets.exhausted);
  // The last draw is the 150th target: the same draws counted as samples give the same set.
  EXPECT_EQ(by_targets.grasps.back().id, by_targets.targets.back().id);
  const SampleSet by_samples = SampleGrasps(
      scene.box, scene.X_WO, AnyDirection(),
      Params(static_cast<std::int64_t>(by_targets.grasps.size())), 0.1, 4, 1, &scene.checker);
  ASSERT_EQ(by_samples.targets.size(), 150u);
  EXPECT_EQ(by_samples.counts.draws, by_targets.counts.draws);
  for (size_t i = 0; i < 150; ++i) EXPECT_EQ(by_samples.targets[i].id, by_targets.targets[i].id);
}

TEST(SamplerTest, CountingTargetsReportsTheShortfallWhenTheBudgetRunsOut) {
  const BoxOnTable scene;
  SamplerParams p = Params(50);
  p.count = "targets";
  p.max_draws_per_sample = 1;  // 50 draws: fewer than 50 of them can be targets
  const SampleSet set =
      SampleGrasps(scene.box, scene.X_WO, AnyDirection(), p, 0.1, 4, 2, &scene.checker);
  EXPECT_TRUE(set.exhausted);
  EXPECT_EQ(set.counts.draws, 50);
  EXPECT_LT(set.targets.size(), 50u);
}

}  // namespace
}  // namespace ge::grasp
