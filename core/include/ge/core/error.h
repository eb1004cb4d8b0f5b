#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace ge {

/// Where in a user's file something was found. line/column are 1-based; 0 means unknown.
struct SourceLocation {
  std::string file;
  int line{0};
  int column{0};
  /// "file:line:col" (or "file" when the line is unknown).
  std::string ToString() const;
};

/// Bad user input: a file, a YAML value, a mesh or a command-line argument. Only the app
/// catches it, printing what() and exiting with code 2, and the Python module, raising
/// ValueError(what()).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws InputError("file:line:col: what").
[[noreturn]] void ThrowInputError(const SourceLocation& at, std::string_view what);

namespace internal {
[[noreturn]] void DemandFailed(const char* condition, const char* file, int line);
}  // namespace internal

}  // namespace ge

/// Checks an internal invariant (not user input): aborts with file and line when false.
#define GE_DEMAND(condition)                                        \
  do {                                                              \
    if (!(condition)) {                                             \
      ::ge::internal::DemandFailed(#condition, __FILE__, __LINE__); \
    }                                                               \
  } while (false)
