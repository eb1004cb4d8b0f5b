#pragma once

// Independent items computed in forked copies of this process. Threads share every global,
// and Bullet keeps counters in globals that each contact test bumps: two threads fighting
// over those cache lines ran 1.7x as fast as one, two processes 2x. A forked worker has its
// own copy of everything, and the workers share nothing but a work counter.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace ge {

/// What a thread that runs beside ForkedFor's workers (the episode writer, the progress
/// display) holds while it allocates, and ForkedFor holds while it forks: a child then never
/// starts with a heap lock that another thread held. glibc's malloc guards itself against
/// fork; ASan's allocator (GCC 12) does not, and its children hung in malloc.
std::mutex& ForkLock();

namespace internal {
void ForkedFor(std::int64_t begin, std::int64_t end, int workers,
               const std::function<void(std::int64_t, std::string* result)>& compute,
               const std::function<void(std::int64_t, std::string_view result)>& consume,
               const std::function<bool()>& stop);
}  // namespace internal

/// Computes compute(i) for every i in [begin, end) in `workers` child processes forked from
/// this one, and hands each result to consume(i, result) here, in the order they finish.
/// With one worker or one item, everything runs inline in this process.
///
/// A result crosses the pipe between two copies of the same program as bytes: a trivially
/// copyable one as its own, any other through its `std::string Encode() const` and
/// `static Result Decode(std::string_view)`.
///
/// The children start from this process's memory as it is at the call (copy on write), so
/// whatever compute reads must be built before. They must not touch what another thread of
/// this process owns (a store, a progress printer): only the calling thread exists in them.
/// They end with _exit: no destructor or atexit handler runs there, no stdio buffer is
/// flushed twice. A child dies with this process (PR_SET_PDEATHSIG).
///
/// `stop` is asked here, between results and at least every 20 ms: once it returns true no
/// further item starts; the running ones finish and are consumed. If compute throws in a
/// child, no further item starts anywhere and the error is rethrown here once the children
/// have ended: as InputError if it was one, else as std::runtime_error with its message. A
/// child that dies is a std::runtime_error too. If consume throws, every child is killed
/// and the exception goes on from here.
template <typename Result>
void ForkedFor(std::int64_t begin, std::int64_t end, int workers,
               const std::function<Result(std::int64_t)>& compute,
               const std::function<void(std::int64_t, const Result&)>& consume,
               const std::function<bool()>& stop) {
  constexpr bool kAsBytes = std::is_trivially_copyable_v<Result>;
  internal::ForkedFor(
      begin, end, workers,
      [&compute](std::int64_t i, std::string* out) {
        const Result r = compute(i);
        if constexpr (kAsBytes) {
          out->assign(reinterpret_cast<const char*>(&r), sizeof(Result));
        } else {
          *out = r.Encode();
        }
      },
      [&consume](std::int64_t i, std::string_view in) {
        if constexpr (kAsBytes) {
          if (in.size() != sizeof(Result))
            throw std::logic_error("a worker sent a malformed result");
          Result r;
          std::memcpy(&r, in.data(), sizeof(Result));
          consume(i, r);
        } else {
          consume(i, Result::Decode(in));
        }
      },
      stop);
}

}  // namespace ge
