#include "plots.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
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
  GripperSummary summary{name, {}, {}, {}, {}, {}, std::move(runs)};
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
      runs.push_back({static_cast<std::uint64_t>(seed),
                      base.s * jitter(0),
                      base.c * jitter(1),
                      base.w * jitter(2),
                      base.w20 * jitter(3),
                      {},
                      {},
                      {}});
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

// A legend swatch and a table swatch of each bar metric, 14 x 14 px each, filled.
constexpr int kSwatchPixels = 2 * 14 * 14;

// The bar chart's plot area: 100 px from the left, 540 px tall, its bottom 190 px above
// the image's (the names, 66 px, then four 26 px table rows and a 20 px margin).
cv::Rect GroupStrip(const cv::Mat& img, int gripper, int grippers) {
  const int group = (img.cols - 130) / grippers;
  return {100 + gripper * group, img.rows - 190 - 540, group, 540};
}

// The repeats chart is 1400 x 700 while its legend (a 24 px row per gripper and two more,
// from y = 70, with 40 px below) fits: up to 22 grippers. Its panels lie left of the legend.
constexpr int kRepeatsWidth = 1400, kRepeatsHeight = 700;
cv::Mat Panels(const cv::Mat& img) { return img(cv::Rect(0, 0, img.cols * 3 / 4, img.rows)); }

const std::vector<cv::Vec3b> kGripperColours = {
    kSColour, kCColour, kWColour, {0, 94, 213}, {167, 121, 204}, {233, 180, 86}, {0, 0, 0}};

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

  // Writes the repeats chart and reads it back.
  cv::Mat Repeats(const TaskSummary& task, const std::string& name = "repeats.png") {
    WriteRepeatsChart(task, dir_ / name);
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
  const cv::Mat img = Repeats(SevenGrippers());
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.channels(), 3);
  EXPECT_EQ(img.size(), cv::Size(kRepeatsWidth, kRepeatsHeight));
  // The panels only, left of the legend: twenty dots per gripper.
  for (const cv::Vec3b& colour : kGripperColours) {
    EXPECT_GT(CountColour(Panels(img), colour), 300) << colour;
  }
}

TEST_F(PlotsTest, AGripperWithoutDefinedMetricsHasNoBarsAndNoDots) {
  const TaskSummary full = SevenGrippers();
  TaskSummary task = full;
  task.grippers[3] =
      Summarize("d_no_targets", {{1, {}, {}, {}, {}, {}, {}, {}}, {2, {}, {}, {}, {}, {}, {}, {}}});
  const cv::Mat bars = Bars(task, "undefined_bars.png");
  ASSERT_FALSE(bars.empty());
  // The layout depends on the number of grippers only.
  EXPECT_EQ(bars.size(), Bars(full).size());
  for (int g = 0; g < 7; ++g) {
    const cv::Mat strip = bars(GroupStrip(bars, g, 7));
    for (const cv::Vec3b& colour : {kSColour, kCColour, kWColour}) {
      if (g == 3) {
        EXPECT_EQ(CountColour(strip, colour), 0) << colour;  // "n/a" in muted grey instead
      } else {
        // 40 px wide, and over 100 px tall: the lowest, e's S, is a quarter of the best.
        EXPECT_GT(CountColour(strip, colour), 40 * 100) << g << " " << colour;
      }
    }
  }
  // d's runs have no S: none is drawn in its colour; the others' are.
  const cv::Mat repeats = Repeats(task, "undefined_repeats.png");
  ASSERT_EQ(repeats.size(), cv::Size(kRepeatsWidth, kRepeatsHeight));
  for (std::size_t g = 0; g < kGripperColours.size(); ++g) {
    if (g == 3) {
      EXPECT_EQ(CountColour(Panels(repeats), kGripperColours[g]), 0);
    } else {
      EXPECT_GT(CountColour(Panels(repeats), kGripperColours[g]), 300) << g;
    }
  }
}

