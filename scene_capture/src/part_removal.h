#pragma once

#include <cstdint>
#include <vector>

#include "ge/scene_capture/scene_capture.h"

namespace ge::scene::internal {

/// Removes the points (task frame W) inside any of `parts` or within `tolerance` (m) of its
/// surface. Returns how many were removed; the others keep their order.
std::int64_t RemovePartPoints(const std::vector<PlacedMesh>& parts, double tolerance,
                              std::vector<Eigen::Vector3d>* points_W);

/// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5).
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace ge::scene::internal
