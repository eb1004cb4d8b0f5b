#include "plots.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace ge::app {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::UnorderedElementsAre;

// The bar colours (BGR): Okabe-Ito blue, orange and bluish green for S, C and W.
const cv::Vec3b kSColour(178, 114, 0), kCColour(0, 159, 230), kWColour(115, 158, 0);

std::optional<metrics::Spread> SpreadOf(const std::vector<RepeatPoint>& runs,
                                        std::optional<double> RepeatPoint::*metric) {
  std::vector<double> values;
  for (const RepeatPoint& run : runs) {
    if (run.*metric) values.push_back(*(run.*metric));
  }
  if (values.empty()) return std::nullopt;
  return metrics::MeanAndSpread(values);
}

GripperSummary Summarize(const std::string& name, std::vector<RepeatPoint> runs) {
  GripperSummary summary{name, {}, {}, {}, {}, std::move(runs)};
  summary.S = SpreadOf(summary.repeats, &RepeatPoint::S);
  summary.C = SpreadOf(summary.repeats, &RepeatPoint::C);
  summary.W = SpreadOf(summary.repeats, &RepeatPoint::W);
  summary.W20 = SpreadOf(summary.repeats, &RepeatPoint::W20);
  return summary;
}

// Seven grippers with realistic means and a deterministic spread over `seeds` seeds.
TaskSummary SevenGrippers(int seeds = 10) {
  struct Base {
    const char* name;
    double s, c, w, w20;
  };
  const std::vector<Base> bases = {
      {"a_standard", 0.68, 0.58, 0.1075, 0.148},
      {"b_long_fingers", 0.55, 0.47, 0.095, 0.135},
      {"c_wide_jaws", 0.76, 0.66, 0.088, 0.128},
      {"d_soft_pads", 0.41, 0.35, 0.110, 0.160},
      {"e_narrow_tips", 0.20, 0.20, 0.070, 0.120},
      {"f_chamfered_cutout", 0.62, 0.52, 0.100, 0.142},
      {"g_v_groove_inserts_x", 0.33, 0.28, 0.082, 0.125},
  };
  TaskSummary task{"mugs", {}};
  for (std::size_t g = 0; g < bases.size(); ++g) {
    const Base& base = bases[g];
    std::vector<RepeatPoint> runs;
    for (int seed = 1; seed <= seeds; ++seed) {
      const auto jitter = [&](double phase) { return 1 + 0.06 * std::sin(1.3 * seed + g + phase); };
      runs.push_back({static_cast<std::uint64_t>(seed), base.s * jitter(0), base.c * jitter(1),
                      base.w * jitter(2), base.w20 * jitter(3)});
    }
    task.grippers.push_back(Summarize(base.name, std::move(runs)));
  }
  return task;
}

int CountColour(const cv::Mat& img, const cv::Vec3b& bgr) {
  cv::Mat mask;
  cv::inRange(img, bgr, bgr, mask);
  return cv::countNonZero(mask);
}

class PlotsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ge_plots_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes the bar chart and reads it back.
  cv::Mat Bars(const TaskSummary& task, const std::string& name = "bars.png") {
    WriteBarChart(task, dir_ / name);
    return cv::imread((dir_ / name).string(), cv::IMREAD_UNCHANGED);
  }

  std::vector<std::string> Files() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      names.push_back(entry.path().filename().string());
    }
    return names;
  }

  fs::path dir_;
};

TEST_F(PlotsTest, BarChartOfSevenGrippersIsAboutFourteenHundredWideWithAllBarColours) {
  const cv::Mat img = Bars(SevenGrippers());
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.channels(), 3);
  EXPECT_GE(img.cols, 1300);
  EXPECT_LE(img.cols, 1500);
  EXPECT_GE(img.rows, 800);
  EXPECT_LE(img.rows, 1000);
  EXPECT_GT(img.total() - CountColour(img, {255, 255, 255}), img.total() / 20);
  // Seven bars of each metric, each tens of pixels wide and a hundred or more tall.
  EXPECT_GT(CountColour(img, kSColour), 10000);
  EXPECT_GT(CountColour(img, kCColour), 10000);
  EXPECT_GT(CountColour(img, kWColour), 10000);
}

TEST_F(PlotsTest, BarChartOfFewGrippersKeepsTheMinimumWidth) {
  TaskSummary task = SevenGrippers(2);
  task.grippers.resize(2);
  const cv::Mat img = Bars(task);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 900);
}