TEST_F(PlotsTest, WithoutAnySuccessOnlyTheWSwatchesAndTheCPanelAreLeft) {
  TaskSummary no_successes = SevenGrippers();
  for (GripperSummary& g : no_successes.grippers) {
    for (RepeatPoint& run : g.repeats) run.W = run.W20 = std::nullopt;
    g = Summarize(g.gripper, g.repeats);
  }
  const cv::Mat img = Bars(no_successes, "no_w_bars.png");
  ASSERT_FALSE(img.empty());
  EXPECT_GT(CountColour(img, kSColour), 10000);
  EXPECT_EQ(CountColour(img, kWColour), kSwatchPixels);

  // The C panel (left) plots S and C only, which did not change: it is drawn pixel for
  // pixel as with W; everything that differs lies right of it, and there no run is drawn.
  const cv::Mat with_w = Repeats(SevenGrippers());
  const cv::Mat without = Repeats(no_successes, "no_w_repeats.png");
  ASSERT_EQ(without.size(), cv::Size(kRepeatsWidth, kRepeatsHeight));
  cv::Mat diff;
  cv::absdiff(with_w, without, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  std::vector<cv::Point> changed;
  cv::findNonZero(diff, changed);
  ASSERT_FALSE(changed.empty());
  int first_changed = without.cols;
  for (const cv::Point& p : changed) first_changed = std::min(first_changed, p.x);
  EXPECT_GT(first_changed, kRepeatsWidth / 4);
  const cv::Mat left = without(cv::Rect(0, 0, first_changed, without.rows));
  const cv::Mat right = Panels(without).colRange(first_changed, Panels(without).cols);
  for (const cv::Vec3b& colour : kGripperColours) {
    EXPECT_GT(CountColour(left, colour), 100) << colour;
    EXPECT_EQ(CountColour(right, colour), 0) << colour;
  }
}

TEST_F(PlotsTest, NoGrippersDrawOnlyTheSwatchesAndTheEmptyPanels) {
  const cv::Mat bars = Bars({"empty", {}}, "empty_bars.png");
  ASSERT_FALSE(bars.empty());
  EXPECT_EQ(bars.cols, 900);  // the minimum width
  for (const cv::Vec3b& colour : {kSColour, kCColour, kWColour}) {
    EXPECT_EQ(CountColour(bars, colour), kSwatchPixels) << colour;
  }
  // No gripper: the legend names none, the panels say "no defined values" in grey.
  const cv::Mat repeats = Repeats({"empty", {}}, "empty_repeats.png");
  ASSERT_EQ(repeats.size(), cv::Size(kRepeatsWidth, kRepeatsHeight));
  for (const cv::Vec3b& colour : kGripperColours) {
    EXPECT_EQ(CountColour(repeats, colour), 0) << colour;
  }
  EXPECT_GT(CountColour(repeats, {110, 110, 110}), 100);  // the muted message
}

TEST_F(PlotsTest, OneSeedOnlyStillWrites) {
  const TaskSummary task = SevenGrippers(1);
  EXPECT_GT(CountColour(Bars(task), kCColour), 10000);
  // One run per gripper, under its mean's cross: every gripper's colour is still drawn.
  const cv::Mat repeats = Repeats(task);
  ASSERT_EQ(repeats.size(), cv::Size(kRepeatsWidth, kRepeatsHeight));
  for (const cv::Vec3b& colour : kGripperColours) {
    EXPECT_GT(CountColour(Panels(repeats), colour), 50) << colour;
  }
}

TEST_F(PlotsTest, AllSuccessRatiosZeroDrawNoSBars) {
  TaskSummary task = SevenGrippers();
  for (GripperSummary& g : task.grippers) {
    for (RepeatPoint& run : g.repeats) run.S = 0.0;
    g = Summarize(g.gripper, g.repeats);
  }
  const cv::Mat img = Bars(task);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(CountColour(img, kSColour), kSwatchPixels);
  EXPECT_GT(CountColour(img, kCColour), 10000);
  // Every run and mean has S = 0: in each panel all marks stand on the one column of S = 0,
  // so the coloured columns form two runs, each no wider than a mean's cross (19 px, plus
  // 2 px of its strokes' caps on each side).
  const cv::Mat repeats = Repeats(task);
  ASSERT_EQ(repeats.size(), cv::Size(kRepeatsWidth, kRepeatsHeight));
  cv::Mat coloured = cv::Mat::zeros(repeats.rows, repeats.cols * 3 / 4, CV_8U);
  for (const cv::Vec3b& colour : kGripperColours) {
    cv::Mat mask;
    cv::inRange(Panels(repeats), colour, colour, mask);
    coloured |= mask;
  }
  std::vector<int> widths;  // of the runs of columns holding a coloured pixel
  for (int x = 0, run = 0; x <= coloured.cols; ++x) {
    if (x < coloured.cols && cv::countNonZero(coloured.col(x)) > 0) {
      ++run;
    } else if (run > 0) {
      widths.push_back(run);
      run = 0;
    }
  }
  ASSERT_EQ(widths.size(), 2u);
  for (const int w : widths) EXPECT_LE(w, 19 + 4);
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
