#include "ge/core/parallel.h"

#include <atomic>
#include <stdexcept>
#include <vector>

#include "gtest/gtest.h"

namespace ge {
namespace {

TEST(ParallelForTest, VisitsEveryItemOnce) {
  for (int threads : {1, 2, 7}) {
    std::vector<std::atomic<int>> visits(1000);
    ParallelFor(0, 1000, threads, [&](std::int64_t i) { visits[i]++; });
    for (const auto& v : visits) ASSERT_EQ(v.load(), 1) << threads;
  }
}

TEST(ParallelForTest, WorkerIndicesStayInRange) {
  std::vector<int> worker_of(500, -1);
  ParallelFor(0, 500, 3, [&](int worker, std::int64_t i) { worker_of[i] = worker; });
  for (int w : worker_of) {
    ASSERT_GE(w, 0);
    ASSERT_LT(w, 3);
  }
}

TEST(ParallelForTest, EmptyRangeDoesNothing) {
  int calls = 0;
  ParallelFor(5, 5, 4, [&](std::int64_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

// A throwing body used to end the program (an exception escaping a std::thread calls
// std::terminate): it must reach the caller, from whichever worker threw it, and stop the
// loop from handing out further items.
TEST(ParallelForTest, AnExceptionInABodyReachesTheCallerAndStopsTheLoop) {
  for (int threads : {1, 2, 4}) {
    std::atomic<int> calls{0};
    try {
      ParallelFor(0, 100000, threads, [&](std::int64_t i) {
        ++calls;
        if (i == 10) throw std::runtime_error("item 10 failed");
      });
      ADD_FAILURE() << "no exception with " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "item 10 failed");
    }
    // Each worker finishes at most its current chunk (100000 / (threads * 16) items).
    EXPECT_LT(calls.load(), 100000) << threads;
  }
}

}  // namespace
}  // namespace ge
