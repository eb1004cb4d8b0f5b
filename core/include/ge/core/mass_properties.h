#pragma once

#include <Eigen/Core>

#include "ge/core/mesh.h"

namespace ge {

struct MassProperties {
  double volume{0};                                      // m^3
  Eigen::Vector3d com{Eigen::Vector3d::Zero()};          // centre of mass, mesh frame (m)
  Eigen::Matrix3d inertia{Eigen::Matrix3d::Identity()};  // about the com, mesh axes (kg m^2)
};

/// Volume, centre of mass and inertia of a closed, outward-wound mesh of uniform density
/// and total `mass` (kg), from the divergence theorem over signed tetrahedra.
MassProperties ComputeMassProperties(const TriangleMesh& mesh, double mass);

}  // namespace ge
