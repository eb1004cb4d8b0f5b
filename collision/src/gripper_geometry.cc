#include "ge/collision/gripper_geometry.h"

#include "ge/collision/ray_caster.h"
#include "ge/core/error.h"
#include "ge/core/mass_properties.h"

namespace ge::collision {
namespace {

// A point strictly inside a closed mesh: its centroid when that is inside (any convex jaw),
// else the first point of a grid over its bounds that is.
Eigen::Vector3d PointInside(const TriangleMesh& mesh) {
  const RayCaster caster(mesh);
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

GripperGeometry::GripperGeometry(const GripperDesign& design)
    : GripperGeometry(design, JawMesh(design)) {}

GripperGeometry::GripperGeometry(const GripperDesign& design, const TriangleMesh& jaw)
    : design_(design),
      jaw_(design.HasBoxJaws() ? Shape::FromBox(jaw.Bounds().sizes()) : Shape::FromMesh(jaw)),
      X_JShape_(design.HasBoxJaws() ? Eigen::Translation3d(jaw.Bounds().center())
                                    : Eigen::Translation3d(Eigen::Vector3d::Zero())),
      base_(Shape::FromBox(BaseSize(design))),
      p_J_inside_(PointInside(jaw)) {}

std::vector<PlacedShape> GripperGeometry::Place(const Eigen::Isometry3d& X_WG,
                                                double opening) const {
  return {{jaw_, X_WG * X_GJ1(design_, opening) * X_JShape_},
          {jaw_, X_WG * X_GJ2(design_, opening) * X_JShape_},
          {base_, X_WG * X_GBase(design_)}};
}

std::vector<Eigen::Vector3d> GripperGeometry::InteriorPoints(const Eigen::Isometry3d& X_WG,
                                                             double opening) const {
  return {X_WG * X_GJ1(design_, opening) * p_J_inside_,
          X_WG * X_GJ2(design_, opening) * p_J_inside_, X_WG * X_GBase(design_).translation()};
}

}  // namespace ge::collision
