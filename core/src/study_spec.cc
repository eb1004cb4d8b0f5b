#include "ge/core/study_spec.h"

#include <filesystem>

#include "ge/core/gripper_file.h"
#include "study_input.h"
#include "yaml_input.h"

namespace ge {

StudySpec LoadStudyFile(const std::string& path) {
  const YAML::Node root = internal::LoadYamlFile(path);
  internal::MapReader in(path, root);
  StudySpec study;
  study.source = path;
  study.name = in.String("name", std::filesystem::path(path).stem().string());
  if (std::optional<internal::MapReader> o = in.MaybeMap("overrides")) {
    if (o->Has("samples")) study.samples = internal::ReadSampleCount(*o, "samples");
    o->Finish();
  }
  internal::ReadFiles<GripperDesign>(
      in, "grippers", "a study", LoadGripperFile, [](const GripperDesign& g) { return g.name; },
      &study.gripper_files, &study.grippers);
  internal::ReadFiles<TaskSpec>(
      in, "tasks", "a study", LoadTaskFile, [](const TaskSpec& t) { return t.name; },
      &study.task_files, &study.tasks);
  if (study.samples) {
    for (TaskSpec& task : study.tasks) task.sampling.n = *study.samples;
  }
  study.seeds = internal::ReadSeeds(in);
  in.Finish();
  return study;
}

}  // namespace ge
