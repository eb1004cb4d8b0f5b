#pragma once

#include <optional>
#include <string>

#include "ge/core/mesh.h"

namespace ge {

/// Frames of a parallel-jaw gripper (all right-handed, metres):
///
///   G, the gripper frame: origin at the TCP, midway between the jaws' inner faces;
///      +z is the approach direction (from the base towards the fingertips and the part),
///      +y is the closing axis: jaw 1 sits on +y, jaw 2 on -y, and they close towards y = 0.
///   J, a jaw's own frame: origin on the inner face at the fingertip, on its centre line;
///      the jaw occupies x in [-W/2, W/2], y in [0, D] (+y away from the part, into the jaw)
///      and z in [-L, 0] (the tip at z = 0, the base end at z = -L).
///
/// With the jaws `opening` apart: X_GJ1 = Translation(0, opening/2, tcp_offset) and
/// X_GJ2 = Translation(0, -opening/2, tcp_offset) * RotZ(pi), so the TCP lies tcp_offset
/// behind the fingertips. The base (palm) is a box behind the jaws:
/// x in [-base.width/2, base.width/2], y spanning both jaws at full opening,
/// z in [tcp_offset - L - base.height, tcp_offset - L].

/// A cut across the jaw's inner face, running along x (the jaw's width).
enum class CutoutType { kNone, kPrismatic, kRound };

struct JawCutout {
  CutoutType type{CutoutType::kNone};
  double depth{0};     // m, deepest point of the cut below the inner face
  double angle{0};     // rad, opening angle of the V (prismatic)
  double radius{0};    // m, radius of the round cut
  double position{0};  // m, from the fingertip back along the jaw to the cut's centre line
};

/// Parametric jaw: a box with an optional chamfer at the tip's outer edge and a cutout.
struct JawParams {
  double length{0.1};       // m, L along z
  double width{0.02};       // m, W along x
  double depth{0.025};      // m, D along y (thickness in the closing direction)
  double chamfer_depth{0};  // m, thickness removed at the tip from the outer face (<= D)
  double chamfer_angle{0};  // rad, between the chamfer face and the jaw's length axis
  JawCutout cutout;
};

struct GripperBase {
  double width{0.04};   // m, along x
  double height{0.03};  // m, along z
};

struct GripperDesign {
  std::string name;
  JawParams jaw;                         // used unless jaw_mesh is given
  std::optional<TriangleMesh> jaw_mesh;  // a jaw given as a mesh, in the J frame
  double tcp_offset{0.02};               // m, TCP behind the fingertips
  double max_opening{0.1};               // m, distance between the inner faces, fully open
  double max_force{50};                  // N, closing force limit
  double max_speed{0.1};                 // m/s, per jaw
  double friction{0.4};                  // Coulomb coefficient of the jaw material
  double stress_limit{25e6};    // Pa, the jaw's allowed bending stress (the stress index's 0)
  double volume_limit{200e-6};  // m^3, both jaws' volume at which the volume index reaches 0
  GripperBase base;

  /// Length of the jaw along z (from the parameters or the mesh's extent).
  double JawLength() const;
  /// Thickness of the jaw along y.
  double JawDepth() const;
  /// True for parametric jaws without chamfer or cutout: plain boxes, which collide faster
  /// as primitives than as meshes.
  bool HasBoxJaws() const;
};

/// Pose of jaw 1 (+y) and jaw 2 (-y) in the gripper frame for an opening (m) between the
/// inner faces.
Eigen::Isometry3d X_GJ1(const GripperDesign& g, double opening);
Eigen::Isometry3d X_GJ2(const GripperDesign& g, double opening);
/// Pose of the base box's centre, and its size.
Eigen::Isometry3d X_GBase(const GripperDesign& g);
Eigen::Vector3d BaseSize(const GripperDesign& g);

/// Opening (m) of the gripper placed for a grasp: the width plus the clearance, capped at
/// the gripper's maximum.
double TargetOpening(const GripperDesign& g, double width, double clearance);

/// The jaw surface in its frame J: the given mesh, or the one generated from the parameters.
TriangleMesh JawMesh(const GripperDesign& g);

}  // namespace ge
