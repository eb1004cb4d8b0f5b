#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ge/core/error.h"
#include "ge/core/geometry.h"
#include "ge/core/object_model.h"
#include "ge/core/occupancy_map.h"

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
  std::string octomap_file;                // `octomap: scene.bt`, a map captured before
  std::optional<CaptureSettings> capture;  // `capture: {...}`, a scan captured on the fly
  OccupancyMap map;  // from either, filled by scene::ResolveMap before any model is built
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

/// Settings of one simulated grasp (SPEC §2.5). Times in s, lengths in m, speeds in m/s.
struct SimParams {
  double time_step{1.0 / 240};
  int solver_iterations{20};
  double approach_distance{0.3};  // the pre-approach pose lies this far back along +z of G
  double approach_speed{1.0};
  double close_timeout{2.0};  // give up closing after this long
  double rest_speed{0.001};   // the object is at rest below this speed...
  double rest_time{0.02};     // ...for longer than this (5 steps at 240 Hz)
  double settle_time{1.5};    // then the squeeze goes on this long before the lift
  double lift_height{0.1};    // along world +z
  double lift_speed{0.2};
  double hold_time{0.5};             // held after the lift before the verdict
  bool shake{false};                 // shake about the lifted pose during the hold
  double max_time{8.0};              // simulated time budget of the whole episode
  double slip_limit{0.01};           // object motion relative to the jaws during the lift
  double max_body_speed{10.0};       // faster is a physics blow-up
  double max_penetration{0.005};     // deeper for penetration_time is a blow-up or a jam
  double penetration_time{0.0125};   // 3 steps at 240 Hz: a jaw overshooting an edge is shorter
  double crash_time{0.05};           // after the approach, a crash still shows in the contacts
  double touch_distance{0.002};      // contact points closer than this touch
  double contact_threshold{0.0025};  // contact points are made within, and kept up to, this
  double patch_time{0.1};            // the hold's last stretch, over which the patches gather
  double shake_amplitude{0.02};      // along world x, when shaking
  double shake_frequency{2.0};       // Hz
  double collision_margin{0.001};    // Bullet's margin; its 4 cm default inflates small parts
  double jaw_mass{0.1};              // kg per jaw
  /// Throws InputError naming the field and its value.
  void ValidateOrThrow() const;
  /// The whole number of steps nearest to `seconds`, at least 1.
  int Steps(double seconds) const;
};

/// Planning of each target's approach inside the cone (ge::planning).
struct PlanningParams {
  bool enabled{true};                 // false: every target straight along its own axis
  int max_iterations{5000};           // of the sampling planner per target (~0.1 s here)
  double time_budget{10.0};           // s per target: a guard only, the iterations decide
  std::string planner{"rrtconnect"};  // rrtconnect | rrt
  double resolution{0.002};           // m, largest motion of any gripper point between checks
  double workspace_margin{0.3};       // m, SE(3) position bounds around start and goal
  /// Throws InputError naming the field and its value.
  void ValidateOrThrow() const;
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
  SimParams simulation;
  PlanningParams planning;
  std::uint64_t seed{0};
};

/// Loads a task file (see README "Task file"); object and neighbour files are named by
/// paths relative to it, or given inline. Throws InputError on the first bad value.
TaskSpec LoadTaskFile(const std::string& path);

}  // namespace ge
