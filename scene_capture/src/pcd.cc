// Our own PCD reader: PCL's trusts its header and crashed on files it should refuse.
#include "pcd.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>

#include "ge/core/error.h"
#include "ge/core/file_header.h"

namespace ge::scene::internal {
namespace {

struct Field {
  std::string name;
  char type{'F'};           // I (signed), U (unsigned) or F (floating point)
  std::uint64_t size{4};    // bytes of one value
  std::uint64_t count{1};   // values
  std::uint64_t offset{0};  // bytes before it in a point
  std::uint64_t value{0};   // values before it in an ASCII line
  std::uint64_t bytes() const { return size * count; }
  bool numeric() const {
    return type == 'F'
               ? size == 4 || size == 8
               : (type == 'I' || type == 'U') && (size == 1 || size == 2 || size == 4 || size == 8);
  }
};

struct Layout {
  std::vector<Field> fields;
  std::uint64_t points{0};
  std::uint64_t point_bytes{0};
  std::uint64_t values{0};  // per point
  std::string format;
  std::size_t points_line{0};  // where the count of points was given
  std::string points_field;
  float viewpoint[7]{0, 0, 0, 1, 0, 0, 0};
  std::size_t xyz[3]{0, 0, 0};  // indices into `fields`: a copy stays valid

