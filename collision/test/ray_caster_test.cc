#include "ge/collision/ray_caster.h"

#include "gtest/gtest.h"

namespace ge::collision {
namespace {

TEST(RayCasterTest, RayThroughABoxHitsBothFacesInOrder) {
  const RayCaster caster(MakeBoxMesh({0.2, 0.1, 0.1}));
  std::vector<RayHit> hits;
  caster.CastAll({-1, 0.01, 0.02}, {1, 0, 0}, 0, 10, &hits);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_NEAR(hits[0].t, 0.9, 1e-12);
  EXPECT_NEAR(hits[1].t, 1.1, 1e-12);
  EXPECT_LT(caster.mesh().Normal(hits[0].triangle).x(), 0);  // entering the -x face
  EXPECT_GT(caster.mesh().Normal(hits[1].triangle).x(), 0);
}

TEST(RayCasterTest, RangeLimitsTheHits) {
  const RayCaster caster(MakeBoxMesh({0.2, 0.1, 0.1}));
  std::vector<RayHit> hits;
  caster.CastAll({-1, 0.013, 0.021}, {1, 0, 0}, 0, 1.0, &hits);
  EXPECT_EQ(hits.size(), 1u);
  caster.CastAll({-1, 0.013, 0.021}, {0, 1, 0}, 0, 10, &hits);
  EXPECT_TRUE(hits.empty());
}

TEST(RayCasterTest, RaysIntoAConvexSolidEnterThenLeave) {
  const TriangleMesh mesh = MakeCylinderMesh(0.05, 0.2, 200);
  const RayCaster caster(mesh);
  std::vector<RayHit> hits;
  for (int i = 0; i < 50; ++i) {
    const double a = 0.37 * i;
    const Eigen::Vector3d o(std::cos(a), std::sin(a), 0.001 + 0.004 * i);
    const Eigen::Vector3d d = (Eigen::Vector3d(0.01, -0.02, 0.1) - o).normalized();
    caster.CastAll(o, d, 0, 10, &hits);
    // A convex solid: a ray aimed at an inside point enters it once and leaves it once.
    ASSERT_EQ(hits.size(), 2u) << i;
    EXPECT_LT(mesh.Normal(hits[0].triangle).dot(d), 0);
    EXPECT_GT(mesh.Normal(hits[1].triangle).dot(d), 0);
    EXPECT_LT(hits[0].t, hits[1].t);
  }
}

TEST(RayCasterTest, ContainsByParity) {
  const RayCaster caster(MakeCylinderMesh(0.05, 0.2, 64));
  EXPECT_TRUE(caster.Contains({0, 0, 0.1}));
  EXPECT_TRUE(caster.Contains({0.04, 0, 0.01}));
  EXPECT_FALSE(caster.Contains({0.06, 0, 0.1}));
  EXPECT_FALSE(caster.Contains({0, 0, 0.21}));
}

}  // namespace
}  // namespace ge::collision
