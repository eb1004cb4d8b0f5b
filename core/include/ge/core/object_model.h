#pragma once

#include <string>

#include "ge/core/error.h"
#include "ge/core/mass_properties.h"
#include "ge/core/mesh.h"

namespace ge {

/// A part to be grasped: its surface, in its own frame O, and its physical properties.
struct ObjectModel {
  std::string name;
  std::string source;     // the object file (or "built-in")
  std::string mesh_file;  // the mesh it was loaded from, if any
  TriangleMesh mesh;      // closed, outward-wound, metres
  MeshReport mesh_report;
  double mass{1.0};                   // kg
  double friction{0.4};               // Coulomb coefficient of the part's material
  MassProperties mass_properties;     // com and inertia used by the physics
  bool mass_properties_given{false};  // true when the file gave com and inertia
  /// Largest distance from the com to the surface (m): the torque scale of epsilon.
  double torque_radius{0};
};

/// Builds an object from a mesh with computed mass properties (for generated parts).
ObjectModel MakeObjectModel(std::string name, TriangleMesh mesh, double mass, double friction);

/// Loads an object file:
///   name: rotorcap            # optional; defaults to the file's stem
///   mesh: parts/rotorcap.stl  # relative to this file
///   mesh_units: m             # m | mm
///   holes: error              # error | cap (close each boundary loop of an open mesh)
///   mass: 1.0                 # kg
///   friction: 0.4
///   com: [x, y, z]            # optional, m, mesh frame; with inertia
///   inertia: [ixx, iyy, izz, ixy, ixz, iyz]  # optional, kg m^2 about com
ObjectModel LoadObjectFile(const std::string& path);

}  // namespace ge
