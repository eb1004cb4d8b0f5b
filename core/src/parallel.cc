#include "ge/core/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace ge {

void ParallelFor(std::int64_t begin, std::int64_t end, int threads,
                 const std::function<void(std::int64_t)>& body) {
  ParallelFor(begin, end, threads, [&body](int, std::int64_t i) { body(i); });
}

void ParallelFor(std::int64_t begin, std::int64_t end, int threads,
                 const std::function<void(int worker, std::int64_t)>& body) {
  const std::int64_t n = end - begin;
  if (n <= 0) return;
  const int workers = static_cast<int>(std::min<std::int64_t>(std::max(threads, 1), n));
  if (workers == 1) {
    for (std::int64_t i = begin; i < end; ++i) body(0, i);
    return;
  }
  const std::int64_t chunk = std::max<std::int64_t>(1, n / (workers * 16));
  std::atomic<std::int64_t> next{begin};
  // The first exception a body throws stops every worker from taking more items, and is
  // rethrown on the calling thread once all have joined.
  std::mutex failure_mutex;
  std::exception_ptr failure;
  auto work = [&](int worker) {
    try {
      for (;;) {
        const std::int64_t first = next.fetch_add(chunk);
        if (first >= end) return;
        const std::int64_t last = std::min(end, first + chunk);
        for (std::int64_t i = first; i < last; ++i) body(worker, i);
      }
    } catch (...) {
      next = end;
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < workers; ++t) pool.emplace_back(work, t);
  work(0);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

int HardwareThreads() { return std::max(1u, std::thread::hardware_concurrency()); }

}  // namespace ge
