#include "ge/core/study_spec.h"

#include <glob.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "ge/core/gripper_file.h"
#include "study_input.h"
#include "yaml_input.h"

namespace ge {
namespace {

using internal::LocationOf;
using internal::MapReader;

// The files a list entry names: one path, or a glob's matches in sorted order.
std::vector<std::string> Expand(const std::string& file, const YAML::Node& entry,
                                const std::string& where) {
  if (!entry.IsScalar()) ThrowInputError(LocationOf(file, entry), where + " must be a file path");
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  const std::string pattern = (dir / entry.Scalar()).lexically_normal().string();
  if (pattern.find_first_of("*?[") == std::string::npos) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(pattern, ec)) {
      ThrowInputError(LocationOf(file, entry), where + " (" + entry.Scalar() +
                                                   ") must name an existing file (looked for " +
                                                   pattern + ")");
    }
    return {pattern};
  }
  glob_t matches{};
  const int rc = glob(pattern.c_str(), 0, nullptr, &matches);
  std::vector<std::string> files(matches.gl_pathv, matches.gl_pathv + matches.gl_pathc);
  globfree(&matches);
  if (rc != 0 || files.empty()) {
    ThrowInputError(LocationOf(file, entry), where + " (" + entry.Scalar() +
                                                 ") matches no file (looked for " + pattern + ")");
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Every file of the list under `key`, each loaded by `load` with the loader's own errors;
// `name_of` gives the name that must be unique across the list.
template <typename T, typename Load, typename NameOf>
void ReadFiles(MapReader& in, const std::string& key, Load load, NameOf name_of,
               std::vector<std::string>* files, std::vector<T>* items) {
  const YAML::Node list = in.Child(key);
  in.Require(list.IsSequence() && list.size() > 0, key, "be a non-empty list of files");
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = key + "[" + std::to_string(i) + "]";
    for (const std::string& path : Expand(in.file(), list[i], where)) {
      T item = load(path);
      if (!names.insert(name_of(item)).second) {
        ThrowInputError(LocationOf(in.file(), list[i]),
                        where + ": " + path + " is named '" + name_of(item) +
                            "', like an earlier entry; names must be unique in a study");
      }
      files->push_back(path);
      items->push_back(std::move(item));
    }
  }
}

}  // namespace

StudySpec LoadStudyFile(const std::string& path) {
  const YAML::Node root = internal::LoadYamlFile(path);
  MapReader in(path, root);
  StudySpec study;
  study.source = path;
  study.name = in.String("name", std::filesystem::path(path).stem().string());
  if (std::optional<MapReader> o = in.MaybeMap("overrides")) {
    if (o->Has("samples")) study.samples = internal::ReadSampleCount(*o, "samples");
    o->Finish();
  }
  ReadFiles<GripperDesign>(
      in, "grippers", LoadGripperFile, [](const GripperDesign& g) { return g.name; },
      &study.gripper_files, &study.grippers);
  ReadFiles<TaskSpec>(
      in, "tasks", LoadTaskFile, [](const TaskSpec& t) { return t.name; }, &study.task_files,
      &study.tasks);
  if (study.samples) {
    for (TaskSpec& task : study.tasks) task.sampling.n = *study.samples;
  }
  study.seeds = internal::ReadSeeds(in);
  in.Finish();
  return study;
}

}  // namespace ge
