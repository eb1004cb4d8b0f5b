#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ge {

/// A fixed box: full extents (m) along its own axes, centred at X_WB.
struct Box {
  Eigen::Vector3d size{Eigen::Vector3d::Ones()};
  Eigen::Isometry3d X_WB{Eigen::Isometry3d::Identity()};
};

/// Half-space below a plane: points p with normal.dot(p) <= offset are solid.
struct Plane {
  Eigen::Vector3d normal{Eigen::Vector3d::UnitZ()};
  double offset{0};
};

/// The pose at `xyz` (m) turned by roll, pitch, yaw (rad) about fixed x, y, z: the YAML
/// files' {xyz, rpy_deg}.
Eigen::Isometry3d PoseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);

/// Rotation angle (rad) of R, in [0, pi].
double RotationAngle(const Eigen::Matrix3d& R);

/// Angle (rad) between two vectors, in [0, pi]; either may be non-unit.
double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// The pose a fraction t (0..1) of the way from a to b: translation linear, rotation slerp.
Eigen::Isometry3d Interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double t);

}  // namespace ge
