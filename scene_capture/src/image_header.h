#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace ge::scene::internal {

// The most pixels a depth image may have (each is at most one point of a cloud).
constexpr std::uint64_t kMaxImagePixels = 100'000'000;

struct ImageSize {
  std::uint64_t width, height;
};

// The width and height a PNG, TIFF or OpenEXR file's header gives, or nothing when the file
// is none of these or its header is cut short.
std::optional<ImageSize> ReadImageSize(const std::string& path);

// Reads the width and height that a PNG, TIFF or OpenEXR file's header gives and refuses an
// image of more than kMaxImagePixels before OpenCV allocates for it. Files it does not
// recognise are left to OpenCV. Throws InputError naming the file and the figures.
void CheckImageHeader(const std::string& path);

}  // namespace ge::scene::internal
