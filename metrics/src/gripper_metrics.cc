#include "ge/metrics/gripper_metrics.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <unordered_set>

#include "ge/core/error.h"

namespace ge::metrics {
namespace {

// The best fifth, rounded up, in integers: 0.2 * n is inexact in binary.
std::int64_t TopFifthCount(std::int64_t n) { return (n + 4) / 5; }

double Mean(const std::vector<double>& values) {
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

void DemandReasonMatchesOutcome(const EpisodeRecord& episode) {
  const bool held =
      episode.outcome == Outcome::kSuccess || episode.outcome == Outcome::kInterference;
  GE_DEMAND(held == (episode.reason == FailureReason::kNone));
  GE_DEMAND((episode.outcome == Outcome::kUnstable) ==
            (episode.reason == FailureReason::kUnstable));
}

}  // namespace

GripperMetrics ComputeGripperMetrics(const std::vector<EpisodeRecord>& episodes,
                                     std::int64_t num_filtered_targets,
                                     std::int64_t num_filtered_samples, std::int64_t num_covered) {
  GE_DEMAND(num_filtered_targets >= 0);
  GE_DEMAND(num_filtered_samples >= 0);
  GE_DEMAND(num_covered >= 0);
  GE_DEMAND(static_cast<std::int64_t>(episodes.size()) <= num_filtered_targets);

  GripperMetrics metrics;
  MetricCounts& counts = metrics.counts;
  counts.num_filtered_targets = num_filtered_targets;
  counts.num_filtered_samples = num_filtered_samples;
  counts.num_covered = num_covered;
  counts.num_unrecorded = num_filtered_targets - static_cast<std::int64_t>(episodes.size());

  std::unordered_set<std::int64_t> seen_ids;
  std::vector<double> success_epsilons;
  for (const EpisodeRecord& episode : episodes) {
    GE_DEMAND(seen_ids.insert(episode.grasp_id).second);
    DemandReasonMatchesOutcome(episode);
    if (episode.reason != FailureReason::kNone) ++counts.by_reason[episode.reason];
    switch (episode.outcome) {
      case Outcome::kSuccess:
        GE_DEMAND(std::isfinite(episode.epsilon) && episode.epsilon >= 0);
        ++counts.num_success;
        success_epsilons.push_back(episode.epsilon);
        break;
      case Outcome::kInterference:
        ++counts.num_interference;
        break;
      case Outcome::kFailure:
        ++counts.num_failure;
        break;
      case Outcome::kUnstable:
        ++counts.num_unstable;
        break;
    }
  }

  // The coverage filter only removes held grasps.
  GE_DEMAND(num_covered <= counts.num_success + counts.num_interference);
  const std::int64_t judged_targets = num_filtered_targets - counts.num_unstable;
  if (judged_targets > 0) {
    metrics.success_ratio =
        static_cast<double>(counts.num_success) / static_cast<double>(judged_targets);
  }
  if (num_filtered_samples > 0) {
    metrics.coverage = static_cast<double>(num_covered) / static_cast<double>(num_filtered_samples);
  }
  if (!success_epsilons.empty()) {
    metrics.wrench = Mean(success_epsilons);
    counts.num_top20 = TopFifthCount(counts.num_success);
    std::sort(success_epsilons.begin(), success_epsilons.end(), std::greater<>());
    success_epsilons.resize(static_cast<std::size_t>(counts.num_top20));
    metrics.wrench_top20 = Mean(success_epsilons);
  }
  return metrics;
}

Spread MeanAndSpread(const std::vector<double>& values) {
  GE_DEMAND(!values.empty());
  for (double value : values) GE_DEMAND(std::isfinite(value));
  Spread spread;
  spread.n = static_cast<int>(values.size());
  spread.mean = Mean(values);
  if (spread.n > 1) {
    double sum_sq = 0;
    for (double value : values) sum_sq += (value - spread.mean) * (value - spread.mean);
    spread.stddev = std::sqrt(sum_sq / (spread.n - 1));
  }
  return spread;
}

}  // namespace ge::metrics
