#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ge/core/error.h"
#include "ge/core/gripper.h"
#include "ge/core/task_spec.h"

namespace ge {

/// Grippers × tasks × seeds, each combination one evaluation (SPEC §4's reference study is
/// 7 × 3 × 10). A study file:
///   name: reference
///   grippers: [../grippers/*.yaml]   # files or globs, relative to the study file
///   tasks: [../tasks/belt_rotorcap.yaml, ../tasks/table_cylinders.yaml]
///   seeds: 10                        # seeds 1..10, or a list: [1, 7, 42]
///   overrides: {samples: 2000, robustness: 10}  # optional: sampling.n and robustness.n
///                                               # of every task
struct StudySpec {
  std::string source;  // the study file
  std::string name;
  std::vector<std::string> gripper_files;  // a glob's matches in sorted order
  std::vector<GripperDesign> grippers;     // names unique
  std::vector<std::string> task_files;
  std::vector<TaskSpec> tasks;  // with the overrides applied; names unique
  std::vector<std::uint64_t> seeds;
  std::optional<std::int64_t> samples;     // the overrides, when given
  std::optional<std::int64_t> robustness;  // (robustness.n: the perturbed copies)
};

/// Loads a study file and every gripper and task it names. Throws InputError naming the
/// file, line and key of the first bad value (in the study file or in a file it names).
StudySpec LoadStudyFile(const std::string& path);

}  // namespace ge
