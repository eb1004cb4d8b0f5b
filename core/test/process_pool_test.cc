#include "ge/core/process_pool.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "ge/core/error.h"
#include "gtest/gtest.h"

namespace ge {
namespace {

struct Square {
  std::int64_t value;
  pid_t pid;
};

Square Compute(std::int64_t i) { return {i * i, getpid()}; }

// No child may outlive a call, however it ended.
void ExpectNoChildLeft() {
  errno = 0;
  EXPECT_EQ(waitpid(-1, nullptr, WNOHANG), -1);
  EXPECT_EQ(errno, ECHILD);
}

TEST(ForkedForTest, ConsumesEveryItemOnceWithItsResult) {
  for (int workers : {1, 2, 4}) {
    std::vector<int> consumed(300, 0);
    std::vector<pid_t> pid_of(300, 0);
    ForkedFor<Square>(
        0, 300, workers, Compute,
        [&](std::int64_t i, const Square& r) {
          ++consumed[i];
          pid_of[i] = r.pid;
          EXPECT_EQ(r.value, i * i);
        },
        [] { return false; });
    for (int c : consumed) ASSERT_EQ(c, 1) << workers;
    // One worker runs inline; more run in children, never here.
    for (pid_t pid : pid_of) ASSERT_EQ(pid == getpid(), workers == 1) << workers;
    ExpectNoChildLeft();
  }
}

// A result of any length, which crosses the pipe by its own encoding.
struct Words {
  std::string text;
  std::string Encode() const { return text; }
  static Words Decode(std::string_view bytes) { return {std::string(bytes)}; }
};

TEST(ForkedForTest, AResultOfAnyLengthCrossesByItsEncoding) {
  for (int workers : {1, 2}) {
    std::vector<std::string> got(200);
    ForkedFor<Words>(
        0, 200, workers,
        [](std::int64_t i) {
          return Words{std::string(static_cast<std::size_t>(i * 97), 'a' + i % 26)};
        },
        [&](std::int64_t i, const Words& r) { got[i] = r.text; }, [] { return false; });
    for (std::size_t i = 0; i < got.size(); ++i) {
      ASSERT_EQ(got[i], std::string(i * 97, static_cast<char>('a' + i % 26))) << workers;
    }
    ExpectNoChildLeft();
  }
}

TEST(ForkedForTest, AnEmptyRangeDoesNothing) {
  int calls = 0;
  ForkedFor<Square>(
      5, 5, 4, Compute, [&](std::int64_t, const Square&) { ++calls; }, [] { return false; });
  EXPECT_EQ(calls, 0);
}

// A child's error reaches the caller with its type and message, and the other workers stop
// taking items.
TEST(ForkedForTest, AChildsErrorIsRethrownHereWithItsKind) {
  const auto failing = [](bool input) {
    return [input](std::int64_t i) -> Square {
      if (i == 10 && input) throw InputError("item 10: bad input");
      if (i == 10) throw std::logic_error("item 10 failed");
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      return Compute(i);
    };
  };
  for (int workers : {1, 3}) {
    int consumed = 0;
    const auto count = [&](std::int64_t, const Square&) { ++consumed; };
    const auto never = [] { return false; };
    try {
      ForkedFor<Square>(0, 100000, workers, failing(true), count, never);
      ADD_FAILURE() << "no InputError with " << workers << " workers";
    } catch (const InputError& e) {
      EXPECT_STREQ(e.what(), "item 10: bad input");
    }
    EXPECT_LT(consumed, 100000);
    try {
      ForkedFor<Square>(0, 100000, workers, failing(false), count, never);
      ADD_FAILURE() << "no error with " << workers << " workers";
    } catch (const InputError&) {
      ADD_FAILURE() << "a logic error became an input error";
    } catch (const std::exception& e) {
      EXPECT_STREQ(e.what(), "item 10 failed");
    }
    ExpectNoChildLeft();
  }
}

TEST(ForkedForTest, AWorkerThatDiesIsAnError) {
  const auto dying = [](std::int64_t i) -> Square {
    if (i == 3) raise(SIGKILL);
    return Compute(i);
  };
  try {
    ForkedFor<Square>(
        0, 50, 2, dying, [](std::int64_t, const Square&) {}, [] { return false; });
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "a worker process died of signal 9");
  }
  ExpectNoChildLeft();
}

// Once stop says so, no item starts; what was running is still consumed, once.
TEST(ForkedForTest, StopEndsTheLoopAndKeepsWhatFinished) {
  const auto slow = [](std::int64_t i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    return Compute(i);
  };
  std::vector<int> consumed(2000, 0);
  int total = 0;
  ForkedFor<Square>(
      0, 2000, 2, slow,
      [&](std::int64_t i, const Square&) {
        ++consumed[i];
        ++total;
      },
      [&] { return total >= 20; });
  EXPECT_GE(total, 20);
  EXPECT_LT(total, 200);  // a few poll intervals of two workers at 2 ms an item
  for (int c : consumed) ASSERT_LE(c, 1);
  ExpectNoChildLeft();
}

TEST(ForkedForTest, AThrowingConsumerKillsTheWorkersAndPropagates) {
  const auto slow = [](std::int64_t i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return Compute(i);
  };
  EXPECT_THROW(ForkedFor<Square>(
                   0, 100000, 2, slow,
                   [](std::int64_t i, const Square&) {
                     if (i >= 5) throw std::out_of_range("the consumer failed");
                   },
                   [] { return false; }),
               std::out_of_range);
  ExpectNoChildLeft();
}

}  // namespace
}  // namespace ge
