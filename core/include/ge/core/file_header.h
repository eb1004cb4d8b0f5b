#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace ge {

/// The text header of a PLY or PCD file: its lines up to the one starting with `end_keyword`,
// and where the data starts.
class TextHeader {
 public:
  TextHeader(const std::string& path, const char* end_keyword);

  bool complete() const { return data_start_ > 0; }
  const std::string& path() const { return path_; }
  const std::vector<std::string>& lines() const { return lines_; }
  std::uint64_t data_start() const { return data_start_; }
  // The bytes after the header.
  std::uint64_t data_bytes() const;

  // Throws InputError "path:line: what" for the line of index `line_index`.
  [[noreturn]] void Fail(std::size_t line_index, const std::string& what) const;
  // Word `i` of line `line_index` as a count: a whole number from 0 to 2^64 - 1.
  std::uint64_t Count(std::size_t line_index, const std::vector<std::string>& words, std::size_t i,
                      const std::string& field) const;
  // Refuses a count over `max`, the most `what` ("the points a cloud may hold").
  void CheckLimit(std::size_t line_index, const std::string& field, std::uint64_t count,
                  std::uint64_t max, const std::string& what) const;
  // Refuses a count whose data needs more bytes than the file holds after its header.
  void CheckBytes(std::size_t line_index, const std::string& field, std::uint64_t count,
                  std::uint64_t needed) const;

 private:
  std::string path_;
  std::vector<std::string> lines_;
  std::uint64_t data_start_{0};
};

std::vector<std::string> Words(const std::string& line);
// The extension of `path` in lower case (".ply"): a file's format is named either way.
std::string LowerExtension(const std::string& path);
// `text` as a message may quote it: at most 40 characters, each unprintable one shown as '?'.
std::string Printable(const std::string& text);
// a * b and a + b, or the largest count where they overflow.
std::uint64_t Times(std::uint64_t a, std::uint64_t b);
std::uint64_t Plus(std::uint64_t a, std::uint64_t b);
// The bytes of `values` ASCII values at least: a digit each, and a space or a line's end
// between two.
std::uint64_t AsciiBytes(std::uint64_t values);

/// The most items of one element a PLY file may hold, and what the limit is ("the points a
/// cloud may hold").
struct PlyLimit {
  std::string element;
  std::uint64_t max;
  std::string what;
};

/// Checks a PLY header before a library reads the file: each line is one the format defines
/// (the libraries' parsers hung on others), every element's count is within its limit, and
/// the bytes after the header can hold the counts. Throws InputError naming the file, the
/// line and the figure.
void CheckPlyHeader(const std::string& path, const std::vector<PlyLimit>& limits);

}  // namespace ge
