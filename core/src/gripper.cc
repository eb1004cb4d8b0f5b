#include "ge/core/gripper.h"

namespace ge {

double GripperDesign::JawLength() const {
  return jaw_mesh ? jaw_mesh->Bounds().sizes().z() : jaw.length;
}

double GripperDesign::JawDepth() const {
  return jaw_mesh ? jaw_mesh->Bounds().max().y() : jaw.depth;
}

}  // namespace ge
