#include "study_input.h"

#include <glob.h>

#include <algorithm>
#include <filesystem>

#include "ge/core/sampling_params.h"

namespace ge::internal {

std::int64_t ReadSampleCount(MapReader& in, const std::string& key) {
  SamplerParams sampling;
  sampling.n = in.Integer(key, std::nullopt);
  if (const ParamField<SamplerParams>* bad = FirstInvalidField(SamplerParams::Spec(), sampling)) {
    in.Fail(key, bad->info.must);
  }
  return sampling.n;
}

std::vector<std::uint64_t> ReadSeeds(MapReader& in) {
  const YAML::Node node = in.Child("seeds");
  std::vector<std::uint64_t> seeds;
  if (node.IsScalar()) {
    const std::int64_t count = in.Integer("seeds", std::nullopt);
    in.Require(count >= 1 && count <= 100'000, "seeds", "be a count from 1 to 100000, or a list");
    for (std::int64_t s = 1; s <= count; ++s) seeds.push_back(static_cast<std::uint64_t>(s));
    return seeds;
  }
  in.Require(node.IsSequence() && node.size() > 0, "seeds",
             "be a count, or a non-empty list of seeds");
  for (std::size_t i = 0; i < node.size(); ++i) {
    std::int64_t seed = -1;
    if (!node[i].IsScalar() || !YAML::convert<std::int64_t>::decode(node[i], seed) || seed < 0) {
      ThrowInputError(LocationOf(in.file(), node[i]), "seeds[" + std::to_string(i) + "] (" +
                                                          YAML::Dump(node[i]) +
                                                          ") must be an integer, zero or more");
    }
    if (std::find(seeds.begin(), seeds.end(), static_cast<std::uint64_t>(seed)) != seeds.end()) {
      ThrowInputError(LocationOf(in.file(), node[i]), "seeds[" + std::to_string(i) + "] (" +
                                                          std::to_string(seed) +
                                                          ") repeats an earlier seed");
    }
    seeds.push_back(static_cast<std::uint64_t>(seed));
  }
  return seeds;
}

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

}  // namespace ge::internal