  const Field& axis(int i) const { return fields[xyz[i]]; }
};

const char* const kCloudLimit = "the points a cloud may hold";

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw InputError(path + ": " + what);
}

// The words after the first, as the file gives them (for a message).
std::string Rest(const std::vector<std::string>& words) {
  std::string text;
  for (std::size_t i = 1; i < words.size(); ++i) text += (i > 1 ? " " : "") + words[i];
  return Printable(text);
}

// What the header's lines give, as they are read.
struct HeaderValues {
  std::vector<std::string> names, types;
  std::vector<std::uint64_t> sizes, counts;
  std::uint64_t width{0}, height{0}, points{0};
  std::size_t width_line{0};
  std::set<std::string> seen;
};

// At the DATA line (index `i`): checks what the header gave, lays out the fields, and checks
// the counts against the limit and the file's bytes.
void FinishAtData(const TextHeader& h, std::size_t i, const std::vector<std::string>& w,
                  const HeaderValues& v, Layout* out) {
  out->format = w.size() > 1 ? w[1] : "";
  if (out->format != "ascii" && out->format != "binary" && out->format != "binary_compressed") {
    h.Fail(i, "DATA (" + Printable(out->format) + ") must be ascii, binary or binary_compressed");
  }
  const auto per_field = [&](const char* what, std::size_t n, bool optional) {
    if ((n == 0 && optional) || n == v.names.size()) return;
    h.Fail(i, std::string("the header's ") + what + " gives " + std::to_string(n) +
                  " entries for its " + std::to_string(v.names.size()) + " FIELDS");
  };
  if (v.names.empty()) h.Fail(i, "the header names no FIELDS before DATA");
  per_field("SIZE", v.sizes.size(), false);
  per_field("TYPE", v.types.size(), false);
  per_field("COUNT", v.counts.size(), true);
  if (!v.seen.count("WIDTH") || !v.seen.count("HEIGHT")) {
    h.Fail(i, std::string("the header gives no ") + (v.seen.count("WIDTH") ? "HEIGHT" : "WIDTH") +
                  " before DATA");
  }
  const bool has_points = v.seen.count("POINTS") > 0;
  out->points = has_points ? v.points : Times(v.width, v.height);
  out->points_field = has_points ? "POINTS" : "WIDTH x HEIGHT";
  if (!has_points) out->points_line = i;
  h.CheckLimit(out->points_line, out->points_field, out->points, kMaxCloudPoints, kCloudLimit);
  h.CheckLimit(v.width_line, "WIDTH x HEIGHT", Times(v.width, v.height), kMaxCloudPoints,
               kCloudLimit);
  if (out->points != v.width * v.height) {
    h.Fail(out->points_line, "POINTS (" + std::to_string(v.points) +
                                 ") differs from WIDTH x HEIGHT (" +
                                 std::to_string(v.width * v.height) + ")");
  }
  for (std::size_t k = 0; k < v.names.size(); ++k) {
    Field f{v.names[k],       v.types[k][0], v.sizes[k], v.counts.empty() ? 1 : v.counts[k],
            out->point_bytes, out->values};
    out->point_bytes = Plus(out->point_bytes, Times(f.size, f.count));
    out->values = Plus(out->values, f.count);
    out->fields.push_back(f);
  }
  const std::uint64_t data_bytes = Times(out->points, out->point_bytes);
  if (out->format == "binary") {
    h.CheckBytes(out->points_line, out->points_field, out->points, data_bytes);
  } else if (out->format == "ascii") {
    h.CheckBytes(out->points_line, out->points_field, out->points,
                 AsciiBytes(Times(out->points, out->values)));
  } else {
    // LZF turns at most 264 bytes into 3: the data cannot unpack to over 100 times its size.
    h.CheckBytes(out->points_line, out->points_field, out->points, data_bytes / 100);
  }
}

// Reads the header up to its DATA line, checks it, and lays out the fields.
Layout ReadLayout(const TextHeader& h) {
  Layout out;
  HeaderValues v;
  for (std::size_t i = 0; i < h.lines().size(); ++i) {
    const std::vector<std::string> w = Words(h.lines()[i]);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string key = w[0] == "COLUMNS" ? "FIELDS" : w[0];
    if (!v.seen.insert(key).second) h.Fail(i, "the header gives " + key + " twice");
    if (key == "VERSION") {
    } else if (key == "FIELDS") {
      v.names.assign(w.begin() + 1, w.end());
    } else if (key == "TYPE") {
      v.types.assign(w.begin() + 1, w.end());
      for (const std::string& t : v.types) {
        if (t != "I" && t != "U" && t != "F")
          h.Fail(i, "TYPE (" + Printable(t) + ") must be I, U or F");
      }
    } else if (key == "SIZE" || key == "COUNT") {
      std::vector<std::uint64_t>& into = key == "SIZE" ? v.sizes : v.counts;
      for (std::size_t k = 1; k < w.size(); ++k) into.push_back(h.Count(i, w, k, key));
      for (const std::uint64_t n : into) {
        if (key == "SIZE" && n != 1 && n != 2 && n != 4 && n != 8) {
          h.Fail(i, "SIZE (" + std::to_string(n) + ") must be 1, 2, 4 or 8");
        }
        if (key == "COUNT" && n == 0) h.Fail(i, "COUNT (0) must be at least 1");
      }
    } else if (key == "WIDTH") {
      v.width = h.Count(i, w, 1, "WIDTH");
      v.width_line = i;
    } else if (key == "HEIGHT") {
      v.height = h.Count(i, w, 1, "HEIGHT");
    } else if (key == "POINTS") {
      v.points = h.Count(i, w, 1, "POINTS");
      out.points_line = i;
    } else if (key == "VIEWPOINT") {
      bool ok = w.size() == 8;
      for (std::size_t k = 1; ok && k < w.size(); ++k) {
        char* end = nullptr;
        out.viewpoint[k - 1] = std::strtof(w[k].c_str(), &end);
        ok = *end == '\0' && std::isfinite(out.viewpoint[k - 1]);
      }
      const float* q = out.viewpoint + 3;
      if (!ok || q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] == 0) {
        h.Fail(i, "VIEWPOINT (" + Rest(w) +
                      ") must be 7 finite numbers: a position, and a quaternion w x y z not 0");
      }
    } else if (key == "DATA") {
      FinishAtData(h, i, w, v, &out);
    } else {
      h.Fail(i, "'" + Printable(w[0]) +
                    "' is not a PCD header line (VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, "
                    "HEIGHT, VIEWPOINT, POINTS, DATA)");
    }
  }
  if (out.points == 0) Fail(h.path(), "holds no points");
  for (int axis = 0; axis < 3; ++axis) {
    const std::string name(1, "xyz"[axis]);
    const auto it = std::find_if(out.fields.begin(), out.fields.end(),
                                 [&](const Field& f) { return f.name == name; });
    if (it == out.fields.end()) Fail(h.path(), "the cloud has no '" + name + "' field");
    out.xyz[axis] = static_cast<std::size_t>(it - out.fields.begin());
    if (!it->numeric()) {
      Fail(h.path(), "the cloud's '" + name + "' field (TYPE " + std::string(1, it->type) +
                         ", SIZE " + std::to_string(it->size) + ") is not a number");
    }
  }
  return out;
}