TEST_F(PlotsTest, RepeatsChartDrawsEveryGrippersRunsInItsOwnColour) {
  const fs::path png = dir_ / "repeats.png";
  WriteRepeatsChart(SevenGrippers(), png);
  const cv::Mat img = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.channels(), 3);
  EXPECT_GE(img.cols, 1200);
  EXPECT_GE(img.rows, 600);
  EXPECT_LE(img.rows, 1000);
  // The panels only, left of the legend: twenty dots per gripper.
  const cv::Mat panels = img(cv::Rect(0, 0, img.cols * 3 / 4, img.rows));
  const std::vector<cv::Vec3b> palette = {kSColour,        kCColour,       kWColour, {0, 94, 213},
                                          {167, 121, 204}, {233, 180, 86}, {0, 0, 0}};
  for (const cv::Vec3b& colour : palette) {
    EXPECT_GT(CountColour(panels, colour), 300) << colour;
  }
}

TEST_F(PlotsTest, UndefinedMetricsAreLeftOutWithoutFailing) {
  TaskSummary task = SevenGrippers();
  task.grippers[3] = Summarize("d_no_targets", {{1, {}, {}, {}, {}}, {2, {}, {}, {}, {}}});
  EXPECT_NO_THROW(WriteBarChart(task, dir_ / "undefined_bars.png"));
  EXPECT_NO_THROW(WriteRepeatsChart(task, dir_ / "undefined_repeats.png"));

  TaskSummary no_successes = SevenGrippers();
  for (GripperSummary& g : no_successes.grippers) {
    for (RepeatPoint& run : g.repeats) run.W = run.W20 = std::nullopt;
    g = Summarize(g.gripper, g.repeats);
  }
  const cv::Mat img = Bars(no_successes, "no_w_bars.png");
  ASSERT_FALSE(img.empty());
  EXPECT_GT(CountColour(img, kSColour), 10000);
  // Only the legend's and the table's swatches are left in W's colour.
  EXPECT_LT(CountColour(img, kWColour), 1000);
  EXPECT_NO_THROW(WriteRepeatsChart(no_successes, dir_ / "no_w_repeats.png"));
  EXPECT_NO_THROW(WriteBarChart({"empty", {}}, dir_ / "empty_bars.png"));
  EXPECT_NO_THROW(WriteRepeatsChart({"empty", {}}, dir_ / "empty_repeats.png"));
}

TEST_F(PlotsTest, OneSeedOnlyStillWrites) {
  const TaskSummary task = SevenGrippers(1);
  EXPECT_GT(CountColour(Bars(task), kCColour), 10000);
  EXPECT_NO_THROW(WriteRepeatsChart(task, dir_ / "repeats.png"));
}

TEST_F(PlotsTest, AllSuccessRatiosZeroDrawNoSBars) {
  TaskSummary task = SevenGrippers();
  for (GripperSummary& g : task.grippers) {
    for (RepeatPoint& run : g.repeats) run.S = 0.0;
    g = Summarize(g.gripper, g.repeats);
  }
  const cv::Mat img = Bars(task);
  ASSERT_FALSE(img.empty());
  EXPECT_LT(CountColour(img, kSColour), 1000);
  EXPECT_GT(CountColour(img, kCColour), 10000);
  EXPECT_NO_THROW(WriteRepeatsChart(task, dir_ / "repeats.png"));
}

TEST_F(PlotsTest, UnwritablePathThrowsNamingItAndLeavesNothing) {
  const fs::path missing = dir_ / "missing";
  for (const auto write : {&WriteBarChart, &WriteRepeatsChart}) {
    const fs::path png = missing / "figure.png";
    try {
      write(SevenGrippers(), png);
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& error) {
      EXPECT_THAT(error.what(), HasSubstr(png.string()));
    }
  }
  EXPECT_FALSE(fs::exists(missing));  // created no directory
  EXPECT_THAT(Files(), IsEmpty());
}

TEST_F(PlotsTest, WritesOnlyTheFiguresNoTemporaries) {
  WriteBarChart(SevenGrippers(), dir_ / "bars.png");
  WriteRepeatsChart(SevenGrippers(), dir_ / "repeats.png");
  WriteBarChart(SevenGrippers(2), dir_ / "bars.png");  // replaces the first
  EXPECT_THAT(Files(), UnorderedElementsAre("bars.png", "repeats.png"));
}

}  // namespace
}  // namespace ge::app
