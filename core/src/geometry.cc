#include "ge/core/geometry.h"

#include <algorithm>
#include <cmath>

namespace ge {

Eigen::Isometry3d PoseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = xyz;
  return X;
}

double RotationAngle(const Eigen::Matrix3d& R) {
  // atan2 of the axis-angle sine and cosine is accurate near 0 and pi, unlike acos.
  const double c = 0.5 * (R.trace() - 1.0);
  const Eigen::Vector3d s(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  return std::atan2(0.5 * s.norm(), c);
}

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

Eigen::Isometry3d Interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double t) {
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = qa.slerp(t, qb).toRotationMatrix();
  X.translation() = (1 - t) * a.translation() + t * b.translation();
  return X;
}

}  // namespace ge
