#pragma once

#include <cstdint>
#include <string>

#include "ge/scene_capture/scene_capture.h"

namespace ge::scene::internal {

// The most points a cloud file may hold (some 2.4 GB once read): a header claiming more is
// refused before anything is allocated.
constexpr std::uint64_t kMaxCloudPoints = 100'000'000;

// Reads a PCD file (DATA ascii, binary or binary_compressed): the x, y and z of every point,
// and X_AS from its VIEWPOINT. It trusts nothing in the file: every count is checked against
// kMaxCloudPoints and the file's bytes before anything is allocated, and every value is
// read within bounds. Throws InputError naming the file, the line and the figure.
Scan ReadPcd(const std::string& path);

}  // namespace ge::scene::internal
