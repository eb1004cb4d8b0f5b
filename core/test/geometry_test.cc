#include "ge/core/geometry.h"

#include "gtest/gtest.h"

namespace ge {
namespace {

TEST(GeometryTest, RotationAngleIsAccurateNearZeroAndPi) {
  for (double a : {0.0, 1e-8, 0.3, M_PI / 2, M_PI - 1e-7, M_PI}) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(a, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    EXPECT_NEAR(RotationAngle(R), a, 1e-7) << a;
  }
}

TEST(GeometryTest, AngleBetweenIgnoresLength) {
  EXPECT_NEAR(AngleBetween({1, 0, 0}, {0, 5, 0}), M_PI / 2, 1e-15);
  EXPECT_NEAR(AngleBetween({1, 0, 0}, {-2, 0, 0}), M_PI, 1e-15);
  EXPECT_NEAR(AngleBetween({1, 1, 0}, {3, 3, 0}), 0.0, 1e-15);
}

}  // namespace
}  // namespace ge