// The value at `at` of a numeric field.
double Decode(const std::uint8_t* at, const Field& f) {
  const auto read = [at](auto value) {
    std::memcpy(&value, at, sizeof(value));
    return static_cast<double>(value);
  };
  switch (f.type == 'F' ? 10 + f.size : (f.type == 'I' ? 20 : 30) + f.size) {
    case 14:
      return read(float{});
    case 18:
      return read(double{});
    case 21:
      return read(std::int8_t{});
    case 22:
      return read(std::int16_t{});
    case 24:
      return read(std::int32_t{});
    case 28:
      return read(std::int64_t{});
    case 31:
      return read(std::uint8_t{});
    case 32:
      return read(std::uint16_t{});
    case 34:
      return read(std::uint32_t{});
    default:
      return read(std::uint64_t{});
  }
}

// An ASCII value of a numeric field, or false. Floats are read at their own precision, as
// the writer printed them.
bool Parse(const std::string& word, const Field& f, double* value) {
  char* end = nullptr;
  errno = 0;
  if (f.type == 'F') {
    *value = f.size == 4 ? static_cast<double>(std::strtof(word.c_str(), &end))
                         : std::strtod(word.c_str(), &end);
    return *end == '\0' && !word.empty();
  }
  const int bits = static_cast<int>(8 * f.size);
  if (f.type == 'I') {
    const long long v = std::strtoll(word.c_str(), &end, 10);
    const long long limit =
        bits == 64 ? std::numeric_limits<long long>::max() : (1LL << (bits - 1)) - 1;
    *value = static_cast<double>(v);
    return *end == '\0' && !word.empty() && errno == 0 && v <= limit && v >= -limit - 1;
  }
  const unsigned long long v = std::strtoull(word.c_str(), &end, 10);
  const unsigned long long limit =
      bits == 64 ? std::numeric_limits<unsigned long long>::max() : (1ULL << bits) - 1;
  *value = static_cast<double>(v);
  return *end == '\0' && !word.empty() && word[0] != '-' && errno == 0 && v <= limit;
}

void ReadAscii(const TextHeader& h, const Layout& layout, std::ifstream& in, Scan* scan) {
  std::string line;
  std::size_t line_index = h.lines().size();
  while (scan->points.size() < layout.points && std::getline(in, line)) {
    const std::vector<std::string> w = Words(line);
    if (!w.empty()) {
      if (w.size() != layout.values) {
        h.Fail(line_index, "a point of " + std::to_string(w.size()) +
                               " values, but the FIELDS give " + std::to_string(layout.values));
      }
      Eigen::Vector3d p;
      for (int axis = 0; axis < 3; ++axis) {
        const Field& f = layout.axis(axis);
        if (!Parse(w[f.value], f, &p[axis])) {
          h.Fail(line_index, "'" + Printable(w[f.value]) + "' is not a value of field " + f.name +
                                 " (TYPE " + std::string(1, f.type) + ", SIZE " +
                                 std::to_string(f.size) + ")");
        }
      }
      scan->points.push_back(p);
    }
    ++line_index;
  }
  if (scan->points.size() < layout.points) {
    Fail(h.path(), "holds " + std::to_string(scan->points.size()) + " of the " +
                       std::to_string(layout.points) + " points its header gives: it is truncated");
  }
}

