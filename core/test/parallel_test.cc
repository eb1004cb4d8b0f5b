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

TEST(ParallelForTest, EmptyRangeDoesNothing) {
  int calls = 0;
  ParallelFor(5, 5, 4, [&](std::int64_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace ge
