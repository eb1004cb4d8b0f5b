#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "ge/core/gripper.h"
#include "ge/core/mesh.h"

namespace ge {

/// Straight segments approximating a round cutout's arc unless the caller asks otherwise.
inline constexpr int kDefaultArcSegments = 16;

/// Why `jaw` does not describe a jaw, as one sentence naming the field(s) and value(s)
/// (lengths in m, angles in deg), or empty when it does. The caller prefixes the location,
/// e.g. "grippers/b.yaml:7:5: cutout.depth (0.03) must be less than depth (0.025)".
/// Valid means: every field finite; positive length, width and depth; chamfer_depth in
/// [0, depth] and, when positive, chamfer_angle in (0, 90) deg with the chamfer no longer
/// than the jaw; a cutout shallower than the jaw, inside (0, length) behind the tip, clear
/// of the chamfer (a V: 0 < angle < 180 deg; round: 0 < depth < 2 radius). The round check
/// is made against the true circle, so a valid jaw stays valid for every arc_segments.
std::string JawParamsProblem(const JawParams& jaw);

/// The jaw's cross-section in the (z, y) plane of frame J as a simple polygon. Each point
/// is (z, y) in m, i.e. x() is z and y() is y, and the points run counter-clockwise in
/// those coordinates (positive shoelace area; seen from -x, looking along +x).
/// It starts at the base's inner corner (-L, 0) and runs along the inner face towards the
/// tip, through the cutout, up the tip and the chamfer, and back along the outer face.
/// A round cutout contributes arc_segments + 1 vertices on its circle, both ends on the
/// inner face. A knife-edge tip (chamfer_depth == depth) has a single vertex at (0, 0).
/// Demands JawParamsProblem(jaw).empty() and arc_segments >= 2.
std::vector<Eigen::Vector2d> JawProfile(const JawParams& jaw,
                                        int arc_segments = kDefaultArcSegments);

/// The jaw as a closed mesh in frame J: JawProfile extruded over x in [-W/2, W/2].
/// Vertex i is profile point i at x = -W/2 and vertex i + n (n points) the same point at
/// x = +W/2; no other vertices. Watertight, outward-wound, no degenerate triangles.
/// Demands JawParamsProblem(jaw).empty() and arc_segments >= 2.
TriangleMesh MakeJawMesh(const JawParams& jaw, int arc_segments = kDefaultArcSegments);

/// The jaw as convex prisms whose union is exactly MakeJawMesh's solid: each piece is the
/// point set of a convex part of the profile extruded over x in [-W/2, W/2], frame J.
/// For physics engines that collide convex shapes only. Demands JawParamsProblem(jaw).empty().
std::vector<std::vector<Eigen::Vector3d>> JawConvexPieces(const JawParams& jaw,
                                                          int arc_segments = kDefaultArcSegments);

}  // namespace ge
