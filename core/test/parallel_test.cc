#include "ge/core/parallel.h"

#include <atomic>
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

}  // namespace
}  // namespace ge
