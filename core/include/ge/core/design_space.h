#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ge/core/gripper.h"
#include "ge/core/quality_params.h"

namespace ge {

/// One gripper parameter the search varies, with its bounds, in SI units (m, rad, N).
struct SpaceParameter {
  std::string name;  // as in a gripper file, dotted: "jaw.length", "jaw.chamfer.angle"
  double lower{0};
  double upper{0};  // lower < upper
};

/// A floor on one quality index of every accepted design (e.g. stress index >= 0.5).
struct IndexConstraint {
  std::string index;   // as Q's weights name it: success, coverage, wrench, wrench_top20,
                       // robustness, alignment, stress, volume
  double at_least{0};  // in [0, 1]
};

/// What `gripper-eval optimize` searches over, and how. A space file:
///   parameters:                  # name -> {min, max}, each written as the parameter is
///     jaw.length: {min_mm: 60, max_mm: 140}
///     jaw.chamfer.angle: {min_deg: 10, max_deg: 60}
///     max_force: {min: 20, max: 80}
///   objective: {success: 1, stress: 1}   # optional: instead of the task's quality: section
///   constraints: {stress: 0.5}           # optional: index -> least value
///   samples: 300                         # optional: sampling.n of each evaluation
///   seeds: 3                             # optional: a count, or a list as in a study
///   algorithm: bobyqa                    # optional: bobyqa|neldermead|cobyla|direct|crs
///   budget: 60                           # optional: evaluations
/// The parameters: jaw.length, jaw.width, jaw.depth, jaw.chamfer.depth, jaw.cutout.depth,
/// jaw.cutout.radius, jaw.cutout.position, tcp_offset, max_opening, base.width, base.height
/// (lengths: `min` in m or `min_mm`); jaw.chamfer.angle, jaw.cutout.angle (`min_deg`);
/// max_force (N), friction (plain numbers).
struct DesignSpace {
  std::string source;                        // the file
  std::vector<SpaceParameter> parameters;    // at least one, names unique, in the file's order
  std::optional<QualityParams> objective;    // `objective:`; nullopt: the task's `quality:`
  std::vector<IndexConstraint> constraints;  // in the file's order, indices unique
  std::optional<std::int64_t> samples;       // `samples:` N per evaluation (else the task's
                                             // sampling.n), 1..10000000
  std::vector<std::uint64_t> seeds{1};       // `seeds:` a count k (seeds 1..k) or a list
  std::string algorithm{"bobyqa"};           // `algorithm:` bobyqa|neldermead|cobyla|direct|crs
  int budget{150};                           // `budget:` evaluations, 1..1000000
  /// `compare:` grippers (files or globs, relative to the space file) evaluated on the same
  /// seeds once the search ends, so that the best design is seen against them.
  std::vector<std::string> compare_files;
  std::vector<GripperDesign> compare;  // names unique
};

/// Loads a space file; throws InputError naming the file, the line and the reason.
DesignSpace LoadDesignSpace(const std::string& path);

/// The values of the space's parameters in `g`, in SI, in the space's order.
std::vector<double> ParameterValues(const GripperDesign& g, const DesignSpace& space);

/// `start` with each parameter set to x[i] (SI), name unchanged. Does not validate (see
/// GripperDesignProblem). A cutout parameter changes nothing on a jaw without a cutout, nor
/// does jaw.chamfer.angle while jaw.chamfer.depth is 0.
GripperDesign WithParameters(const GripperDesign& start, const DesignSpace& space,
                             const std::vector<double>& x);

}  // namespace ge
