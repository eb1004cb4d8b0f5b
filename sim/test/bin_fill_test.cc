#include "ge/sim/bin_fill.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "ge/core/error.h"
#include "ge/core/task_spec.h"

namespace ge::sim {
namespace {

TaskSpec BinTask(const std::string& name) {
  return LoadTaskFile(std::string(GE_SOURCE_DIR) + "/data/tasks/" + name + ".yaml");
}

bool SamePoses(const BinFill& a, const BinFill& b) {
  if (a.X_WO.size() != b.X_WO.size()) return false;
  for (std::size_t i = 0; i < a.X_WO.size(); ++i) {
    // Equal values, element by element: no rounding anywhere.
    if (!(a.X_WO[i].matrix().array() == b.X_WO[i].matrix().array()).all()) return false;
  }
  return true;
}

class BinFillTest : public ::testing::Test {
 protected:
  // Six of the task's twelve caps, for time. The cache keeps the caps' decomposition and the
  // first fill between the tests' processes (each test is one), so that each fill is
  // computed once, as the test of the cache needs.
  static void SetUpTestSuite() {
    rotorcap_ = new TaskSpec(BinTask("bin_rotorcap"));
    rotorcap_->bin->fill.count = kParts;
    first_ = new BinFill(FillBin(*rotorcap_, 1, Cache()));
  }
  static std::string Cache() { return ::testing::TempDir() + "/bin_fill_cache"; }
  static void RemoveCachedFills() {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(Cache(), ec)) {
      if (entry.path().filename().string().rfind("bin-", 0) == 0) std::filesystem::remove(entry);
    }
  }
  static constexpr std::size_t kParts = 6;
  static void TearDownTestSuite() {
    delete rotorcap_;
    delete first_;
  }
  static TaskSpec* rotorcap_;
  static BinFill* first_;
};
TaskSpec* BinFillTest::rotorcap_ = nullptr;
BinFill* BinFillTest::first_ = nullptr;

TEST_F(BinFillTest, EveryPartSettlesInsideTheBinWithoutSinkingIntoAnother) {
  ASSERT_EQ(first_->X_WO.size(), kParts);
  const Eigen::Vector3d com = rotorcap_->object.mass_properties.com;
  for (const Eigen::Isometry3d& X_WO : first_->X_WO) {
    EXPECT_TRUE(rotorcap_->bin->Inside(X_WO * com)) << (X_WO * com).transpose();
  }
  EXPECT_LE(first_->deepest_penetration, 0.002);
  // Each drop came to rest (FillBin throws otherwise) well within its time.
  EXPECT_LT(first_->simulated_time, kParts * rotorcap_->bin->fill.settle_time);
}

TEST_F(BinFillTest, TheSameSeedGivesTheSamePileBitForBitInAnyThreadAndFromTheCache) {
  // Computed again, in another thread, with the decomposition from the cache only; then
  // read back from the cache that this fill wrote.
  RemoveCachedFills();
  BinFill other_thread;
  std::thread t([&] { other_thread = FillBin(*rotorcap_, 1, Cache()); });
  t.join();
  EXPECT_FALSE(other_thread.from_cache);
  EXPECT_TRUE(SamePoses(*first_, other_thread));
  const BinFill cached = FillBin(*rotorcap_, 1, Cache());
  EXPECT_TRUE(cached.from_cache);
  EXPECT_TRUE(SamePoses(*first_, cached));
  EXPECT_EQ(cached.deepest_penetration, first_->deepest_penetration);
}

TEST_F(BinFillTest, AnotherSeedGivesAnotherPile) {
  const BinFill second = FillBin(*rotorcap_, 2, Cache());
  ASSERT_EQ(second.X_WO.size(), first_->X_WO.size());
  for (std::size_t i = 0; i < second.X_WO.size(); ++i) {
    EXPECT_GT((second.X_WO[i].translation() - first_->X_WO[i].translation()).norm(), 1e-3);
  }
}

TEST(BinFillLimitTest, APileThatCannotSettleInItsTimeIsTheUsersError) {
  TaskSpec task = BinTask("bin_dolt");
  task.bin->fill.count = 2;
  task.bin->fill.settle_time = 0.05;  // less than the fall takes
  try {
    FillBin(task, 1, "");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bin_dolt.yaml:9:3: bin:"), std::string::npos) << e.what();
    EXPECT_NE(
        std::string(e.what()).find("did not come to rest within bin.fill.settle_time (0.05 s) "
                                   "of dropping part 1 of 2"),
        std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ge::sim
