#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace ge {

/// An indexed triangle mesh. Triangles wind counter-clockwise seen from outside, so the
/// right-hand normal of each triangle points out of the solid. Units: metres.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;

  bool empty() const { return triangles.empty(); }
  /// Unit outward normal of triangle t, from its winding.
  Eigen::Vector3d Normal(int t) const;
  double Area(int t) const;
  double SurfaceArea() const;
  /// Signed volume (divergence theorem); positive for a closed, outward-wound mesh.
  double SignedVolume() const;
  Eigen::AlignedBox3d Bounds() const;
  /// Applies X to every vertex (in place).
  void Transform(const Eigen::Isometry3d& X);
  /// Adds `other`'s triangles, each vertex moved by X; they keep their order, after ours.
  void Append(const TriangleMesh& other, const Eigen::Isometry3d& X);
};

/// What the loader found wrong with a mesh, and what it did about it.
struct MeshReport {
  int input_triangles{0};
  int degenerate_removed{0};  // zero-area or repeated-vertex triangles dropped
  int boundary_edges{0};      // edges used by one triangle: the mesh is open
  int non_manifold_edges{0};  // edges used by more than two triangles
  int inconsistent_edges{0};  // edges two neighbours traverse the same way
  int holes_capped{0};        // boundary loops closed (HolePolicy::kCap)
  bool flipped_inside_out{false};
  bool watertight() const { return boundary_edges == 0 && non_manifold_edges == 0; }
};

/// Whether an open mesh is an error or has each boundary loop closed (by shortest edges).
enum class HolePolicy { kError, kCap };

}  // namespace ge

namespace ge {

/// A closed box mesh of full extents `size`, centred at the origin (12 triangles).
TriangleMesh MakeBoxMesh(const Eigen::Vector3d& size);

/// A closed cylinder mesh along z, base at z = 0 and top at z = height, with `segments`
/// vertices on each rim (on the circle of `radius`).
TriangleMesh MakeCylinderMesh(double radius, double height, int segments);

}  // namespace ge
