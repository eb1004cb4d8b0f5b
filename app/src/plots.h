#pragma once

// The study's figures (issue "Studies", SPEC §4): PNG files drawn with OpenCV.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ge/metrics/gripper_metrics.h"
#include "ge/metrics/study_statistics.h"

namespace ge::app {

/// One repeated run (seed) of a gripper on a task. A metric is nullopt when undefined in
/// that run (no targets, no successes).
using RepeatPoint = metrics::SeedMetrics;

/// A gripper's results on one task, over its seeds. A Spread is nullopt when the metric was
/// undefined in every run; otherwise its n says in how many runs it was defined.
struct GripperSummary {
  std::string gripper;
  std::optional<metrics::Spread> S, C, W, W20, Q;
  std::vector<RepeatPoint> repeats;  // by ascending seed
};

struct TaskSummary {
  std::string task;
  std::vector<GripperSummary> grippers;  // in the study's gripper order
  std::string repeat{"seed"};  // what one repeat is: a seed, or for a task over recordings
                               // a recording (a run, with several seeds)
};

/// The reference figure: per gripper, grouped bars of S, C and W (mean over seeds, each
/// metric scaled to the task's best gripper for that metric, error bars of one standard
/// deviation), W20 overlaid on W, with a legend, axis labels and a table of the unscaled
/// numbers under the bars. Writes `png` whole or not at all; throws std::runtime_error
/// naming `png` when it cannot be written.
void WriteBarChart(const TaskSummary& task, const std::filesystem::path& png);

/// The repeated runs as points, one colour per gripper, in two projections of (S, C, W):
/// S against C and S against W; each gripper's mean is marked. Same error contract.
void WriteRepeatsChart(const TaskSummary& task, const std::filesystem::path& png);

}  // namespace ge::app
