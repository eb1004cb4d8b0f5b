#pragma once

#include <cstdint>
#include <string>

#include "ge/core/error.h"
#include "ge/core/mesh.h"

namespace ge {

/// The most triangles (and vertices) a mesh file may hold: more is refused with the file and
/// the figure, before a reader allocates for them where the file's header gives the count.
constexpr std::uint64_t kMaxMeshTriangles = 5'000'000;
/// The largest mesh file read (an ASCII STL of kMaxMeshTriangles is some 1.3 GB).
constexpr std::uint64_t kMaxMeshFileBytes = 2'000'000'000;

struct MeshLoadOptions {
  double scale{1.0};                     // file units to metres (0.001 for a file in mm)
  HolePolicy holes{HolePolicy::kError};  // what to do with an open mesh
};

/// Loads an STL (ASCII or binary), OBJ or PLY file into a welded, outward-wound mesh.
/// Normals in the file are ignored: they come from the winding. Degenerate triangles are
/// dropped; a mesh that is empty, non-manifold, inconsistently wound, or open (unless
/// holes == kCap) throws InputError naming the file and the counts. `report` may be null.
TriangleMesh LoadMesh(const std::string& path, const MeshLoadOptions& options, MeshReport* report);

/// The mesh as a binary STL file's bytes, its coordinates multiplied by `scale` (1000 for a
/// file in mm); each facet's normal from its winding. Write them with a whole-or-nothing
/// write: a printer's slicer given half a file prints half a jaw.
std::string BinaryStl(const TriangleMesh& mesh, double scale);

/// Merges vertices closer than `tolerance` (m), drops degenerate triangles, then checks
/// the edges and, if the mesh is closed and wound inwards, flips it. Exposed for tests and
/// for meshes built in code.
TriangleMesh CleanMesh(const TriangleMesh& raw, double tolerance, HolePolicy holes,
                       MeshReport* report);

}  // namespace ge
