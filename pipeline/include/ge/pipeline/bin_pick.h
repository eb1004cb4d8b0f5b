#pragma once

// A bin task made concrete: its pile settled for one fill seed, one part the target.

#include <Eigen/Geometry>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ge/core/task_spec.h"

namespace ge::pipeline {

/// One fill of a bin and the part picked from it.
struct BinPick {
  std::uint64_t fill_seed{0};
  std::vector<Eigen::Isometry3d> X_WO;  // every part at rest, in the order dropped
  std::vector<std::size_t> order;       // pick order: indices into X_WO (PickOrder)
  int rank{0};                          // the target's place in `order`; 0 is the top part
  std::size_t target{0};                // order[rank]
  std::int64_t inside{0};               // parts whose centre lies in the bin
  /// `visible`: the share of the target's surface facing the approach that is seen from it
  /// (VisibleShare), and whether it reaches the bin's visible_share; a part not seen is no
  /// target. Always seen for `top` and `all`.
  double visible_share{1};
  bool seen{true};
  double deepest_penetration{0};  // m, at rest
  double simulated_time{0};       // s, of filling
  bool from_cache{false};
  double seconds{0};  // wall time of the fill, cache look-up included
};

/// The parts in pick order: those whose centre of mass lies in the bin, highest first, then
/// the others (fallen out), highest first.
std::vector<std::size_t> PickOrder(const TaskSpec& task,
                                   const std::vector<Eigen::Isometry3d>& X_WO);

/// How many of a bin task's parts are targets, each in its own evaluation: 1 for `top`,
/// the fill's count for `all` and `visible`.
int BinTargets(const TaskSpec& task);

/// The task of one fill: task.bin filled with `fill_seed` (sim::FillBin, cached under
/// cache_dir), the part at `rank` of the pick order its object at X_WO, every other part a
/// movable neighbour. `pick` (may be null) receives the pile. Throws InputError when the
/// fill does not settle, or when no part's centre lies in the bin for `top`. The task must
/// have a bin and 0 <= rank < BinTargets(task) (GE_DEMAND).
TaskSpec PickFromBin(const TaskSpec& task, std::uint64_t fill_seed, int rank,
                     const std::string& cache_dir, BinPick* pick);

/// The task as an evaluation simulates it: for a bin, PickFromBin's with fill `fill_seed` and
/// the part at `rank`; any other task as it is.
TaskSpec SimulatedTask(const TaskSpec& task, std::uint64_t fill_seed, int rank,
                       const std::string& cache_dir);

/// Of the part's surface that faces the approach (its triangles whose outward normal points
/// against task.approach.direction), the share, by area, seen from the approach: rays from
/// it back against the direction meet no neighbour and no fixed box or mesh (planes are
/// left out). Four points a triangle, at the centres of its quarters.
double VisibleShare(const TaskSpec& task);

/// The pile as a run records it: the fill, every part's pose (x, y, z in m, quaternion w, x,
/// y, z) and which one was the target, so that the episodes can be rebuilt from the store.
nlohmann::ordered_json BinPickJson(const BinPick& pick);

}  // namespace ge::pipeline
