#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ge/core/grasp.h"
#include "ge/core/gripper.h"
#include "ge/core/task_spec.h"

namespace ge::sim {

/// Settings of one simulated grasp (SPEC §2.5). Times in s, lengths in m, speeds in m/s.
struct SimParams {
  double time_step{1.0 / 240};
  int solver_iterations{20};
  double approach_distance{0.3};  // the pre-approach pose lies this far back along +z of G
  double approach_speed{1.0};
  double close_timeout{2.0};  // give up closing after this long
  double rest_speed{0.001};   // the object is at rest below this speed...
  int rest_steps{5};          // ...for more than this many steps
  double settle_time{1.5};    // then the squeeze goes on this long before the lift
  double lift_height{0.1};    // along world +z
  double lift_speed{0.2};
  double hold_time{0.5};           // held after the lift before the verdict
  bool shake{false};               // shake about the lifted pose during the hold
  double max_time{8.0};            // simulated time budget of the whole episode
  double slip_limit{0.01};         // object motion relative to the jaws during the lift
  double max_body_speed{10.0};     // faster is a physics blow-up
  double max_penetration{0.005};   // deeper is a physics blow-up
  double collision_margin{0.001};  // Bullet's margin; its 4 cm default inflates small parts
  double jaw_mass{0.1};            // kg per jaw
  /// Throws InputError naming the field and its value.
  void ValidateOrThrow() const;
};

/// The physical figures of one episode and the contacts the verdict's epsilon needs.
struct EpisodeOutcome {
  EpisodeRecord record;           // epsilon left 0: the metrics module computes it
  std::vector<Contact> contacts;  // final jaw-object contacts, object frame, <= 4 per jaw
  Eigen::Isometry3d X_WO_end{Eigen::Isometry3d::Identity()};  // the part's final pose
  std::string note;          // what ended the episode early, with its figures
  double simulated_time{0};  // s
  int steps{0};
};

/// The constant part of a task's simulation (MuJoCo's mjModel): convex parts of the object
/// and neighbours, the gripper's shapes and the settings. Built once, shared by threads.
class SimModel {
 public:
  /// `cache_dir` keeps convex decompositions between runs ("" for none).
  SimModel(const TaskSpec& task, const GripperDesign& gripper, const SimParams& params,
           double clearance, const std::string& cache_dir);
  ~SimModel();

  const SimParams& params() const;
  /// How the part's collision geometry was built, for the report.
  std::string ObjectGeometryReport() const;

  struct Data;  // src/
  const Data& data() const { return *data_; }

 private:
  std::unique_ptr<Data> data_;
};

/// Per-thread scratch (MuJoCo's mjData): its own Bullet shapes, reused by every episode
/// the thread runs. Each episode starts from a freshly built world, so its result depends
/// on nothing but the model and the grasp.
class SimWorkspace {
 public:
  explicit SimWorkspace(const SimModel& model);
  ~SimWorkspace();

  EpisodeOutcome Run(const GraspRecord& grasp);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ge::sim
