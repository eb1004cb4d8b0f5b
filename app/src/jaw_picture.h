#pragma once

// A jaw drawn to be looked at: four shaded views of its mesh, so that a designed jaw can be
// checked by eye before it is printed.

#include <opencv2/core.hpp>
#include <string>

#include "ge/core/mesh.h"

namespace ge::app {

/// The jaw (in its frame J: x across, y into the jaw, z along it, the tip at z = 0) from
/// the side (along x), from the part (along y), from the tip (along z) and from above at
/// an angle, on one scale, with its size in mm under the title.
cv::Mat JawPicture(const TriangleMesh& jaw, const std::string& title);

}  // namespace ge::app
