#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "ge/core/geometry.h"
#include "ge/core/occupancy_map.h"

namespace ge::sim::internal {

/// The occupied voxels of `map` (merged leaves split into finest voxels) as disjoint
/// axis-aligned boxes, world frame, that cover exactly them, less the voxels wholly inside
/// the solid of one of `planes` (which adds nothing to the plane). Greedy on the finest
/// grid: a run along x, grown along y while the next row is occupied, then along z likewise.
std::vector<Eigen::AlignedBox3d> MergeVoxels(const OccupancyMap& map,
                                             const std::vector<Plane>& planes);

}  // namespace ge::sim::internal
