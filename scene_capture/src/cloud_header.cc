#include "cloud_header.h"

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "ge/core/error.h"

namespace ge::scene::internal {
namespace {

constexpr std::uint64_t kMaxHeaderLines = 10'000;
// LZF turns at most 264 bytes into 3; a compressed PCD cannot unpack to more than this many
// times its size.
constexpr std::uint64_t kMaxCompression = 100;

// The header's lines, each with its number, and where the data starts.
class Header {
 public:
  Header(const std::string& path, const char* end_keyword)
      : path_(path), in_(path, std::ios::binary) {
    std::string line;
    while (lines_.size() < kMaxHeaderLines && std::getline(in_, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines_.push_back(line);
      if (line.rfind(end_keyword, 0) == 0) {
        data_start_ = static_cast<std::uint64_t>(in_.tellg());
        return;
      }
    }
  }

  bool complete() const { return data_start_ > 0; }
  const std::vector<std::string>& lines() const { return lines_; }
  // The bytes after the header.
  std::uint64_t data_bytes() const {
    std::error_code ec;
    const std::uint64_t size = std::filesystem::file_size(path_, ec);
    return ec || size < data_start_ ? 0 : size - data_start_;
  }
  [[noreturn]] void Fail(std::size_t line_index, const std::string& what) const {
    ThrowInputError({path_, static_cast<int>(line_index + 1), 0}, what);
  }

  // Word `i` of line `line_index` as a count: a whole number from 0 to 2^64 - 1.
  std::uint64_t Count(std::size_t line_index, const std::vector<std::string>& words, std::size_t i,
                      const std::string& field) const {
    if (i >= words.size()) Fail(line_index, field + " is missing its count");
    const std::string& word = words[i];
    errno = 0;
    char* end = nullptr;
    const unsigned long long value = std::strtoull(word.c_str(), &end, 10);
    if (word.empty() || word[0] == '-' || *end != '\0' || errno == ERANGE) {
      Fail(line_index, field + " (" + word + ") must be a whole number of at most " +
                           std::to_string(std::numeric_limits<std::uint64_t>::max()));
    }
    return value;
  }

 private:
  std::string path_;
  std::ifstream in_;
  std::vector<std::string> lines_;
  std::uint64_t data_start_{0};
};

std::vector<std::string> Words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// a * b and a + b, or the largest count where they overflow.
std::uint64_t Times(std::uint64_t a, std::uint64_t b) {
  if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a) {
    return std::numeric_limits<std::uint64_t>::max();
  }
  return a * b;
}
std::uint64_t Plus(std::uint64_t a, std::uint64_t b) {
  return b > std::numeric_limits<std::uint64_t>::max() - a
             ? std::numeric_limits<std::uint64_t>::max()
             : a + b;
}

// The bytes of `values` ASCII values at least: a digit each, and a space or a line's end
// between two.
std::uint64_t AsciiBytes(std::uint64_t values) { return values == 0 ? 0 : Times(values, 2) - 1; }

void CheckPointCount(const Header& h, std::size_t line, const std::string& field,
                     std::uint64_t points) {
  if (points > kMaxCloudPoints) {
    h.Fail(line, field + " (" + std::to_string(points) + ") must be at most " +
                     std::to_string(kMaxCloudPoints) + ", the points a cloud may hold");
  }
}

void CheckBytes(const Header& h, std::size_t line, const std::string& field, std::uint64_t count,
                std::uint64_t needed, std::uint64_t held) {
  if (needed > held) {
    h.Fail(line, field + " (" + std::to_string(count) + ") needs at least " +
                     std::to_string(needed) + " bytes of data, but the file holds " +
                     std::to_string(held) +
                     " after its header: it is truncated, or its header is wrong");
  }
}

void CheckPcd(const std::string& path) {
  Header h(path, "DATA");
  if (!h.complete()) return;  // the reader says what is wrong
  std::uint64_t point_bytes = 0;
  std::uint64_t values = 0;
  std::vector<std::uint64_t> sizes, counts;
  std::uint64_t width = 1, height = 1, points = 0;
  std::size_t points_line = 0;
  bool has_points = false;
  // PCL's reader trusts these (a header without FIELDS crashed it): each is checked here.
  std::size_t fields = 0, types = 0;
  bool has_width = false, has_height = false;
  std::size_t width_line = 0;
  for (std::size_t i = 0; i < h.lines().size(); ++i) {
    const std::vector<std::string> w = Words(h.lines()[i]);
    if (w.empty()) continue;
    if (w[0] == "FIELDS" || w[0] == "COLUMNS") {
      fields = w.size() - 1;
    } else if (w[0] == "TYPE") {
      types = w.size() - 1;
    } else if (w[0] == "SIZE" || w[0] == "COUNT") {
      std::vector<std::uint64_t>& into = w[0] == "SIZE" ? sizes : counts;
      for (std::size_t k = 1; k < w.size(); ++k) into.push_back(h.Count(i, w, k, w[0]));
      for (const std::uint64_t v : into) {
        if (w[0] == "SIZE" && v != 1 && v != 2 && v != 4 && v != 8) {
          h.Fail(i, "SIZE (" + std::to_string(v) + ") must be 1, 2, 4 or 8");
        }
        if (w[0] == "COUNT" && v == 0) h.Fail(i, "COUNT (0) must be at least 1");
      }
    } else if (w[0] == "WIDTH") {
      width = h.Count(i, w, 1, "WIDTH");
      has_width = true;
      width_line = i;
    } else if (w[0] == "HEIGHT") {
      height = h.Count(i, w, 1, "HEIGHT");
      has_height = true;
    } else if (w[0] == "POINTS") {
      points = h.Count(i, w, 1, "POINTS");
      points_line = i;
      has_points = true;
    } else if (w[0] == "DATA") {
      const auto per_field = [&](const char* key, std::size_t n, bool optional) {
        if ((n == 0 && optional) || n == fields) return;
        h.Fail(i, std::string("the header's ") + key + " gives " + std::to_string(n) +
                      " entries for its " + std::to_string(fields) + " FIELDS");
      };
      if (fields == 0) h.Fail(i, "the header names no FIELDS before DATA");
      per_field("SIZE", sizes.size(), false);
      per_field("TYPE", types, false);
      per_field("COUNT", counts.size(), true);
      if (!has_width || !has_height) {
        h.Fail(i, std::string("the header gives no ") + (has_width ? "HEIGHT" : "WIDTH") +
                      " before DATA");
      }
      const std::uint64_t claimed = has_points ? points : Times(width, height);
      const std::string field = has_points ? "POINTS" : "WIDTH x HEIGHT";
      const std::size_t line = has_points ? points_line : i;
      CheckPointCount(h, line, field, claimed);
      // An organised cloud's grid too, whatever POINTS says.
      CheckPointCount(h, width_line, "WIDTH x HEIGHT", Times(width, height));
      for (std::size_t k = 0; k < sizes.size(); ++k) {
        const std::uint64_t count = k < counts.size() ? counts[k] : 1;
        point_bytes = Plus(point_bytes, Times(sizes[k], count));
        values = Plus(values, count);
      }
      const std::string format = w.size() > 1 ? w[1] : "";
      const std::uint64_t held = h.data_bytes();
      if (format == "binary") {
        CheckBytes(h, line, field, claimed, Times(claimed, point_bytes), held);
      } else if (format == "ascii") {
        CheckBytes(h, line, field, claimed, AsciiBytes(Times(claimed, values)), held);
      } else if (format == "binary_compressed") {
        CheckBytes(h, line, field, claimed, Times(claimed, point_bytes) / kMaxCompression, held);
      }
      return;
    }
  }
}

std::uint64_t PlyTypeSize(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "int32" || type == "uint32" || type == "float" ||
      type == "float32") {
    return 4;
  }
  if (type == "double" || type == "float64") return 8;
  return 0;
}

void CheckPly(const std::string& path) {
  Header h(path, "end_header");
  if (!h.complete()) return;  // the reader says what is wrong
  bool binary = false;
  struct Element {
    std::size_t line;
    std::string name;
    std::uint64_t count;
    std::uint64_t min_bytes;  // per item, binary
    std::uint64_t values;     // per item, ASCII
  };
  std::vector<Element> elements;
  for (std::size_t i = 0; i < h.lines().size(); ++i) {
    const std::vector<std::string> w = Words(h.lines()[i]);
    if (w.empty()) continue;
    if (w[0] == "format" && w.size() > 1) {
      binary = w[1] != "ascii";
    } else if (w[0] == "element" && w.size() > 1) {
      elements.push_back({i, w[1], h.Count(i, w, 2, "element " + w[1]), 0, 0});
    } else if (w[0] == "property" && !elements.empty()) {
      // A list holds its length and maybe nothing else: at least the length's bytes.
      const bool list = w.size() > 1 && w[1] == "list";
      const std::uint64_t size = PlyTypeSize(w.size() > 1 ? w[list ? 2 : 1] : "");
      elements.back().min_bytes += size;
      elements.back().values += 1;
    }
  }
  const std::uint64_t held = h.data_bytes();
  std::uint64_t bytes = 0;
  std::uint64_t values = 0;
  for (const Element& e : elements) {
    const std::string field = "element " + e.name;
    if (e.name == "vertex") CheckPointCount(h, e.line, field, e.count);
    bytes = Plus(bytes, Times(e.count, e.min_bytes));
    values = Plus(values, Times(e.count, e.values));
    CheckBytes(h, e.line, field, e.count, binary ? bytes : AsciiBytes(values), held);
  }
}

}  // namespace

void CheckCloudHeader(const std::string& path, bool pcd) {
  if (pcd) {
    CheckPcd(path);
  } else {
    CheckPly(path);
  }
}

}  // namespace ge::scene::internal
