#pragma once

// Q: one figure of merit over chosen quality indices, for ranking and optimising designs.

#include <array>
#include <optional>
#include <vector>

#include "ge/core/quality_params.h"

namespace ge::metrics {

enum class Combination {
  // prod x_i^(w_i / sum w): 0 when any index with weight is 0, so that a jaw that breaks
  // (stress index 0) scores 0 however well it grips, and whatever else is undefined (W
  // when S is 0). The default.
  kGeometricMean,
  // sum w_i x_i / sum w: a poor index can be bought back by good ones.
  kWeightedSum,
};

struct WeightedIndex {
  std::optional<double> value;  // in [0, 1]; nullopt when undefined (S without targets)
  double weight{1};             // >= 0
};

/// Q over `indices`, in [0, 1]. An index of weight 0 takes no part, defined or not; Q is
/// nullopt when an index with weight is undefined (short of a geometric mean's 0). Demands weights
/// >= 0 with a positive sum and every defined value in [0, 1].
std::optional<double> CombinedQuality(const std::vector<WeightedIndex>& indices,
                                      Combination how = Combination::kGeometricMean);

/// An index that is not in [0, 1] by itself (W, W20: Ferrari-Canny epsilon) against the
/// value that counts as full marks: min(1, x / full), nullopt stays nullopt. full > 0.
std::optional<double> Normalized(const std::optional<double>& x, double full);

/// Every index of one evaluation that Q may weigh; nullopt where undefined.
struct QualityIndices {
  std::optional<double> success, coverage, wrench, wrench_top20, robustness, alignment, stress,
      volume;
};

/// Each index of QualityIndices by the name the weights, the reports and the space file's
/// constraints give it, in the reports' column order.
struct QualityIndexField {
  const char* name;
  std::optional<double> QualityIndices::*member;
};
inline constexpr std::array<QualityIndexField, 8> kQualityIndexFields{{
    {"success", &QualityIndices::success},
    {"coverage", &QualityIndices::coverage},
    {"wrench", &QualityIndices::wrench},
    {"wrench_top20", &QualityIndices::wrench_top20},
    {"robustness", &QualityIndices::robustness},
    {"alignment", &QualityIndices::alignment},
    {"stress", &QualityIndices::stress},
    {"volume", &QualityIndices::volume},
}};

/// Q by a task's `quality:` section: W and W20 against its wrench_full, C clipped at 1 (the
/// two filtered databases can put it above), the others as they are.
std::optional<double> Quality(const QualityIndices& x, const QualityParams& p);

}  // namespace ge::metrics
