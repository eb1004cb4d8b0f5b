#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ge/core/error.h"
#include "ge/core/geometry.h"
#include "ge/core/object_model.h"

namespace ge {

/// The ideal-gripper sampler (SPEC §2.1).
struct SamplerParams {
  std::int64_t num_samples{10000};         // grasps wanted in the samples database
  double normal_tolerance{0.2618};         // rad (15 deg), between n2 and -n1
  double clearance{0.01};                  // m, added to the grasp width to open the real jaws
  std::int64_t max_draws_per_sample{200};  // gives up after num_samples * this many draws
};

/// SE(3) un-biasing filter: no two kept grasps within `distance` and `angle` of each other.
struct FilterParams {
  double distance{0.005};  // m
  double angle{0.2618};    // rad (15 deg)
};

/// Allowed approach: the gripper's +z axis, in the world, within `cone_angle` of `direction`.
struct ApproachSpec {
  Eigen::Vector3d direction{0, 0, -1};  // unit, world: the way the gripper moves in
  double cone_angle{0.7854};            // rad (45 deg)
};

struct StaticMesh {
  std::string file;
  TriangleMesh mesh;
  Eigen::Isometry3d X_WM{Eigen::Isometry3d::Identity()};
};

/// Fixed obstacles of the cell.
struct Environment {
  std::vector<Plane> planes;
  std::vector<Box> boxes;
  std::vector<StaticMesh> meshes;
};

/// A movable object beside the target: it may be pushed (interference) but not collided
/// through.
struct Neighbour {
  ObjectModel object;
  Eigen::Isometry3d X_WN{Eigen::Isometry3d::Identity()};
};

/// Limits a simulated grasp must respect to count as a success (SPEC §2.5).
struct Thresholds {
  double w_min{0};               // least epsilon
  double i_max{0.1};             // most interference (weighted m + rad)
  double translation_weight{1};  // per m of neighbour translation
  double rotation_weight{1};     // per rad of neighbour rotation
};

struct TaskSpec {
  std::string name;
  std::string source;  // the task file, or "built-in"
  ObjectModel object;
  Eigen::Isometry3d X_WO{Eigen::Isometry3d::Identity()};
  Environment environment;
  std::vector<Neighbour> neighbours;
  ApproachSpec approach;
  Thresholds thresholds;
  SamplerParams sampling;
  FilterParams filter;
  std::uint64_t seed{0};
};

/// Loads a task file (see README "Task file"); object and neighbour files are named by
/// paths relative to it, or given inline. Throws InputError on the first bad value.
TaskSpec LoadTaskFile(const std::string& path);

}  // namespace ge
