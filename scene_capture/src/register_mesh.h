#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>

#include "ge/core/mesh.h"
#include "pcl_stages.h"

// Locates a known part in a scan: its mesh, registered to the scene's points by PCL
// (FPFH features, SampleConsensusPrerejective, point-to-plane ICP). PCL stays in the .cc.
namespace ge::scene::internal {

/// Lengths in metres.
struct MeshRegistrationParams {
  double voxel{0.005};           // spacing of the mesh's surface samples and of the scene
  double inlier_distance{0.01};  // a scene point this close to the placed mesh is an inlier
  double max_rms{0.004};         // largest RMS distance of the inliers accepted
  double min_fitness{0.5};       // least share of the visible model samples matched (below)
  std::uint64_t seed{1};         // seeds the surface samples and RANSAC: same input, same pose
};

struct MeshRegistration {
  bool found{false};
  Eigen::Isometry3d X_WM{Eigen::Isometry3d::Identity()};  // the mesh frame M in the scene W
  std::int64_t inliers{0};  // scene points within inlier_distance of the placed mesh
  double rms{0};            // m, their RMS distance to it
  /// The share of the model's visible samples (facing the sensor, not hidden by the part
  /// itself) with a scene point within inlier_distance. Other objects hiding the part
  /// lower it.
  double fitness{0};
  std::string reason;  // when !found: why, for the user
};

/// Where `mesh` (frame M) sits among `scene_W`: a scan's points above its supporting plane
/// z = 0, voxel-downsampled at about params.voxel, seen from `sensor_W`. Poses that sink the
/// part more than inlier_distance below the plane are ruled out. The best pose found is
/// returned even when it is rejected (found = false) by max_rms or min_fitness.
/// Deterministic for a seed: calls srand(seed) (PCL's RANSAC draws from rand()) under a lock
/// that all calls share, so concurrent calls serialise their RANSAC; other users of rand()
/// in the process during a call would change its draws.
MeshRegistration RegisterMesh(const Points& scene_W, const TriangleMesh& mesh,
                              const Eigen::Vector3d& sensor_W,
                              const MeshRegistrationParams& params);

}  // namespace ge::scene::internal
