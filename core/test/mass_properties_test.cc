#include "ge/core/mass_properties.h"

#include "gtest/gtest.h"

namespace ge {
namespace {

TEST(MassPropertiesTest, OffsetRotatedBoxMatchesTheAnalyticTensor) {
  const Eigen::Vector3d size(0.1, 0.2, 0.3);
  TriangleMesh box = MakeBoxMesh(size);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.5, -0.25, 1.0);
  box.Transform(X);
  const double m = 2.0;
  const MassProperties mp = ComputeMassProperties(box, m);
  EXPECT_NEAR(mp.volume, size.prod(), 1e-14);
  EXPECT_TRUE(mp.com.isApprox(X.translation(), 1e-12));
  const Eigen::Vector3d principal(m / 12 * (size.y() * size.y() + size.z() * size.z()),
                                  m / 12 * (size.x() * size.x() + size.z() * size.z()),
                                  m / 12 * (size.x() * size.x() + size.y() * size.y()));
  const Eigen::Matrix3d expected = X.linear() * principal.asDiagonal() * X.linear().transpose();
  EXPECT_TRUE(mp.inertia.isApprox(expected, 1e-10)) << mp.inertia << "\nvs\n" << expected;
}

TEST(MassPropertiesTest, CylinderConvergesToTheAnalyticTensor) {
  const double r = 0.03, h = 0.12, m = 1.5;
  const MassProperties mp = ComputeMassProperties(MakeCylinderMesh(r, h, 512), m);
  EXPECT_NEAR(mp.volume, M_PI * r * r * h, 1e-4 * M_PI * r * r * h);
  EXPECT_NEAR(mp.com.z(), h / 2, 1e-12);
  EXPECT_NEAR(mp.com.head<2>().norm(), 0.0, 1e-12);
  const double i_axis = m * r * r / 2;
  const double i_across = m * (3 * r * r + h * h) / 12;
  EXPECT_NEAR(mp.inertia(2, 2), i_axis, 1e-3 * i_axis);
  EXPECT_NEAR(mp.inertia(0, 0), i_across, 1e-3 * i_across);
  EXPECT_NEAR(mp.inertia(1, 1), i_across, 1e-3 * i_across);
  EXPECT_NEAR(mp.inertia(0, 1), 0.0, 1e-9);
}

}  // namespace
}  // namespace ge
