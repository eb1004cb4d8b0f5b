#include "ge/grasp/gripper_geometry.h"

#include "ge/collision/ray_caster.h"
#include "ge/core/error.h"
#include "ge/core/jaw_mesh.h"
#include "ge/core/mass_properties.h"

namespace ge::grasp {
namespace {

// A point strictly inside a closed mesh: its centroid when that is inside (any convex jaw),
// else the first point of a grid over its bounds that is.
Eigen::Vector3d PointInside(const TriangleMesh& mesh) {
  const collision::RayCaster caster(mesh);
  const Eigen::Vector3d centroid = ComputeMassProperties(mesh, 1.0).com;
  if (caster.Contains(centroid)) return centroid;
  const Eigen::AlignedBox3d box = mesh.Bounds();
  constexpr int kSteps = 8;
  for (int i = 0; i < kSteps; ++i) {
    for (int j = 0; j < kSteps; ++j) {
      for (int k = 0; k < kSteps; ++k) {
        const Eigen::Vector3d f = (Eigen::Vector3d(i, j, k).array() + 0.5) / kSteps;
        const Eigen::Vector3d p = box.min() + f.cwiseProduct(box.sizes());
        if (caster.Contains(p)) return p;
      }
    }
  }
  GE_DEMAND(false && "a jaw mesh with no interior");
  return centroid;
}

}  // namespace

Eigen::Isometry3d X_GJ1(const GripperDesign& g, double opening) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, opening / 2, g.tcp_offset);
  return X;
}

Eigen::Isometry3d X_GJ2(const GripperDesign& g, double opening) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0, -opening / 2, g.tcp_offset);
  return X;
}

Eigen::Vector3d BaseSize(const GripperDesign& g) {
  return {g.base.width, g.max_opening + 2 * g.JawDepth(), g.base.height};
}

Eigen::Isometry3d X_GBase(const GripperDesign& g) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, 0, g.tcp_offset - g.JawLength() - g.base.height / 2);
  return X;
}

TriangleMesh JawMesh(const GripperDesign& g) {
  return g.jaw_mesh ? *g.jaw_mesh : MakeJawMesh(g.jaw);
}

GripperGeometry::GripperGeometry(const GripperDesign& design)
    : GripperGeometry(design, JawMesh(design)) {}

GripperGeometry::GripperGeometry(const GripperDesign& design, const TriangleMesh& jaw)
    : design_(design),
      jaw_(collision::Shape::FromMesh(jaw)),
      base_(collision::Shape::FromBox(BaseSize(design))),
      p_J_inside_(PointInside(jaw)) {}

std::vector<collision::PlacedShape> GripperGeometry::Place(const Eigen::Isometry3d& X_WG,
                                                           double opening) const {
  return {{jaw_, X_WG * X_GJ1(design_, opening)},
          {jaw_, X_WG * X_GJ2(design_, opening)},
          {base_, X_WG * X_GBase(design_)}};
}

std::vector<Eigen::Vector3d> GripperGeometry::InteriorPoints(const Eigen::Isometry3d& X_WG,
                                                             double opening) const {
  return {X_WG * X_GJ1(design_, opening) * p_J_inside_,
          X_WG * X_GJ2(design_, opening) * p_J_inside_, X_WG * X_GBase(design_).translation()};
}

}  // namespace ge::grasp
