#include "run_options.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ge/core/error.h"

namespace ge::app {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(ParseShardTest, TakesKOfN) {
  const pipeline::Shard shard = ParseShard("2/5");
  EXPECT_EQ(shard.index, 2);
  EXPECT_EQ(shard.count, 5);
  for (const char* bad : {"3/2", "0/2", "2", "1/0", "1/2x", "a/b", "-1/2"}) {
    EXPECT_THAT([&] { ParseShard(bad); },
                ThrowsMessage<InputError>(HasSubstr(std::string("command line: --shard (") + bad +
                                                    ") must be K/N with 1 <= K <= N, e.g. 1/4")))
        << bad;
  }
}

}  // namespace
}  // namespace ge::app
