#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ge/core/grasp.h"
#include "ge/core/gripper.h"
#include "ge/core/task_spec.h"
#include "ge/sim/verdict.h"

namespace ge::sim {

/// The physical figures of one episode and the contacts the verdict's epsilon needs.
struct EpisodeOutcome {
  EpisodeRecord record;           // the verdict on `figures`; epsilon left 0: metrics computes it
  EpisodeFigures figures;         // what the episode observed, epsilon unknown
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
  /// The settings are the task's simulation and its sampling clearance; `cache_dir` keeps
  /// convex decompositions between runs ("" for none).
  SimModel(const TaskSpec& task, const GripperDesign& gripper, const std::string& cache_dir);
  ~SimModel();

  /// How the part's collision geometry was built, for the report.
  std::string ObjectGeometryReport() const;
  /// How the occupancy map became static boxes ("" without a map), for the report.
  std::string MapGeometryReport() const;
  /// How far the part and its neighbours moved as the scene settled, for the report:
  /// episodes start from the settled scene, so that interference is what the gripper did.
  std::string SettlingReport() const;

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

  /// One episode of `grasp`. The open gripper comes in along `approach` (poses X_WG of the
  /// gripper frame, the last one the grasp's) at the approach speed, or, when it is empty,
  /// straight along its approach axis from the pre-approach distance. With `trajectory`,
  /// the bodies' poses are recorded into it every kTrajectoryInterval and at the end.
  EpisodeOutcome Run(const GraspRecord& grasp, const std::vector<Eigen::Isometry3d>& approach = {},
                     EpisodeTrajectory* trajectory = nullptr);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ge::sim
