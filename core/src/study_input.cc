#include "study_input.h"

#include <algorithm>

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

}  // namespace ge::internal
