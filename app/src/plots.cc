#include "plots.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "chart.h"

namespace ge::app {
namespace {

using chart::Align;
using chart::Axis;
using chart::DrawMark;
using chart::Fixed;
using chart::kBody;
using chart::kInk;
using chart::kMuted;
using chart::kPalette;
using chart::kPlusMinus;
using chart::LegendEntry;
using chart::Mark;
using chart::Text;
using chart::YOf;
using SpreadField = std::optional<metrics::Spread> GripperSummary::*;

struct Metric {
  const char* name;
  const char* legend;
  SpreadField field;
  int decimals;
  Mark mark;
  cv::Scalar color;
};

// Rows of the table; the first three are also the bars, W20 is drawn over W.
const std::array<Metric, 4> kMetrics = {{
    {"S", "S success ratio", &GripperSummary::S, 3, Mark::kBar, kPalette[0]},
    {"C", "C coverage", &GripperSummary::C, 3, Mark::kBar, kPalette[1]},
    {"W", "W mean epsilon", &GripperSummary::W, 4, Mark::kBar, kPalette[2]},
    {"W20", "W20 mean epsilon of the best 20 %", &GripperSummary::W20, 4, Mark::kHollowBar,
     kPalette[2]},
}};

std::string Cell(const std::optional<metrics::Spread>& spread, int decimals) {
  if (!spread) return "-";
  std::string text = Fixed(spread->mean, decimals);
  if (spread->n > 1) text += std::string(kPlusMinus) + Fixed(spread->stddev, decimals);
  return text;
}

// Each metric over its best mean; 0 when none is defined or the best is 0 (then no bars).
// W20 is drawn over the W bar, so both share one scale: the larger, normally the best W20.
std::array<double, 4> BestMeans(const TaskSummary& task) {
  std::array<double, 4> scale{};
  for (int m = 0; m < 4; ++m) {
    for (const GripperSummary& g : task.grippers) {
      if (g.*kMetrics[m].field) scale[m] = std::max(scale[m], (g.*kMetrics[m].field)->mean);
    }
  }
  scale[2] = scale[3] = std::max(scale[2], scale[3]);
  return scale;
}

// The relative axis up to the highest error bar, at least 1.1. Error bars of a tiny best
// (S 0.004 +- 0.012) would stretch it to 4: clipped at 1.5.
Axis RelativeAxis(const TaskSummary& task, const std::array<double, 4>& scale) {
  double top = 1.1;
  for (const GripperSummary& g : task.grippers) {
    for (int m = 0; m < 4; ++m) {
      const auto& spread = g.*kMetrics[m].field;
      if (spread && scale[m] > 0) top = std::max(top, (spread->mean + spread->stddev) / scale[m]);
    }
  }
  return chart::MakeAxis(0, std::min(1.5, std::ceil(top * 10 - 1e-6) / 10), 0.2);
}

// One metric's bar of one gripper, `x` its left edge, with its error bar.
void DrawBar(cv::Mat& img, const cv::Rect& plot, const Axis& axis, const GripperSummary& gripper,
             int m, double scale, int x, int bar) {
  const auto& spread = gripper.*kMetrics[m].field;
  if (!spread) {
    Text(img, "n/a", {x + bar / 2, plot.br().y - 6}, 0.4, Align::kCenter, kMuted);
    return;
  }
  if (scale <= 0) {  // every gripper scored 0: say so rather than draw nothing
    Text(img, "0", {x + bar / 2, plot.br().y - 6}, 0.4, Align::kCenter, kMuted);
    return;
  }
  const auto y = [&](double v) { return YOf(plot, axis, std::clamp(v / scale, 0.0, axis.hi)); };
  const cv::Rect box(cv::Point(x, y(spread->mean)), cv::Point(x + bar, plot.br().y));
  if (m == 2 && gripper.W20) {
    DrawMark(img, Mark::kHollowBar, cv::Rect(cv::Point(x, y(gripper.W20->mean)), box.br()),
             kPalette[2]);
    // Inset, so W20's outline stays visible down to the axis.
    DrawMark(img, Mark::kBar, {box.x + 2, box.y, box.width - 4, box.height}, kPalette[2]);
  } else {
    DrawMark(img, Mark::kBar, box, kMetrics[m].color);
  }
  if (spread->n > 1 && spread->stddev > 0) {
    const int cap = std::max(3, bar / 5);
    DrawMark(img, Mark::kErrorBar,
             cv::Rect(cv::Point(x + bar / 2 - cap, y(spread->mean + spread->stddev)),
                      cv::Point(x + bar / 2 + cap, y(spread->mean - spread->stddev))),
             kInk);
  }
}

// The unscaled numbers under the bars, one row per metric; one text scale for every cell, so
// the columns read evenly.
void DrawTable(cv::Mat& img, const cv::Rect& plot, int top, int row, int group,
               const TaskSummary& task) {
  double cell_scale = kBody;
  for (const GripperSummary& g : task.grippers) {
    for (const Metric& metric : kMetrics) {
      cell_scale = std::min(
          cell_scale,
          chart::FitText(Cell(g.*metric.field, metric.decimals), group - 8, kBody, 1).scale);
    }
  }
  for (int m = 0; m < 4; ++m) {
    const int y = top + m * row;
    if (m % 2 == 0) {
      cv::rectangle(img, cv::Rect(30, y, plot.br().x - 30, row), chart::kBand, cv::FILLED);
    }
    DrawMark(img, kMetrics[m].mark, {34, y + 6, 14, 14}, kMetrics[m].color);
    Text(img, kMetrics[m].name, {54, y + 18}, kBody);
    for (int g = 0; g < static_cast<int>(task.grippers.size()); ++g) {
      Text(img, Cell(task.grippers[g].*kMetrics[m].field, kMetrics[m].decimals),
           {plot.x + g * group + group / 2, y + 18}, cell_scale, Align::kCenter);
    }
  }
}

// The repeats chart's two projections of (S, C, W): which run value and which mean is y.
struct Projection {
  std::optional<double> RepeatPoint::*point;
  SpreadField mean;
  const char* label;
};

// One projection: the runs as dots and the means as crosses, S along x.
void DrawProjection(cv::Mat& img, const cv::Rect& plot, const TaskSummary& task,
                    const Projection& proj) {
  // Runs and means as (gripper, S, y): only where both are defined.
  struct Point {
    std::size_t gripper;
    cv::Point2d value;
    bool mean;
  };
  std::vector<Point> points;
  for (std::size_t g = 0; g < task.grippers.size(); ++g) {
    const GripperSummary& gripper = task.grippers[g];
    for (const RepeatPoint& run : gripper.repeats) {
      if (run.S && run.*proj.point) points.push_back({g, {*run.S, *(run.*proj.point)}, false});
    }
    if (gripper.S && gripper.*proj.mean) {
      points.push_back({g, {gripper.S->mean, (gripper.*proj.mean)->mean}, true});
    }
  }
  cv::Point2d lo(0, 0), hi(1, 1);
  if (!points.empty()) lo = hi = points.front().value;
  for (const Point& point : points) {
    lo = {std::min(lo.x, point.value.x), std::min(lo.y, point.value.y)};
    hi = {std::max(hi.x, point.value.x), std::max(hi.y, point.value.y)};
  }
  const Axis x_axis = chart::FitAxis(lo.x, hi.x), y_axis = chart::FitAxis(lo.y, hi.y);
  chart::DrawYAxis(img, plot, y_axis, proj.label);
  chart::DrawXAxis(img, plot, x_axis, "S (success ratio)");
  if (points.empty()) {
    Text(img, "no defined values", (plot.tl() + plot.br()) / 2, kBody, Align::kCenter, kMuted);
  }
  // Means last, so no run hides them.
  std::stable_partition(points.begin(), points.end(), [](const Point& p) { return !p.mean; });
  for (const Point& point : points) {
    const cv::Point at(chart::XOf(plot, x_axis, point.value.x), YOf(plot, y_axis, point.value.y));
    const int half = point.mean ? 9 : 5;
    DrawMark(img, point.mean ? Mark::kCross : Mark::kDot,
             cv::Rect(at - cv::Point(half, half), cv::Size(2 * half + 1, 2 * half + 1)),
             kPalette[point.gripper % kPalette.size()]);
  }
}

}  // namespace

void WriteBarChart(const TaskSummary& task, const std::filesystem::path& png) {
  const int count = std::max(1, static_cast<int>(task.grippers.size()));
  constexpr int kLeft = 100, kRight = 30, kTableRow = 26;
  const int width = std::max(900, kLeft + kRight + 180 * count);
  const int group = (width - kLeft - kRight) / count;

  int seeds = 0;
  for (const GripperSummary& g : task.grippers) {
    seeds = std::max({seeds, static_cast<int>(g.repeats.size()), g.S ? g.S->n : 0});
  }
  const std::array<double, 4> scale = BestMeans(task);
  const Axis axis = RelativeAxis(task, scale);

  std::vector<LegendEntry> entries;
  entries.reserve(kMetrics.size() + 1);
  for (const Metric& metric : kMetrics) {
    entries.push_back({metric.mark, metric.color, metric.legend});
  }
  entries.push_back(
      {Mark::kErrorBar, kInk, std::string(kPlusMinus) + "1 std. dev. over " + task.repeat + "s"});
  const cv::Size legend = chart::Legend(nullptr, {}, width - kLeft - kRight, entries);
  const cv::Rect plot(kLeft, 96 + legend.height, width - kLeft - kRight, 540);
  const int table_top = plot.br().y + 66;
  cv::Mat img(table_top + 4 * kTableRow + 20, width, CV_8UC3, chart::kWhite);

  chart::DrawTitle(img, task.task + ": grippers compared (mean over " + std::to_string(seeds) +
                            " " + task.repeat + (seeds == 1 ? ")" : "s)"));
  Text(img,
       "Each bar relative to the best gripper on this task; W and W20 share one scale, "
       "the best W20.",
       {30, 64}, kBody, Align::kLeft, kMuted);
  chart::Legend(&img, {plot.br().x - legend.width, 80}, plot.width, entries);
  chart::DrawYAxis(img, plot, axis, "relative to best gripper");
  cv::line(img, {plot.x, YOf(plot, axis, 1)}, {plot.br().x, YOf(plot, axis, 1)}, kMuted);

  const int bar = std::min(60, group * 2 / 9);
  for (int g = 0; g < static_cast<int>(task.grippers.size()); ++g) {
    const int center = plot.x + g * group + group / 2;
    for (int m = 0; m < 3; ++m) {
      DrawBar(img, plot, axis, task.grippers[g], m, scale[m],
              center + (m - 1) * (bar + 6) - bar / 2, bar);
    }
    const chart::Fitted name = chart::FitText(task.grippers[g].gripper, group - 10, kBody, 2);
    for (std::size_t i = 0; i < name.lines.size(); ++i) {
      Text(img, name.lines[i], {center, plot.br().y + 22 + 18 * static_cast<int>(i)}, name.scale,
           Align::kCenter);
    }
  }
  cv::line(img, {plot.x, plot.br().y}, plot.br(), kInk);
  DrawTable(img, plot, table_top, kTableRow, group, task);
  chart::SavePng(img, png);
}

void WriteRepeatsChart(const TaskSummary& task, const std::filesystem::path& png) {
  std::vector<LegendEntry> entries;
  for (std::size_t g = 0; g < task.grippers.size(); ++g) {
    entries.push_back({Mark::kDot, kPalette[g % kPalette.size()], task.grippers[g].gripper});
  }
  entries.push_back({Mark::kDot, kMuted, "one seed"});
  entries.push_back({Mark::kCross, kMuted, "mean over seeds"});
  const cv::Size legend = chart::Legend(nullptr, {}, 1, entries);  // one entry per row

  constexpr int kWidth = 1400, kTop = 70;
  const int height = std::max(700, kTop + legend.height + 40);
  const int panel = (kWidth - legend.width - 50) / 2;
  cv::Mat img(height, kWidth, CV_8UC3, chart::kWhite);
  chart::DrawTitle(img, task.task + ": repeated runs");
  chart::Legend(&img, {kWidth - legend.width - 30, kTop}, 1, entries);

  const std::array<Projection, 2> projections = {{
      {&RepeatPoint::C, &GripperSummary::C, "C (coverage)"},
      {&RepeatPoint::W, &GripperSummary::W, "W (mean epsilon)"},
  }};
  for (std::size_t p = 0; p < projections.size(); ++p) {
    const cv::Rect plot(static_cast<int>(p) * panel + 110, kTop + 10, panel - 140, 540);
    DrawProjection(img, plot, task, projections[p]);
  }
  chart::SavePng(img, png);
}

}  // namespace ge::app
