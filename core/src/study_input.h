#pragma once

// The fields a study file and a design-space file share: how many samples an evaluation
// draws, and the seeds each one is repeated with.

#include <cstdint>
#include <string>
#include <vector>

#include "yaml_input.h"

namespace ge::internal {

/// The integer `key`, which replaces a task's sampling.n and so obeys that field's rule.
std::int64_t ReadSampleCount(MapReader& in, const std::string& key);

/// `seeds`: a count k (seeds 1..k) or a non-empty list of distinct seeds.
std::vector<std::uint64_t> ReadSeeds(MapReader& in);

}  // namespace ge::internal
