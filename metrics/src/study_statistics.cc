#include "ge/metrics/study_statistics.h"

#include <algorithm>
#include <cmath>

#include "ge/core/error.h"

namespace ge::metrics {
namespace {

using SeedValue = std::optional<double> SeedMetrics::*;
using SeedSpread = std::optional<Spread> SeedStatistics::*;

std::optional<Spread> SpreadOfDefined(const std::vector<SeedResult>& results, SeedValue value) {
  std::vector<double> defined;
  for (const SeedResult& r : results) {
    if (r.metrics.*value) defined.push_back(*(r.metrics.*value));
  }
  if (defined.empty()) return std::nullopt;
  return MeanAndSpread(defined);
}

// The separability's metrics; W20 is left out, as it follows W.
constexpr SeedSpread kSeparated[] = {&SeedStatistics::S, &SeedStatistics::C, &SeedStatistics::W};
constexpr std::optional<double> PairSeparability::*kSeparation[] = {
    &PairSeparability::S, &PairSeparability::C, &PairSeparability::W};

PairSeparability Separate(const SeedStatistics& a, const SeedStatistics& b, const double best[3]) {
  PairSeparability pair;
  double distance_sq = 0, variance = 0;
  int dims = 0;
  for (int m = 0; m < 3; ++m) {
    const std::optional<Spread>& x = a.*kSeparated[m];
    const std::optional<Spread>& y = b.*kSeparated[m];
    if (!x || !y) continue;
    const double pooled = std::sqrt((x->stddev * x->stddev + y->stddev * y->stddev) / 2);
    const double gap = std::abs(x->mean - y->mean);
    if (pooled > 0) pair.*kSeparation[m] = gap / pooled;
    if (best[m] > 0) {
      distance_sq += gap * gap / (best[m] * best[m]);
      variance += pooled * pooled / (best[m] * best[m]);
      ++dims;
    }
  }
  if (dims > 0 && variance > 0) pair.SCW = std::sqrt(distance_sq / (variance / dims));
  return pair;
}

}  // namespace

SeedMetrics MetricsOfSeed(std::uint64_t seed, const GripperMetrics& metrics) {
  SeedMetrics m;
  m.seed = seed;
  m.S = metrics.success_ratio;
  m.C = metrics.coverage;
  m.W = metrics.wrench;
  m.W20 = metrics.wrench_top20;
  return m;
}

SeedStatistics SummarizeSeeds(const std::vector<SeedResult>& results) {
  GE_DEMAND(!results.empty());
  SeedStatistics stats;
  stats.seeds = static_cast<int>(results.size());
  stats.S = SpreadOfDefined(results, &SeedMetrics::S);
  stats.C = SpreadOfDefined(results, &SeedMetrics::C);
  stats.W = SpreadOfDefined(results, &SeedMetrics::W);
  stats.W20 = SpreadOfDefined(results, &SeedMetrics::W20);
  stats.R = SpreadOfDefined(results, &SeedMetrics::R);
  stats.A = SpreadOfDefined(results, &SeedMetrics::A);
  stats.Q = SpreadOfDefined(results, &SeedMetrics::Q);
  const std::size_t counts = results.front().counts.size();
  for (const SeedResult& r : results) GE_DEMAND(r.counts.size() == counts);
  for (std::size_t i = 0; i < counts; ++i) {
    std::vector<double> values;
    for (const SeedResult& r : results) values.push_back(r.counts[i]);
    stats.counts.push_back(MeanAndSpread(values));
  }
  return stats;
}

std::vector<PairSeparability> Separability(const std::vector<SeedStatistics>& grippers) {
  double best[3] = {0, 0, 0};
  for (const SeedStatistics& g : grippers) {
    for (int m = 0; m < 3; ++m) {
      if (g.*kSeparated[m]) best[m] = std::max(best[m], (g.*kSeparated[m])->mean);
    }
  }
  std::vector<PairSeparability> pairs;
  for (std::size_t a = 0; a < grippers.size(); ++a) {
    for (std::size_t b = a + 1; b < grippers.size(); ++b) {
      PairSeparability pair = Separate(grippers[a], grippers[b], best);
      pair.a = a;
      pair.b = b;
      pairs.push_back(pair);
    }
  }
  return pairs;
}

}  // namespace ge::metrics
