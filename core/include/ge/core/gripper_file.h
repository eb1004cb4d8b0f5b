#pragma once

#include <string>

#include "ge/core/error.h"
#include "ge/core/gripper.h"

namespace ge {

/// Loads a gripper file (lengths in metres, or in mm with the `_mm` suffix; angles `_deg`):
///   name: standard
///   jaw:
///     length_mm: 100
///     width_mm: 20
///     depth_mm: 25
///     chamfer: {depth_mm: 25, angle_deg: 45}            # optional
///     cutout: {type: prismatic, depth_mm: 10, angle_deg: 120, position_mm: 20}
///          # or {type: round, depth_mm: 8, radius_mm: 10, position_mm: 20}
///     # or instead of the parameters: mesh: jaw.stl, mesh_units: mm (jaw frame J)
///   tcp_offset_mm: 20
///   max_opening_mm: 100
///   max_force: 50        # N
///   max_speed: 0.1       # m/s
///   friction: 0.4
///   base: {width_mm: 40, height_mm: 30}
/// Throws InputError naming the file, line and key of the first bad value.
GripperDesign LoadGripperFile(const std::string& path);

/// Why `g` is not a design LoadGripperFile would accept, as one sentence naming the field
/// and its value ("jaw.length (-0.1) must be positive", lengths in m, angles in degrees), or
/// "" when it is one. The loader's own checks, in its order.
std::string GripperDesignProblem(const GripperDesign& g);

/// `g` as a gripper file that LoadGripperFile reads back to the same design: lengths as
/// `_mm` keys, angles `_deg`, the limits `_mpa` and `_cm3`, each the shortest decimal that
/// reads back to the same double. A length that no `_mm` decimal gives exactly is written
/// in metres; an angle or a limit that none gives (the loader's product skips some doubles)
/// is written as the nearest, a unit in the last place off. Cutout fields that its type does
/// not use are left out. Demands a parametric jaw (no jaw_mesh).
std::string GripperFileText(const GripperDesign& g);

}  // namespace ge
