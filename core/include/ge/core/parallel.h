#pragma once

#include <cstdint>
#include <functional>

namespace ge {

/// Runs body(i) for every i in [begin, end) on `threads` threads (1 runs inline). Items are
/// handed out in small chunks, so uneven costs balance. If body throws, no further items
/// start, the running ones finish, and the first exception is rethrown here.
void ParallelFor(std::int64_t begin, std::int64_t end, int threads,
                 const std::function<void(std::int64_t)>& body);

/// The same, telling body which worker (0 .. threads-1) runs it: for per-thread scratch.
void ParallelFor(std::int64_t begin, std::int64_t end, int threads,
                 const std::function<void(int worker, std::int64_t)>& body);

/// The machine's hardware threads (at least 1).
int HardwareThreads();

}  // namespace ge
