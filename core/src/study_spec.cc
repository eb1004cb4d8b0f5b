#include "ge/core/study_spec.h"

#include <algorithm>
#include <climits>
#include <filesystem>
#include <set>

#include "ge/core/gripper_file.h"
#include "ge/core/quality_params.h"
#include "study_input.h"
#include "yaml_input.h"

namespace ge {

namespace {

// A task over recordings becomes one task per recording, each beside its task file.
void ExpandTaskRecordings(StudySpec* study) {
  std::vector<TaskSpec> tasks;
  std::vector<std::string> files;
  std::set<std::string> names;
  for (std::size_t i = 0; i < study->tasks.size(); ++i) {
    for (TaskSpec& task : ExpandRecordings(study->tasks[i])) {
      if (!names.insert(task.name).second) {
        throw InputError(study->task_files[i] + ": two recordings make the task name '" +
                         task.name + "'; a study's task names must be unique");
      }
      files.push_back(study->task_files[i]);
      tasks.push_back(std::move(task));
    }
  }
  study->tasks = std::move(tasks);
  study->task_files = std::move(files);
}

}  // namespace

StudySpec LoadStudyFile(const std::string& path) {
  const YAML::Node root = internal::LoadYamlFile(path);
  internal::MapReader in(path, root);
  StudySpec study;
  study.source = path;
  study.name = in.String("name", std::filesystem::path(path).stem().string());
  if (std::optional<internal::MapReader> o = in.MaybeMap("overrides")) {
    if (o->Has("samples")) study.samples = internal::ReadSampleCount(*o, "samples");
    if (o->Has("robustness")) {
      // robustness.n's own rule; a value past int's range is out of it either way.
      const std::int64_t n = o->Integer("robustness", std::nullopt);
      RobustnessParams robustness;
      robustness.n = static_cast<int>(std::clamp<std::int64_t>(n, -1, INT_MAX));
      if (const auto* bad = FirstInvalidField(RobustnessParams::Spec(), robustness)) {
        o->Fail("robustness", bad->info.must);
      }
      study.robustness = n;
    }
    o->Finish();
  }
  internal::ReadFiles<GripperDesign>(
      in, "grippers", "a study", LoadGripperFile, [](const GripperDesign& g) { return g.name; },
      &study.gripper_files, &study.grippers);
  internal::ReadFiles<TaskSpec>(
      in, "tasks", "a study", LoadTaskFile, [](const TaskSpec& t) { return t.name; },
      &study.task_files, &study.tasks);
  ExpandTaskRecordings(&study);
  for (TaskSpec& task : study.tasks) {
    if (study.samples) task.sampling.n = *study.samples;
    if (study.robustness) task.robustness.n = static_cast<int>(*study.robustness);
  }
  study.seeds = internal::ReadSeeds(in);
  in.Finish();
  return study;
}

}  // namespace ge
