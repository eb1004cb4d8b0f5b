#pragma once

// The 2-D polygon kernel behind the jaw meshes. Every decision uses an exact orientation
// predicate, so collinear and touching cases are decided exactly for the doubles given.

#include <Eigen/Core>
#include <vector>

namespace ge::internal {

/// Whether the closed polygon through the points is simple: at least three points, no
/// zero-length edge, no edge folding back onto its neighbour, and no two non-adjacent edges
/// sharing a point (touching counts). Collinear neighbours (180 deg vertices) are allowed.
bool IsSimplePolygon(const std::vector<Eigen::Vector2d>& polygon);

/// Ear-clipping triangulation of a simple, counter-clockwise polygon (collinear vertices
/// allowed): n - 2 index triples, each counter-clockwise with positive area, using every
/// polygon edge once. Demands that an ear can always be found.
std::vector<Eigen::Vector3i> TriangulatePolygon(const std::vector<Eigen::Vector2d>& polygon);

/// Hertel-Mehlhorn: the triangulation's triangles merged across shared edges while the
/// union stays convex. Each part is a counter-clockwise list of polygon indices.
std::vector<std::vector<int>> ConvexPartition(const std::vector<Eigen::Vector2d>& polygon);

}  // namespace ge::internal
