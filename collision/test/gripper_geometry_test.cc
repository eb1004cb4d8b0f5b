#include "ge/collision/gripper_geometry.h"

#include "ge/core/reference.h"
#include "gtest/gtest.h"

namespace ge::collision {
namespace {

GripperDesign Standard() { return ReferenceGrippers()[0]; }  // a: 100 x 20 x 25 mm

TEST(GripperGeometryTest, JawsFaceEachOtherAcrossTheOpening) {
  const GripperDesign g = Standard();
  // Jaw 1's inner face (J: y = 0) lies at G: y = +opening/2, and its body beyond it.
  const Eigen::Vector3d inner1 = X_GJ1(g, 0.06) * Eigen::Vector3d(0, 0, 0);
  const Eigen::Vector3d outer1 = X_GJ1(g, 0.06) * Eigen::Vector3d(0, 0.025, 0);
  EXPECT_TRUE(inner1.isApprox(Eigen::Vector3d(0, 0.03, 0.02)));
  EXPECT_GT(outer1.y(), inner1.y());
  const Eigen::Vector3d inner2 = X_GJ2(g, 0.06) * Eigen::Vector3d(0, 0, 0);
  const Eigen::Vector3d outer2 = X_GJ2(g, 0.06) * Eigen::Vector3d(0, 0.025, 0);
  EXPECT_TRUE(inner2.isApprox(Eigen::Vector3d(0, -0.03, 0.02)));
  EXPECT_LT(outer2.y(), inner2.y());
  // Both tips point along +z, tcp_offset ahead of the TCP.
  EXPECT_NEAR((X_GJ2(g, 0.06) * Eigen::Vector3d(0, 0, -0.1)).z(), -0.08, 1e-15);
}

TEST(GripperGeometryTest, BaseSitsBehindTheJaws) {
  const GripperDesign g = Standard();
  const Eigen::Vector3d size = BaseSize(g);
  EXPECT_NEAR(size.y(), 0.1 + 2 * 0.025, 1e-15);
  const double base_top = X_GBase(g).translation().z() + size.z() / 2;
  EXPECT_NEAR(base_top, g.tcp_offset - g.jaw.length, 1e-15);
}

TEST(GripperGeometryTest, PlacesThreePartsWithInteriorPointsInside) {
  const GripperGeometry geometry(Standard());
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.translation() = Eigen::Vector3d(1, 2, 3);
  const auto parts = geometry.Place(X_WG, 0.05);
  const auto points = geometry.InteriorPoints(X_WG, 0.05);
  ASSERT_EQ(parts.size(), 3u);
  ASSERT_EQ(points.size(), 3u);
  // The jaw interior point is inside the jaw box: |y| between the inner face and the back.
  const Eigen::Vector3d p1 = X_WG.inverse() * points[0];
  EXPECT_GT(p1.y(), 0.025);
  EXPECT_LT(p1.y(), 0.025 + 0.025);
  EXPECT_LT(p1.z(), 0.02);
  EXPECT_GT(p1.z(), 0.02 - 0.1);
}

}  // namespace
}  // namespace ge::collision
