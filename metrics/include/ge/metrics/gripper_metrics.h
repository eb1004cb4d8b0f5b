#pragma once

// Gripper quality metrics over the simulated episodes of one evaluation (SPEC §2.6).

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "ge/core/grasp.h"

namespace ge::metrics {

/// What the metrics were computed from.
struct MetricCounts {
  std::int64_t num_filtered_targets{0};
  std::int64_t num_filtered_samples{0};  // by the coverage filter
  std::int64_t num_covered{0};  // held targets (success, interference) by the coverage filter
  std::int64_t num_success{0};
  std::int64_t num_interference{0};
  std::int64_t num_failure{0};     // recorded failures (including recorded unreachable ones)
  std::int64_t num_unstable{0};    // discarded: only deducted from S's denominator
  std::int64_t num_unrecorded{0};  // filtered targets without an episode: failures for S
  std::int64_t num_top20{0};       // successes averaged in W20, ceil(num_success / 5)
  /// Recorded episodes per reason, failures and unstable ones only (no kNone entry); a
  /// reason that never occurred has no entry.
  std::map<FailureReason, std::int64_t> by_reason;
};

/// A metric with a zero denominator is nullopt, not 0: 0 is a measured value.
struct GripperMetrics {
  // S = N_success / (N_filtered_targets - N_unstable); nullopt with no targets or when all
  // were unstable. Unrecorded targets count as failures.
  std::optional<double> success_ratio;
  // C = N_covered / N_filtered_samples: the held targets and the samples, each thinned by
  // the coverage filter; nullopt with no samples. Not clamped: the two databases are
  // filtered separately, so it can exceed 1.
  std::optional<double> coverage;
  // W = mean epsilon over successes; nullopt with none.
  std::optional<double> wrench;
  // W20 = mean epsilon of the best ceil(N_success / 5) successes (the single best with 1-5);
  // nullopt with none.
  std::optional<double> wrench_top20;
  MetricCounts counts;
};

/// `episodes` holds at most one record per filtered target (unique grasp_id). Invariants,
/// checked with GE_DEMAND: non-negative counts, no more episodes than targets, a reason that
/// matches the outcome (kNone exactly for success and interference, kUnstable exactly for
/// unstable) and a finite, non-negative epsilon on every success.
GripperMetrics ComputeGripperMetrics(const std::vector<EpisodeRecord>& episodes,
                                     std::int64_t num_filtered_targets,
                                     std::int64_t num_filtered_samples, std::int64_t num_covered);

/// One metric over repeated runs (seeds).
struct Spread {
  double mean{0};
  double stddev{0};  // sample standard deviation (n - 1); 0 when n == 1
  int n{0};
};

/// Requires at least one value, all finite (GE_DEMAND): runs where a metric is nullopt are
/// left out by the caller, who reports n.
Spread MeanAndSpread(const std::vector<double>& values);

}  // namespace ge::metrics
