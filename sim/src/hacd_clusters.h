#pragma once

// The HACD driver behind the convex decomposition: Bullet's copy of HACD (Mamou & Ghorbel
// 2009) with our fixed settings, mapped back to the mesh's own vertices.

#include <vector>

#include "ge/core/mesh.h"
#include "ge/sim/convex_decomposition.h"
#include "hull_math.h"

namespace ge::sim::internal {

/// HACD's clusters as vertex sets of the original mesh (each deduplicated, in index order);
/// empty when HACD fails. HACD keeps global state, so calls run one at a time.
std::vector<Points> HacdClusters(const TriangleMesh& mesh, const DecompositionParams& params);

}  // namespace ge::sim::internal
