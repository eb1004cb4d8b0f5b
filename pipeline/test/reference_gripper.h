#pragma once

#include <string>

#include "ge/core/reference.h"
#include "gtest/gtest.h"

namespace ge::pipeline {

/// One of the seven reference grippers, by name.
inline GripperDesign Reference(const std::string& name) {
  for (const GripperDesign& g : ReferenceGrippers()) {
    if (g.name == name) return g;
  }
  ADD_FAILURE() << name;
  return {};
}

}  // namespace ge::pipeline
