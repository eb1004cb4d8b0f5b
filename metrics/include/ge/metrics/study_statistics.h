#pragma once

// The statistics of a study over its seeds (SPEC §4): per task and gripper the spread of
// each metric and count, and how well each pair of grippers is told apart.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "ge/metrics/gripper_metrics.h"

namespace ge::metrics {

/// S, C, W and W20 of one evaluation (one seed), its robustness R, alignment A and
/// combined quality Q; nullopt where undefined in it.
struct SeedMetrics {
  std::uint64_t seed{0};
  std::optional<double> S, C, W, W20;
  std::optional<double> R, A, Q;
};

/// S, C, W and W20 from the metrics; R, A and Q are left to the caller.
SeedMetrics MetricsOfSeed(std::uint64_t seed, const GripperMetrics& metrics);

/// One evaluation as the statistics see it: its metrics and its counts, the counts in an
/// order that every evaluation of the study shares.
struct SeedResult {
  SeedMetrics metrics;
  std::vector<double> counts;
};

/// A gripper's evaluations of one task, over their seeds.
struct SeedStatistics {
  int seeds{0};
  /// Over the seeds where the metric is defined (n); nullopt when it is in none.
  std::optional<Spread> S, C, W, W20, R, A, Q;
  std::vector<Spread> counts;  // each over every seed, in the results' order
};

/// Requires at least one result, each with as many counts as the first (GE_DEMAND).
SeedStatistics SummarizeSeeds(const std::vector<SeedResult>& results);

/// How far apart two grippers' means lie, in units of their pooled standard deviation
/// sqrt((sd_a^2 + sd_b^2) / 2). Per metric: nullopt when it is undefined for either or the
/// pooled spread is 0. SCW: the same distance in (S, C, W), each metric scaled to the
/// task's best mean, over the RMS pooled spread; a metric undefined for either, or whose
/// best mean is not positive, is left out; nullopt when none is left or the spread is 0.
struct PairSeparability {
  std::size_t a{0};  // indices into the grippers given, a < b
  std::size_t b{0};
  std::optional<double> S, C, W, SCW;
};

/// Every pair of `grippers` (one task's), in the order (0, 1), (0, 2), ..., (1, 2), ...
std::vector<PairSeparability> Separability(const std::vector<SeedStatistics>& grippers);

}  // namespace ge::metrics