// Unpacks LZF (Lehmann's format, as PCL writes it) into exactly `out_size` bytes, or false.
bool Unlzf(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out, std::size_t out_size) {
  std::size_t i = 0, o = 0;
  while (i < in_size) {
    const std::size_t control = in[i++];
    if (control < 32) {  // a run of control + 1 bytes as they are
      const std::size_t n = control + 1;
      if (n > in_size - i || n > out_size - o) return false;
      std::memcpy(out + o, in + i, n);
      i += n;
      o += n;
      continue;
    }
    // A copy of earlier output: length in the top 3 bits (7: plus the next byte), distance in
    // the low 5 and the next byte.
    std::size_t n = control >> 5;
    if (n == 7) {
      if (i == in_size) return false;
      n += in[i++];
    }
    if (i == in_size) return false;
    const std::size_t back = ((control & 0x1f) << 8) + in[i++] + 1;
    n += 2;
    if (back > o || n > out_size - o) return false;
    for (const std::size_t end = o + n; o < end; ++o) out[o] = out[o - back];
  }
  return o == out_size;
}

std::vector<std::uint8_t> ReadBytes(const TextHeader& h, std::ifstream& in, std::uint64_t n) {
  std::vector<std::uint8_t> bytes(n);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(n));
  if (static_cast<std::uint64_t>(in.gcount()) != n) Fail(h.path(), "its data is truncated");
  return bytes;
}

}  // namespace

Scan ReadPcd(const std::string& path) {
  const TextHeader h(path, "DATA");
  if (!h.complete()) Fail(path, "not a PCD file, or its header is cut short (no DATA line)");
  const Layout layout = ReadLayout(h);
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(h.data_start()));

  Scan scan;
  scan.source = path;
  scan.points.reserve(layout.points);
  if (layout.format == "ascii") {
    ReadAscii(h, layout, in, &scan);
  } else {
    const std::uint64_t data_bytes = layout.points * layout.point_bytes;
    std::vector<std::uint8_t> data;
    // Where field f of point i is: f's base + i * f's stride. Binary data is a row per point;
    // compressed data unpacks to a plane per field.
    bool planes = layout.format == "binary_compressed";
    if (!planes) {
      data = ReadBytes(h, in, data_bytes);
    } else {
      const std::vector<std::uint8_t> sizes = ReadBytes(h, in, 8);
      std::uint32_t packed = 0, unpacked = 0;
      std::memcpy(&packed, sizes.data(), 4);
      std::memcpy(&unpacked, sizes.data() + 4, 4);
      if (unpacked != data_bytes) {
        Fail(path, "its compressed data unpacks to " + std::to_string(unpacked) +
                       " bytes, but the header's " + std::to_string(layout.points) + " points of " +
                       std::to_string(layout.point_bytes) + " bytes need " +
                       std::to_string(data_bytes));
      }
      if (packed > h.data_bytes() - 8) {
        Fail(path, "its compressed data of " + std::to_string(packed) +
                       " bytes is longer than the file: it is truncated");
      }
      const std::vector<std::uint8_t> lzf = ReadBytes(h, in, packed);
      data.resize(data_bytes);
      if (!Unlzf(lzf.data(), lzf.size(), data.data(), data.size())) {
        Fail(path, "its compressed data is damaged");
      }
    }
    for (std::uint64_t i = 0; i < layout.points; ++i) {
      Eigen::Vector3d p;
      for (int axis = 0; axis < 3; ++axis) {
        const Field& f = layout.axis(axis);
        const std::uint64_t at =
            planes ? layout.points * f.offset + i * f.bytes() : f.offset + i * layout.point_bytes;
        p[axis] = Decode(data.data() + at, f);
      }
      scan.points.push_back(p);
    }
  }
  const float* v = layout.viewpoint;
  scan.X_AS.linear() =
      Eigen::Quaternionf(v[3], v[4], v[5], v[6]).cast<double>().normalized().toRotationMatrix();
  scan.X_AS.translation() = Eigen::Vector3f(v[0], v[1], v[2]).cast<double>();
  return scan;
}

}  // namespace ge::scene::internal
