#include "ge/metrics/robustness.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "ge/core/error.h"

namespace ge::metrics {

RobustnessIndices ComputeRobustness(const std::vector<EpisodeRecord>& bases,
                                    const std::vector<EpisodeRecord>& copies,
                                    const RobustnessParams& noise) {
  GE_DEMAND(bases.size() == copies.size());
  RobustnessIndices r;
  r.copies = static_cast<std::int64_t>(copies.size());
  std::array<double, 6> sum_squares{};
  for (std::size_t k = 0; k < copies.size(); ++k) {
    const EpisodeRecord& copy = copies[k];
    r.unstable += copy.outcome == Outcome::kUnstable;
    if (copy.outcome != Outcome::kSuccess) continue;
    ++r.success;
    GE_DEMAND(bases[k].X_GO_end && copy.X_GO_end);
    // The part's motion in the jaws between the two outcomes, about the TCP: without any
    // realignment it is the inverse of the perturbation, whose components have the sigmas.
    const Eigen::Isometry3d D = copy.X_GO_end->Isometry() * bases[k].X_GO_end->Isometry().inverse();
    const Eigen::AngleAxisd turn(D.linear());
    const Eigen::Vector3d w = turn.angle() * turn.axis();
    for (int i = 0; i < 3; ++i) {
      sum_squares[i] += D.translation()[i] * D.translation()[i];
      sum_squares[3 + i] += w[i] * w[i];
    }
  }
  if (r.copies > r.unstable) {
    r.robustness = static_cast<double>(r.success) / static_cast<double>(r.copies - r.unstable);
  }
  if (r.success == 0) return r;
  double ratios = 0;
  int components = 0;
  for (int i = 0; i < 6; ++i) {
    const double sigma = i < 3 ? noise.position_sigma : noise.angle_sigma;
    if (sigma <= 0) continue;
    ratios += std::sqrt(sum_squares[i] / static_cast<double>(r.success)) / sigma;
    ++components;
  }
  if (components > 0) r.alignment = std::max(0.0, 1 - ratios / components);
  return r;
}

}  // namespace ge::metrics
