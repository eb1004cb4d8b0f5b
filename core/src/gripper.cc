#include "ge/core/gripper.h"

#include <algorithm>
#include <cmath>

#include "ge/core/jaw_mesh.h"

namespace ge {

double GripperDesign::JawLength() const {
  return jaw_mesh ? jaw_mesh->Bounds().sizes().z() : jaw.length;
}

double GripperDesign::JawDepth() const {
  return jaw_mesh ? jaw_mesh->Bounds().max().y() : jaw.depth;
}

bool GripperDesign::HasBoxJaws() const {
  return !jaw_mesh && jaw.chamfer_depth == 0 && jaw.cutout.type == CutoutType::kNone;
}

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

double TargetOpening(const GripperDesign& g, double width, double clearance) {
  return std::min(width + clearance, g.max_opening);
}

TriangleMesh JawMesh(const GripperDesign& g) {
  return g.jaw_mesh ? *g.jaw_mesh : MakeJawMesh(g.jaw);
}

}  // namespace ge
