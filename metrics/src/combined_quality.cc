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
  const bool geometric = how == Combination::kGeometricMean;
  if (geometric && std::any_of(indices.begin(), indices.end(), [](const WeightedIndex& i) {
        return i.weight > 0 && i.value == 0.0;
      })) {
    return 0.0;
  }
  double q = geometric ? 1 : 0;
  for (const WeightedIndex& i : indices) {
    if (i.weight == 0) continue;
    if (!i.value) return std::nullopt;
    const double share = i.weight / total;
    if (geometric) {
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

std::optional<double> Quality(const QualityIndices& x, const QualityParams& p) {
  return CombinedQuality(
      {{x.success, p.success},
       {Normalized(x.coverage, 1), p.coverage},
       {Normalized(x.wrench, p.wrench_full), p.wrench},
       {Normalized(x.wrench_top20, p.wrench_full), p.wrench_top20},
       {x.robustness, p.robustness},
       {x.alignment, p.alignment},
       {x.stress, p.stress},
       {x.volume, p.volume}},
      p.combine == "sum" ? Combination::kWeightedSum : Combination::kGeometricMean);
}

}  // namespace ge::metrics
