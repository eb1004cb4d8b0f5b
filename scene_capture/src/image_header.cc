#include "image_header.h"

#include <cstring>
#include <fstream>
#include <vector>

#include "ge/core/error.h"

namespace ge::scene::internal {
namespace {

using Size = ImageSize;

// Reads `n` bytes at `at`, or none when the file is shorter.
std::vector<unsigned char> Bytes(std::ifstream& in, std::uint64_t at, std::size_t n) {
  std::vector<unsigned char> bytes(n);
  in.clear();
  in.seekg(static_cast<std::streamoff>(at));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(n));
  if (static_cast<std::size_t>(in.gcount()) != n) bytes.clear();
  return bytes;
}

// An unsigned integer of `n` bytes, little- or big-endian.
std::uint64_t Number(const unsigned char* at, int n, bool little) {
  std::uint64_t value = 0;
  for (int i = 0; i < n; ++i) value = value << 8 | at[little ? n - 1 - i : i];
  return value;
}

std::optional<Size> PngSize(std::ifstream& in) {
  const std::vector<unsigned char> b = Bytes(in, 0, 24);
  if (b.empty() || std::memcmp(b.data(), "\x89PNG\r\n\x1a\n", 8) != 0 ||
      std::memcmp(b.data() + 12, "IHDR", 4) != 0) {
    return std::nullopt;
  }
  return Size{Number(&b[16], 4, false), Number(&b[20], 4, false)};
}

// The first image directory's ImageWidth and ImageLength tags (classic TIFF).
std::optional<Size> TiffSize(std::ifstream& in) {
  const std::vector<unsigned char> b = Bytes(in, 0, 8);
  if (b.empty()) return std::nullopt;
  const bool little = std::memcmp(b.data(), "II*\0", 4) == 0;
  if (!little && std::memcmp(b.data(), "MM\0*", 4) != 0) return std::nullopt;
  const std::uint64_t directory = Number(&b[4], 4, little);
  const std::vector<unsigned char> count = Bytes(in, directory, 2);
  if (count.empty()) return std::nullopt;
  const std::uint64_t entries = Number(count.data(), 2, little);
  const std::vector<unsigned char> e = Bytes(in, directory + 2, 12 * entries);
  if (e.empty()) return std::nullopt;
  std::optional<std::uint64_t> width, height;
  for (std::uint64_t i = 0; i < entries; ++i) {
    const unsigned char* entry = &e[12 * i];
    const std::uint64_t tag = Number(entry, 2, little), type = Number(entry + 2, 2, little);
    if ((tag != 256 && tag != 257) || (type != 3 && type != 4)) continue;
    const std::uint64_t value = Number(entry + 8, type == 3 ? 2 : 4, little);
    (tag == 256 ? width : height) = value;
  }
  if (!width || !height) return std::nullopt;
  return Size{*width, *height};
}

// The header's dataWindow (xMin yMin xMax yMax, inclusive) of a scan-line OpenEXR file.
std::optional<Size> ExrSize(std::ifstream& in) {
  std::vector<unsigned char> b = Bytes(in, 0, 8);
  if (b.empty() || std::memcmp(b.data(), "\x76\x2f\x31\x01", 4) != 0) return std::nullopt;
  std::uint64_t at = 8;
  const auto text = [&](std::string* out) {  // a name of at most 255 bytes and its 0
    out->clear();
    for (int i = 0; i < 256; ++i) {
      const std::vector<unsigned char> c = Bytes(in, at++, 1);
      if (c.empty()) return false;
      if (c[0] == 0) return true;
      out->push_back(static_cast<char>(c[0]));
    }
    return false;
  };
  std::string name, type;
  for (int attribute = 0; attribute < 1000 && text(&name) && !name.empty(); ++attribute) {
    if (!text(&type)) return std::nullopt;
    b = Bytes(in, at, 4);
    if (b.empty()) return std::nullopt;
    const std::uint64_t size = Number(b.data(), 4, true);
    at += 4;
    if (name == "dataWindow" && type == "box2i" && size == 16) {
      b = Bytes(in, at, 16);
      if (b.empty()) return std::nullopt;
      const auto edge = [&](int i) {
        return static_cast<std::int64_t>(static_cast<std::int32_t>(Number(&b[4 * i], 4, true)));
      };
      const std::int64_t w = edge(2) - edge(0) + 1, h = edge(3) - edge(1) + 1;
      if (w <= 0 || h <= 0) return std::nullopt;
      return Size{static_cast<std::uint64_t>(w), static_cast<std::uint64_t>(h)};
    }
    at += size;
  }
  return std::nullopt;
}

}  // namespace

std::optional<ImageSize> ReadImageSize(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::optional<Size> size = PngSize(in);
  if (!size) size = TiffSize(in);
  if (!size) size = ExrSize(in);
  return size;
}

void CheckImageHeader(const std::string& path) {
  const std::optional<Size> size = ReadImageSize(path);
  if (!size) return;
  // Each side is below 2^32: the product does not overflow.
  const std::uint64_t pixels = size->width * size->height;
  if (pixels > kMaxImagePixels) {
    throw InputError(path + ": its header gives " + std::to_string(size->width) + " x " +
                     std::to_string(size->height) + " pixels (" + std::to_string(pixels) +
                     "); a depth image may have at most " + std::to_string(kMaxImagePixels));
  }
}

}  // namespace ge::scene::internal
