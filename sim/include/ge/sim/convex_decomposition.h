#pragma once

// Convex decomposition of an object mesh into the hulls the physics episode collides with.
// HACD (Mamou & Ghorbel 2009, the copy shipped in Bullet's extras) clusters the surface
// triangles; each cluster becomes one part: the convex hull of its vertices, reduced to at
// most max_hull_vertices by greedy farthest-point selection. Engine types stay in src/.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "ge/core/mesh.h"
#include "ge/core/params.h"

namespace ge::sim {

/// HACD settings. Lengths in metres.
struct DecompositionParams {
  /// Largest concavity a part may keep (m): how far the surface it covers (each vertex and
  /// triangle centroid, plus the wall facing each triangle from inside, so a part cannot
  /// bridge a bore or cavity) may lie inside the part's hull, measured along the surface
  /// normal. HACD measures in a frame where the mesh's bounding-box diagonal is 2000 units,
  /// so it is handed concavity * 2000 / diagonal: the threshold is absolute, not relative
  /// to the mesh's size. HACD stops at the first cheapest merge that would exceed it, so it
  /// may leave more parts than the threshold strictly needs.
  double concavity{0.002};
  /// Most vertices kept per hull (>= 4).
  int max_hull_vertices{64};
  /// HACD stops merging clusters at this many parts even when they are convex enough (>= 1).
  int min_clusters{1};
  /// The fields and their checks (no file sets them; code does).
  static const ParamSpec<DecompositionParams>& Spec();
  bool IsValid() const { return FirstInvalidField(Spec(), *this) == nullptr; }
  /// Throws InputError naming the first bad field and its value.
  void ValidateOrThrow() const { ValidateParamsOrThrow(Spec(), *this); }
};

/// Convex parts whose union approximates the mesh; each part is a point set (its hull's
/// vertices), in the mesh frame.
struct ConvexDecomposition {
  std::vector<std::vector<Eigen::Vector3d>> hulls;  // mesh frame (m), each <= max vertices
  std::string method;      // "single-hull", "hacd" or "single-hull (hacd failed)"
  double seconds{0};       // wall time of the call, cache look-up included (s)
  bool from_cache{false};  // read from cache_dir rather than computed
};

/// Decomposes with HACD; a mesh that is already convex (its volume equals its hull's within
/// 0.1 %) gets one hull without running HACD. If HACD fails or returns nothing, the result
/// is the single hull of all vertices, with method "single-hull (hacd failed)".
///
/// Results are cached under cache_dir ("" = no cache) as decomposition-<key>.bin, the key a
/// 64-bit hash of the mesh's exact vertex/triangle data plus the params, with ContentCache's
/// policy (ge/core/content_cache.h): concurrent processes are safe, a corrupt or truncated
/// entry is ignored and rewritten, and a cache_dir that cannot be created or written throws
/// InputError. Deterministic: same mesh + params give identical hulls.
///
/// Cost: HACD is superlinear in the triangle count and sensitive to long thin triangles
/// (684-triangle rotor cap ~10 s, 1000-triangle open part ~0.4 s); a cached call is ~0.1 ms.
/// HACD keeps global state, so calls from several threads run its part one at a time. The
/// mesh must be non-empty with valid indices and the params valid (GE_DEMAND): they come
/// from code, not from a user's file.
ConvexDecomposition DecomposeConvex(const TriangleMesh& mesh, const DecompositionParams& params,
                                    const std::string& cache_dir);

}  // namespace ge::sim
