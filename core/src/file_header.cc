#include "ge/core/file_header.h"

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>

#include "ge/core/error.h"

namespace ge {
namespace {

constexpr std::size_t kMaxHeaderLines = 10'000;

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

}  // namespace

TextHeader::TextHeader(const std::string& path, const char* end_keyword) : path_(path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  while (lines_.size() < kMaxHeaderLines && std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines_.push_back(line);
    if (line.rfind(end_keyword, 0) == 0) {
      data_start_ = static_cast<std::uint64_t>(in.tellg());
      return;
    }
  }
}

std::uint64_t TextHeader::data_bytes() const {
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path_, ec);
  return ec || size < data_start_ ? 0 : size - data_start_;
}

void TextHeader::Fail(std::size_t line_index, const std::string& what) const {
  ThrowInputError({path_, static_cast<int>(line_index + 1), 0}, what);
}

std::uint64_t TextHeader::Count(std::size_t line_index, const std::vector<std::string>& words,
                                std::size_t i, const std::string& field) const {
  if (i >= words.size()) Fail(line_index, field + " is missing its count");
  const std::string& word = words[i];
  errno = 0;
  char* end = nullptr;
  const unsigned long long value = std::strtoull(word.c_str(), &end, 10);
  if (word.empty() || word[0] == '-' || *end != '\0' || errno == ERANGE) {
    Fail(line_index, field + " (" + Printable(word) + ") must be a whole number of at most " +
                         std::to_string(std::numeric_limits<std::uint64_t>::max()));
  }
  return value;
}

void TextHeader::CheckLimit(std::size_t line_index, const std::string& field, std::uint64_t count,
                            std::uint64_t max, const std::string& what) const {
  if (count > max) {
    Fail(line_index, field + " (" + std::to_string(count) + ") must be at most " +
                         std::to_string(max) + ", " + what);
  }
}

void TextHeader::CheckBytes(std::size_t line_index, const std::string& field, std::uint64_t count,
                            std::uint64_t needed) const {
  const std::uint64_t held = data_bytes();
  if (needed > held) {
    Fail(line_index, field + " (" + std::to_string(count) + ") needs at least " +
                         std::to_string(needed) + " bytes of data, but the file holds " +
                         std::to_string(held) +
                         " after its header: it is truncated, or its header is wrong");
  }
}

std::vector<std::string> Words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string Printable(const std::string& text) {
  constexpr std::size_t kMax = 40;
  std::string shown = text.substr(0, kMax);
  for (char& c : shown) {
    if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
  }
  return text.size() > kMax ? shown + "..." : shown;
}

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

std::uint64_t AsciiBytes(std::uint64_t values) { return values == 0 ? 0 : Times(values, 2) - 1; }

void CheckPlyHeader(const std::string& path, const std::vector<PlyLimit>& limits) {
  const TextHeader h(path, "end_header");
  if (!h.complete()) {  // Assimp's parser hung on such a file
    ThrowInputError({path}, "the PLY header has no end_header line (in its first " +
                                std::to_string(kMaxHeaderLines) +
                                " lines): the file is cut short, or not PLY");
  }
  bool binary = false;
  bool has_format = false;
  struct Element {
    std::size_t line;
    std::string name;
    std::uint64_t count;
    std::uint64_t min_bytes;  // per item, binary
    std::uint64_t values;     // per item, ASCII
  };
  std::vector<Element> elements;
  const auto type_size = [&](std::size_t i, const std::string& type) {
    const std::uint64_t size = PlyTypeSize(type);
    if (size == 0) h.Fail(i, "'" + Printable(type) + "' is not a PLY property type");
    return size;
  };
  for (std::size_t i = 0; i < h.lines().size(); ++i) {
    const std::vector<std::string> w = Words(h.lines()[i]);
    const std::string key = w.empty() ? "" : w[0];
    if (i == 0) {
      if (h.lines()[0] != "ply") h.Fail(i, "a PLY file starts with the line 'ply'");
    } else if (key == "format" && !has_format && w.size() == 3 && elements.empty() &&
               (w[1] == "ascii" || w[1] == "binary_little_endian" || w[1] == "binary_big_endian")) {
      has_format = true;
      binary = w[1] != "ascii";
    } else if (key == "element" && has_format && w.size() == 3) {
      elements.push_back({i, w[1], h.Count(i, w, 2, "element " + Printable(w[1])), 0, 0});
    } else if (key == "property" && !elements.empty() && w.size() == 3) {
      elements.back().min_bytes += type_size(i, w[1]);
      elements.back().values += 1;
    } else if (key == "property" && !elements.empty() && w.size() == 5 && w[1] == "list") {
      type_size(i, w[3]);
      // A list holds its length and maybe nothing else: at least the length's bytes.
      elements.back().min_bytes += type_size(i, w[2]);
      elements.back().values += 1;
    } else if (key != "comment" && key != "obj_info" &&
               !(key == "end_header" && w.size() == 1 && has_format)) {
      h.Fail(i, "'" + Printable(h.lines()[i]) +
                    "' is not a PLY header line here (format, element, property, comment, "
                    "end_header, in that order)");
    }
  }
  std::uint64_t bytes = 0;
  std::uint64_t values = 0;
  for (const Element& e : elements) {
    for (const PlyLimit& limit : limits) {
      if (e.name == limit.element) {
        h.CheckLimit(e.line, "element " + Printable(e.name), e.count, limit.max, limit.what);
      }
    }
  }
  for (const Element& e : elements) {
    const std::string field = "element " + Printable(e.name);
    bytes = Plus(bytes, Times(e.count, e.min_bytes));
    values = Plus(values, Times(e.count, e.values));
    h.CheckBytes(e.line, field, e.count, binary ? bytes : AsciiBytes(values));
  }
}

}  // namespace ge
