#pragma once

#include <string>
#include <vector>

#include "ge/core/mesh.h"
#include "ge/core/occupancy_map.h"

// Helpers shared by the scene_capture tests: scratch directories, a ray-cast depth
// renderer and surface samples of boxes.
namespace ge::scene::testing {

/// The real stereo scan of a table with a mug (640 x 480, binary_compressed, NaNs).
std::string RealScanPath();

/// A fresh, empty directory under the system temporary directory.
std::string FreshDir(const std::string& name);

/// The meshes of `boxes` (full extents, poses X_WB) as one mesh in W.
struct PlacedBox {
  Eigen::Vector3d size;
  Eigen::Isometry3d X_WB{Eigen::Isometry3d::Identity()};
};
TriangleMesh BoxesMesh(const std::vector<PlacedBox>& boxes);

/// Depth (m along the optical axis z, 0 where the ray misses) of `mesh_W`, one ray per
/// pixel from a pinhole camera at X_WC (x right, y down, z forward); row-major.
std::vector<float> RenderDepth(const TriangleMesh& mesh_W, const Eigen::Isometry3d& X_WC,
                               const CameraIntrinsics& k, int width, int height);

/// A camera looking straight down (-z of W) from `height` above the origin of W.
Eigen::Isometry3d LookDown(double height);

/// Points on a grid of `spacing` (m) over the faces of a box, in W.
std::vector<Eigen::Vector3d> SampleBoxSurface(const PlacedBox& box, double spacing);

/// Distance from p to the closest point of `mesh` (brute force).
double DistanceToMesh(const TriangleMesh& mesh, const Eigen::Vector3d& p);

}  // namespace ge::scene::testing
