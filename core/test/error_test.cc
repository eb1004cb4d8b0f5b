#include "ge/core/error.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ge {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(ErrorTest, MessageCarriesFileLineAndColumn) {
  EXPECT_THAT(
      [] {
        ThrowInputError({"tasks/mug.yaml", 12, 20}, "x (-1) must be positive");
      },
      ThrowsMessage<InputError>("tasks/mug.yaml:12:20: x (-1) must be positive"));
}

TEST(ErrorTest, UnknownLineGivesFileOnly) {
  EXPECT_THAT([] { ThrowInputError({"part.stl"}, "empty"); },
              ThrowsMessage<InputError>("part.stl: empty"));
}

TEST(ErrorDeathTest, DemandAbortsWithTheCondition) {
  EXPECT_DEATH(GE_DEMAND(1 + 1 == 3), HasSubstr("1 + 1 == 3"));
}

}  // namespace
}  // namespace ge
