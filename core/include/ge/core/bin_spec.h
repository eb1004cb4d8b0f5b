#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "ge/core/error.h"
#include "ge/core/geometry.h"
#include "ge/core/params.h"

namespace ge {

/// Which parts of a settled pile are targets, each in turn (the others its neighbours).
enum class BinPickRule {
  kTop,      // the highest part whose centre is inside the bin
  kAll,      // every part
  kVisible,  // every part of which at least `visible_share` is seen from the approach
};

/// A bin's size and how its pile is picked: the fields of a task's `bin:` section.
struct BinParams {
  Eigen::Vector3d inner{0.3, 0.2, 0.15};  // inside size (m), `inner_mm` in the file
  double wall{0.01};                      // thickness of the walls and the floor (m)
  std::string pick{"top"};                // top | all | visible
  /// `visible`: the least share of the part's surface that faces the approach and is seen
  /// from it; a part alone on a table scores 1.
  double visible_share{0.5};

  BinPickRule Pick() const;
  static const ParamSpec<BinParams>& Spec();
};

/// How the bin is filled: `bin.fill`. Parts are dropped one at a time, each from a pose drawn
/// from the fill's seed, and the pile settles before the next one falls.
struct BinFillParams {
  std::int64_t count{12};
  double drop_height{0.25};  // of the part's centre over the floor's inner face (m)
  /// The most simulated time one dropped part may take for the whole pile to come to rest.
  double settle_time{5};  // s

  static const ParamSpec<BinFillParams>& Spec();
};

/// A bin on the cell's floor: its walls and floor are fixed obstacles (added to the task's
/// boxes as it is loaded), and the pile the task's part forms in it gives the target and
/// its movable neighbours, for each fill seed (pipeline::ResolveBin).
struct BinSpec {
  BinParams params;
  BinFillParams fill;
  /// The bin frame: at the centre of the floor's inner face, z up along the walls.
  Eigen::Isometry3d X_WB{Eigen::Isometry3d::Identity()};
  /// Where the task file gives the bin ("task.yaml:12:3"), for errors found by filling it.
  std::string location;

  /// The floor and the four walls, in the world.
  std::vector<Box> Walls() const;
  /// True when `p_W` lies inside the bin's inner space (up to the walls' rim).
  bool Inside(const Eigen::Vector3d& p_W) const;
};

}  // namespace ge
