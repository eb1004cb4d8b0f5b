#pragma once

// The jaw's own quality indices, from its mesh alone: how hard the gripper's force bends it
// (stress) and how much material a pair of them takes (volume). Each is in [0, 1], 1 best.

#include "ge/core/gripper.h"
#include "ge/core/mesh.h"

namespace ge::metrics {

/// The jaw as a cantilever: fixed at its base (the mesh's lowest z in frame J), the gripper's
/// whole force F on it `load` behind its tip (its highest z), along the closing axis y. Over
/// cross-sections z = const, sigma(z) = M(z) c(z) / I(z): M = F (z_load - z); I the
/// section's second moment about its centroidal axis along x; c its farthest fibre from
/// that axis. Chamfers and cutouts thin the sections they cross, so any jaw mesh gets its
/// own figure. The gripper loads it at the TCP, where it holds the part: at the tip itself
/// a knife edge (jaw b) would take a stress without bound, sigma ~ 1 / (distance from tip).
struct JawStress {
  double max{0};  // Pa, the largest sigma over the sections
  double at{0};   // m, the z of that section in frame J
};

/// Over `sections` planes spread evenly from the base to the load (section k at
/// (k + 1/2) / sections of the way): the base's own stress is 1 / (2 sections) above the
/// last one's. Demands a closed, outward-wound mesh with some length along z, force >= 0,
/// 0 <= load < the jaw's length, sections >= 1.
JawStress CantileverStress(const TriangleMesh& jaw_J, double force, double load,
                           int sections = 400);

/// max(0, 1 - stress / limit), limit > 0 (the original used 25 MPa for printed plastic).
double StressIndex(double stress, double limit);

/// max(0, 1 - volume / limit), for both jaws' volume (m^3) against limit > 0.
double VolumeIndex(double volume, double limit);

/// A gripper's jaw figures and their indices.
struct JawIndices {
  JawStress stress;        // under the gripper's whole force
  double stress_index{0};  // against the gripper's stress limit
  double volume{0};        // m^3, both jaws
  double volume_index{0};  // against the gripper's volume limit
};

/// The indices of the gripper's pair of jaws (JawMesh) closed with its whole force on a part
/// at its TCP, against its limits.
JawIndices JawIndicesOf(const GripperDesign& g);

}  // namespace ge::metrics
