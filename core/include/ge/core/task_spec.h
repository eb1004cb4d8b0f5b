#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ge/core/approach_spec.h"
#include "ge/core/bin_spec.h"
#include "ge/core/error.h"
#include "ge/core/filter_params.h"
#include "ge/core/geometry.h"
#include "ge/core/locate_settings.h"
#include "ge/core/object_model.h"
#include "ge/core/occupancy_map.h"
#include "ge/core/planning_params.h"
#include "ge/core/quality_params.h"
#include "ge/core/sampling_params.h"
#include "ge/core/sim_params.h"
#include "ge/core/thresholds.h"

namespace ge {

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

  /// False while a named map (`octomap` or `capture`) has not been resolved into `map`:
  /// models built then would miss its obstacles.
  bool MapResolved() const { return (octomap_file.empty() && !capture) || map.resolution > 0; }
};

/// A movable object beside the target: it may be pushed (interference) but not collided
/// through.
struct Neighbour {
  ObjectModel object;
  Eigen::Isometry3d X_WN{Eigen::Isometry3d::Identity()};
};

struct TaskSpec {
  std::string name;
  std::string source;  // the task file, or "built-in"
  /// For one of the tasks ExpandRecordings made: the name of the task file's task, and the
  /// recording this one scans (its capture's cloud or depth image).
  std::string template_name, recording;
  ObjectModel object;  // in a bin, the part it is filled with
  Eigen::Isometry3d X_WO{Eigen::Isometry3d::Identity()};
  Environment environment;  // with a bin, its walls and floor among the boxes
  std::vector<Neighbour> neighbours;
  /// A bin instead of a placed part: until pipeline::ResolveBin fills it for a seed and
  /// picks the target, X_WO and neighbours are empty.
  std::optional<BinSpec> bin;
  /// `locate:`: the part is found in the captured scan. Until scene::ResolveMap finds it,
  /// X_WO is the identity; then `located` holds what was found, the target first (its
  /// pose is X_WO, the others' the neighbours' it added).
  std::optional<LocateSettings> locate;
  std::vector<LocatedPart> located;
  std::string locate_failure;  // in a study, why the part was not found: it is not evaluated
  ApproachSpec approach;
  Thresholds thresholds;
  SamplerParams sampling;
  FilterParams filter;                                     // the episodes' prefilter
  FilterParams coverage_filter{FilterParams::Coverage()};  // C's
  SimParams simulation;
  PlanningParams planning;
  RobustnessParams robustness;  // the robustness and alignment indices' perturbations
  QualityParams quality;        // how the indices combine into Q
  std::uint64_t seed{0};
};

/// Loads a task file (see README "Task file"); object and neighbour files are named by
/// paths relative to it, or given inline. Throws InputError on the first bad value.
TaskSpec LoadTaskFile(const std::string& path);

/// One task per recording when the task's capture names a glob (in the glob's sorted
/// order, each named `<task>@<file stem>`), else the task itself.
std::vector<TaskSpec> ExpandRecordings(const TaskSpec& task);

/// The task of one recording: `task` itself, or with a glob, its only match. Throws
/// InputError when the glob matched several, for a command that runs one task.
TaskSpec SingleRecording(const TaskSpec& task);

}  // namespace ge
