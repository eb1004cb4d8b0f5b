#include "ge/core/error.h"

#include <cstdio>
#include <cstdlib>

namespace ge {

std::string SourceLocation::ToString() const {
  std::string out = file;
  if (line > 0) {
    out += ":" + std::to_string(line);
    if (column > 0) out += ":" + std::to_string(column);
  }
  return out;
}

void ThrowInputError(const SourceLocation& at, std::string_view what) {
  throw InputError(at.ToString() + ": " + std::string(what));
}

namespace internal {
void DemandFailed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: internal invariant failed: %s\n", file, line, condition);
  std::abort();
}
}  // namespace internal

}  // namespace ge
