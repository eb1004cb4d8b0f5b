#pragma once

#include "ge/core/geometry.h"
#include "ge/core/object_model.h"
#include "yaml_input.h"

namespace ge::internal {

/// Reads an object's keys from a mapping (an object file, or one inlined in a task).
ObjectModel ReadObject(MapReader& in, const std::string& default_name);

/// A box's `size` (or `size_mm`): three positive lengths, for a shape and an obstacle alike.
const ParamSpec<Box>& BoxSizeSpec();

}  // namespace ge::internal
