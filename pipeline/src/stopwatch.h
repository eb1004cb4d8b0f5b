#pragma once

#include <chrono>

namespace ge::pipeline::internal {

/// Wall time since construction, for the per-stage timings of the reports.
class Stopwatch {
 public:
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace ge::pipeline::internal
