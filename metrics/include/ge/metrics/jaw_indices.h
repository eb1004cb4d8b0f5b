#pragma once

// The jaw's own quality indices, from its mesh alone: how hard the gripper's force bends it
// (stress) and how much material a pair of them takes (volume). Each is in [0, 1], 1 best.

#include "ge/core/mesh.h"

namespace ge::metrics {

/// The jaw as a cantilever: fixed at its base (the mesh's lowest z in frame J), the gripper's
/// whole force F on its tip (its highest z) along the closing axis y. Over cross-sections
/// z = const, sigma(z) = M(z) c(z) / I(z): M = F (z_tip - z); I the section's second moment
/// about its centroidal axis along x; c its farthest fibre from that axis. Chamfers and
/// cutouts thin the sections they cross, so any jaw mesh gets its own figure.
struct JawStress {
  double max{0};  // Pa, the largest sigma over the sections
  double at{0};   // m, the z of that section in frame J
};

/// Over `sections` planes spread evenly along the jaw (section k at (k + 1/2) / sections of
/// the way from the base): the base's own stress is 1 / (2 sections) above the last one's.
/// Demands a closed, outward-wound mesh with some length along z, force >= 0, sections >= 1.
JawStress CantileverStress(const TriangleMesh& jaw_J, double force, int sections = 400);

/// max(0, 1 - stress / limit), limit > 0 (the original used 25 MPa for printed plastic).
double StressIndex(double stress, double limit);

/// max(0, 1 - volume / limit), for both jaws' volume (m^3) against limit > 0.
double VolumeIndex(double volume, double limit);

}  // namespace ge::metrics
