#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "ge/core/gripper.h"
#include "ge/core/task_spec.h"
#include "ge/sim/convex_decomposition.h"
#include "ge/sim/grasp_sim.h"

namespace ge::sim {
namespace internal {

// A rigid body as Bullet wants it: convex hulls in the principal frame P at the com.
struct BodySpec {
  std::vector<std::vector<Eigen::Vector3d>> hulls_P;
  Eigen::Isometry3d X_OP{Eigen::Isometry3d::Identity()};
  double mass{0};
  Eigen::Vector3d inertia_P{Eigen::Vector3d::Zero()};
  double friction{0};
  double reach{0};  // the largest com-to-surface distance (m): no point is faster than w times it
};

// Sets Bullet's rule for a contact's friction (a global) to the geometric mean of the two
// bodies' coefficients; every world of ours is built after calling it.
void UseGeometricMeanFriction();

// The body of `object`, from its convex parts.
BodySpec MakeBodySpec(const ObjectModel& object, const ConvexDecomposition& parts);

}  // namespace internal

struct SimModel::Data {
  SimParams params;
  double clearance{0};
  GripperDesign gripper;
  Thresholds thresholds;
  Environment environment;
  bool pile{false};  // the part and its neighbours are a bin's pile
  internal::BodySpec object;
  Eigen::Isometry3d X_WO;       // the task's: the frame of the grasps and the approach paths
  Eigen::Isometry3d X_WO_rest;  // the part at the start of an episode: settled (SettleScene)
  std::vector<internal::BodySpec> neighbours;
  std::vector<Eigen::Isometry3d> X_WN;         // at rest: the task's poses, settled (SettleScene)
  std::vector<Eigen::AlignedBox3d> map_boxes;  // the occupancy map's voxels, merged, W frame
  // The jaw body: a box, or convex hulls, in its frame C at the jaw's com.
  Eigen::Vector3d jaw_box_size{Eigen::Vector3d::Zero()};
  std::vector<std::vector<Eigen::Vector3d>> jaw_hulls_C;
  Eigen::Isometry3d X_JC{Eigen::Isometry3d::Identity()};
  std::string object_report;
  std::string map_report;
  std::string settling_report;
};

}  // namespace ge::sim
