#pragma once

// Filling a task's bin: its part dropped into it again and again, in Bullet, until the pile
// is the scene.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "ge/core/task_spec.h"

namespace ge::sim {

/// A settled pile.
struct BinFill {
  std::vector<Eigen::Isometry3d> X_WO;  // each part's pose at rest, in the order dropped
  double simulated_time{0};             // s, of all drops
  /// The deepest contact between two parts, or a part and the bin, at rest (m, >= 0).
  double deepest_penetration{0};
  bool from_cache{false};
  double seconds{0};  // wall time of the call, cache look-up included
};

/// Drops task.bin's fill.count copies of task.object one at a time, each from a pose drawn
/// from `seed` (uniform orientation, uniform over the floor as far as the part fits, at
/// drop_height or above the pile), and lets the whole pile come to rest before the next
/// falls; the walls, the floor and the task's other fixed obstacles hold it.
///
/// Deterministic: the poses depend only on the task's bin, part and simulation settings and
/// the seed, bit for bit. Cached under cache_dir ("" for none) as bin-<key>.txt with
/// ContentCache's policy. Throws InputError naming the task file's bin when a drop does not
/// come to rest within fill.settle_time. The task must have a bin (GE_DEMAND).
BinFill FillBin(const TaskSpec& task, std::uint64_t seed, const std::string& cache_dir);

}  // namespace ge::sim
