#include "ge/metrics/combined_quality.h"

#include <algorithm>
#include <cmath>

#include "ge/core/error.h"

namespace ge::metrics {

std::optional<double> CombinedQuality(const std::vector<WeightedIndex>& indices, Combination how) {
  double total = 0;
  for (const WeightedIndex& i : indices) {
    GE_DEMAND(i.weight >= 0 && (!i.value || (*i.value >= 0 && *i.value <= 1)));
    total += i.weight;
  }
  GE_DEMAND(total > 0);
  double q = how == Combination::kGeometricMean ? 1 : 0;
  for (const WeightedIndex& i : indices) {
    if (i.weight == 0) continue;
    if (!i.value) return std::nullopt;
    const double share = i.weight / total;
    if (how == Combination::kGeometricMean) {
      q *= std::pow(*i.value, share);
    } else {
      q += share * *i.value;
    }
  }
  return std::clamp(q, 0.0, 1.0);
}

std::optional<double> Normalized(const std::optional<double>& x, double full) {
  GE_DEMAND(full > 0);
  if (!x) return std::nullopt;
  return std::clamp(*x / full, 0.0, 1.0);
}

}  // namespace ge::metrics
