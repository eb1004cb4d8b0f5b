#pragma once

// Convex-hull geometry behind the convex decomposition, in double precision over exact
// copies of the input points.

#include <Eigen/Core>
#include <vector>

#include "ge/core/mesh.h"

namespace ge::sim::internal {

using Points = std::vector<Eigen::Vector3d>;

/// One planar face of a hull: points p with normal.dot(p) <= offset are inside.
struct HullFace {
  Eigen::Vector3d normal;
  double offset{0};
};

/// A convex hull: its vertices are input points (exact copies).
struct Hull {
  Points vertices;
  std::vector<HullFace> faces;
  double volume{0};  // m^3
};

/// Convex hull of `points` with Bullet's exact-arithmetic hull; vertices keep the input
/// coordinates. Fewer than 4 points, or a flat set, gives zero volume.
Hull ComputeHull(const Points& points);

/// At most max_vertices of the hull's vertices, chosen greedily: a spanning tetrahedron,
/// then repeatedly the vertex farthest outside the hull chosen so far (the farthest from
/// the chosen set while that hull is still flat).
Points SimplifyHull(const Hull& full, int max_vertices);

/// The vertices the triangles use, in index order.
Points UsedVertices(const TriangleMesh& mesh);

}  // namespace ge::sim::internal
