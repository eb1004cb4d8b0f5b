#pragma once

#include "ge/core/object_model.h"
#include "yaml_input.h"

namespace ge::internal {

/// Reads an object's keys from a mapping (an object file, or one inlined in a task).
ObjectModel ReadObject(MapReader& in, const std::string& default_name);

}  // namespace ge::internal
