#pragma once

// The fields a study file and a design-space file share: how many samples an evaluation
// draws, the seeds each one is repeated with, and lists of gripper files.

#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "yaml_input.h"

namespace ge::internal {

/// The integer `key`, which replaces a task's sampling.n and so obeys that field's rule.
std::int64_t ReadSampleCount(MapReader& in, const std::string& key);

/// `seeds`: a count k (seeds 1..k) or a non-empty list of distinct seeds.
std::vector<std::uint64_t> ReadSeeds(MapReader& in);

/// The files a list entry names: one path (relative to `file`), or a glob's matches in
/// sorted order; `where` names the entry in messages.
std::vector<std::string> Expand(const std::string& file, const YAML::Node& entry,
                                const std::string& where);

/// Every file of the list under `key`, each loaded by `load` with the loader's own errors;
/// `name_of` gives the name that must be unique across the list (`in_what`: "a study").
template <typename T, typename Load, typename NameOf>
void ReadFiles(MapReader& in, const std::string& key, const std::string& in_what, Load load,
               NameOf name_of, std::vector<std::string>* files, std::vector<T>* items) {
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
                            "', like an earlier entry; names must be unique in " + in_what);
      }
      files->push_back(path);
      items->push_back(std::move(item));
    }
  }
}

}  // namespace ge::internal
