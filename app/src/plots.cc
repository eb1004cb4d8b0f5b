#include "plots.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "output.h"

namespace ge::app {
namespace {

using SpreadField = std::optional<metrics::Spread> GripperSummary::*;

const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kInk(30, 30, 30);
const cv::Scalar kMuted(110, 110, 110);
const cv::Scalar kGrid(225, 225, 225);
const cv::Scalar kBand(246, 246, 246);
// Okabe-Ito (BGR): told apart with the common colour-vision deficiencies. Yellow, the
// weakest on white, comes last.
const std::array<cv::Scalar, 8> kPalette = {{
    {178, 114, 0},    // blue
    {0, 159, 230},    // orange
    {115, 158, 0},    // bluish green
    {0, 94, 213},     // vermillion
    {167, 121, 204},  // reddish purple
    {233, 180, 86},   // sky blue
    {0, 0, 0},        // black
    {66, 228, 240},   // yellow
}};
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kBody = 0.5;
constexpr double kSmall = 0.45;
const std::string kPlusMinus = "\xC2\xB1";

cv::Scalar Blend(const cv::Scalar& a, const cv::Scalar& b, double t) { return a * (1 - t) + b * t; }

std::string Fixed(double value, int decimals) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

// Draws `text` (when `img` is set) from the left end of its baseline; returns its width.
// The Hershey fonts are ASCII only, so "±" is drawn as a '+' over a bar.
int TextRun(cv::Mat* img, const std::string& text, cv::Point at, double scale,
            const cv::Scalar& color, int font) {
  int x = at.x;
  int baseline = 0;
  for (std::size_t begin = 0;;) {
    const std::size_t pm = text.find(kPlusMinus, begin);
    const std::string part = text.substr(begin, pm == std::string::npos ? pm : pm - begin);
    if (img) cv::putText(*img, part, {x, at.y}, font, scale, color, 1, cv::LINE_AA);
    x += cv::getTextSize(part, font, scale, 1, &baseline).width;
    if (pm == std::string::npos) break;
    const cv::Size plus = cv::getTextSize("+", font, scale, 1, &baseline);
    if (img) {
      cv::putText(*img, "+", {x, at.y - plus.height / 5}, font, scale, color, 1, cv::LINE_AA);
      cv::line(*img, {x + plus.width / 5, at.y}, {x + plus.width * 4 / 5, at.y}, color, 1,
               cv::LINE_AA);
    }
    x += plus.width;
    begin = pm + kPlusMinus.size();
  }
  return x - at.x;
}

int TextWidth(const std::string& text, double scale, int font = kFont) {
  return TextRun(nullptr, text, {}, scale, kInk, font);
}

enum class Align { kLeft, kCenter, kRight };

void Text(cv::Mat& img, const std::string& text, cv::Point at, double scale,
          Align align = Align::kLeft, const cv::Scalar& color = kInk, int font = kFont) {
  const int width = TextWidth(text, scale, font);
  if (align == Align::kCenter) at.x -= width / 2;
  if (align == Align::kRight) at.x -= width;
  TextRun(&img, text, at, scale, color, font);
}

// putText cannot rotate: a y axis label is drawn on a strip that is then turned.
void VerticalText(cv::Mat& img, const std::string& text, cv::Point center, double scale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  cv::Mat strip(size.height + baseline + 4, size.width + 4, CV_8UC3, kWhite);
  Text(strip, text, {2, size.height + 2}, scale);
  cv::rotate(strip, strip, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect where(center - cv::Point(strip.cols, strip.rows) / 2, strip.size());
  const cv::Rect inside = where & cv::Rect(0, 0, img.cols, img.rows);
  strip(inside - where.tl()).copyTo(img(inside));
}

// `text` in lines at most `width` wide, broken after '_' and shrunk below `scale` only while
// it does not fit in `max_lines`: gripper names are long and must not run into each other.
struct Fitted {
  std::vector<std::string> lines;
  double scale;
};

Fitted FitText(const std::string& text, int width, double scale, std::size_t max_lines) {
  for (;; scale -= 0.025) {
    Fitted fit{{""}, scale};
    for (std::size_t i = 0; i < text.size();) {
      const std::size_t end = std::min(text.find('_', i), text.size() - 1) + 1;
      const std::string word = text.substr(i, end - i);
      if (!fit.lines.back().empty() && TextWidth(fit.lines.back() + word, scale) > width) {
        fit.lines.emplace_back();
      }
      fit.lines.back() += word;
      i = end;
    }
    const bool fits = fit.lines.size() <= max_lines &&
                      std::all_of(fit.lines.begin(), fit.lines.end(), [&](const auto& line) {
                        return TextWidth(line, scale) <= width;
                      });
    if (fits || scale <= 0.3) return fit;
  }
}

// A value range with ticks every `step` (1, 2 or 5 times a power of ten).
struct Axis {
  double lo{0}, hi{1}, step{0.2};
  int decimals{1};
};

Axis MakeAxis(double lo, double hi, double step) {
  return {lo, hi, step, std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)))};
}

// The data range padded a little, with about five ticks. One point or equal values are
// widened first, so nothing divides by zero.
Axis FitAxis(double lo, double hi) {
  if (hi - lo < 1e-9) {
    const double half = std::max(0.05 * std::abs(lo), 0.01);
    lo -= half;
    hi += half;
  }
  const double pad = 0.08 * (hi - lo);
  const double raw = (hi - lo + 2 * pad) / 5;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  return MakeAxis(lo - pad, hi + pad, magnitude * (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10));
}

std::vector<double> Ticks(const Axis& axis) {
  std::vector<double> ticks;
  for (auto k = static_cast<long>(std::ceil(axis.lo / axis.step - 1e-9));
       k * axis.step <= axis.hi + 1e-9; ++k) {
    ticks.push_back(k * axis.step);
  }
  return ticks;
}

int XOf(const cv::Rect& plot, const Axis& axis, double v) {
  return plot.x + cvRound((v - axis.lo) / (axis.hi - axis.lo) * plot.width);
}
int YOf(const cv::Rect& plot, const Axis& axis, double v) {
  return plot.br().y - cvRound((v - axis.lo) / (axis.hi - axis.lo) * plot.height);
}

void DrawYAxis(cv::Mat& img, const cv::Rect& plot, const Axis& axis, const std::string& label) {
  int widest = 0;
  for (double v : Ticks(axis)) {
    const int y = YOf(plot, axis, v);
    const std::string number = Fixed(v, axis.decimals);
    cv::line(img, {plot.x, y}, {plot.br().x, y}, kGrid);
    cv::line(img, {plot.x - 5, y}, {plot.x, y}, kInk);
    Text(img, number, {plot.x - 9, y + 5}, kSmall, Align::kRight);
    widest = std::max(widest, TextWidth(number, kSmall));
  }
  cv::line(img, plot.tl(), {plot.x, plot.br().y}, kInk);
  VerticalText(img, label, {plot.x - widest - 26, plot.y + plot.height / 2}, kBody);
}

void DrawXAxis(cv::Mat& img, const cv::Rect& plot, const Axis& axis, const std::string& label) {
  for (double v : Ticks(axis)) {
    const int x = XOf(plot, axis, v);
    cv::line(img, {x, plot.y}, {x, plot.br().y}, kGrid);
    cv::line(img, {x, plot.br().y}, {x, plot.br().y + 5}, kInk);
    Text(img, Fixed(v, axis.decimals), {x, plot.br().y + 22}, kSmall, Align::kCenter);
  }
  cv::line(img, {plot.x, plot.br().y}, plot.br(), kInk);
  Text(img, label, {plot.x + plot.width / 2, plot.br().y + 48}, kBody, Align::kCenter);
}

// Marks fill `box`; the data and the legend swatches share them.
enum class Mark { kBar, kHollowBar, kErrorBar, kDot, kCross };

void DrawMark(cv::Mat& img, Mark mark, const cv::Rect& box, const cv::Scalar& color) {
  const cv::Point c = (box.tl() + box.br()) / 2;
  switch (mark) {
    case Mark::kBar:
      cv::rectangle(img, box, color, cv::FILLED);
      break;
    case Mark::kHollowBar:
      cv::rectangle(img, box, Blend(color, kWhite, 0.7), cv::FILLED);
      cv::rectangle(img, box, Blend(color, {0, 0, 0}, 0.45), 2);
      break;
    case Mark::kErrorBar:
      cv::line(img, {c.x, box.y}, {c.x, box.br().y}, color, 1, cv::LINE_AA);
      cv::line(img, box.tl(), {box.br().x, box.y}, color, 1, cv::LINE_AA);
      cv::line(img, {box.x, box.br().y}, box.br(), color, 1, cv::LINE_AA);
      break;
    case Mark::kDot:
      cv::circle(img, c, box.width / 2 - 1, color, cv::FILLED, cv::LINE_AA);
      cv::circle(img, c, box.width / 2 - 1, Blend(color, {0, 0, 0}, 0.45), 1, cv::LINE_AA);
      break;
    case Mark::kCross:  // dark underlay so the cross stands out on dots of its own colour
      for (const cv::Scalar& ink : {kInk, color}) {
        const int thickness = ink == kInk ? 5 : 3;
        cv::line(img, {box.x, c.y}, {box.br().x, c.y}, ink, thickness, cv::LINE_AA);
        cv::line(img, {c.x, box.y}, {c.x, box.br().y}, ink, thickness, cv::LINE_AA);
      }
      break;
  }
}

struct LegendEntry {
  Mark mark;
  cv::Scalar color;
  std::string label;
};

// Lays the entries out in rows at most `width` wide from `origin`, drawing them when `img` is
// set; returns the size taken (so a caller can measure first, then place).
cv::Size Legend(cv::Mat* img, cv::Point origin, int width,
                const std::vector<LegendEntry>& entries) {
  constexpr int kSwatch = 14, kRow = 24, kGap = 26;
  int x = 0, y = 0, widest = 0;
  for (const LegendEntry& entry : entries) {
    const int w = kSwatch + 8 + TextWidth(entry.label, kBody);
    if (x > 0 && x + w > width) {
      x = 0;
      y += kRow;
    }
    if (img) {
      const cv::Point at = origin + cv::Point(x, y);
      DrawMark(*img, entry.mark, {at.x, at.y + (kRow - kSwatch) / 2, kSwatch, kSwatch},
               entry.color);
      Text(*img, entry.label, {at.x + kSwatch + 8, at.y + kRow / 2 + 5}, kBody);
    }
    widest = std::max(widest, x + w);
    x += w + kGap;
  }
  return {widest, y + kRow};
}

void DrawTitle(cv::Mat& img, const std::string& title) {
  Text(img, title, {30, 38}, 0.8, Align::kLeft, kInk, cv::FONT_HERSHEY_DUPLEX);
}

void Save(const cv::Mat& img, const std::filesystem::path& png) {
  std::vector<uchar> buffer;
  if (!cv::imencode(".png", img, buffer)) throw std::runtime_error("cannot encode " + png.string());
  WriteFileAtomically(png, std::string(buffer.begin(), buffer.end()));
}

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
  if (spread->n > 1) text += kPlusMinus + Fixed(spread->stddev, decimals);
  return text;
}

}  // namespace

void WriteBarChart(const TaskSummary& task, const std::filesystem::path& png) {
  const int count = std::max<int>(1, task.grippers.size());
  constexpr int kLeft = 100, kRight = 30, kTableRow = 26;
  const int width = std::max(900, kLeft + kRight + 180 * count);
  const int group = (width - kLeft - kRight) / count;

  int seeds = 0;
  for (const GripperSummary& g : task.grippers) {
    seeds = std::max({seeds, static_cast<int>(g.repeats.size()), g.S ? g.S->n : 0});
  }
  // Each metric over its best mean; 0 when none is defined or the best is 0 (then no bars).
  std::array<double, 4> scale{};
  for (int m = 0; m < 4; ++m) {
    for (const GripperSummary& g : task.grippers) {
      if (g.*kMetrics[m].field) scale[m] = std::max(scale[m], (g.*kMetrics[m].field)->mean);
    }
  }
  // W20 is drawn over the W bar, so both share one scale: the larger, normally the best W20.
  scale[2] = scale[3] = std::max(scale[2], scale[3]);
  double top = 1.1;
  for (const GripperSummary& g : task.grippers) {
    for (int m = 0; m < 4; ++m) {
      const auto& spread = g.*kMetrics[m].field;
      if (spread && scale[m] > 0) top = std::max(top, (spread->mean + spread->stddev) / scale[m]);
    }
  }
  // Error bars of a tiny best (S 0.004 +- 0.012) would stretch the axis to 4: clip at 1.5.
  const Axis axis = MakeAxis(0, std::min(1.5, std::ceil(top * 10 - 1e-6) / 10), 0.2);

  std::vector<LegendEntry> entries;
  for (const Metric& metric : kMetrics) {
    entries.push_back({metric.mark, metric.color, metric.legend});
  }
  entries.push_back({Mark::kErrorBar, kInk, kPlusMinus + "1 std. dev. over seeds"});
  const cv::Size legend = Legend(nullptr, {}, width - kLeft - kRight, entries);
  const cv::Rect plot(kLeft, 96 + legend.height, width - kLeft - kRight, 540);
  const int table_top = plot.br().y + 66;
  cv::Mat img(table_top + 4 * kTableRow + 20, width, CV_8UC3, kWhite);

  DrawTitle(img, task.task + ": grippers compared (mean over " + std::to_string(seeds) +
                     (seeds == 1 ? " seed)" : " seeds)"));
  Text(img,
       "Each bar relative to the best gripper on this task; W and W20 share one scale, "
       "the best W20.",
       {30, 64}, kBody, Align::kLeft, kMuted);
  Legend(&img, {plot.br().x - legend.width, 80}, plot.width, entries);
  DrawYAxis(img, plot, axis, "relative to best gripper");
  cv::line(img, {plot.x, YOf(plot, axis, 1)}, {plot.br().x, YOf(plot, axis, 1)}, kMuted);

  const int bar = std::min(60, group * 2 / 9);
  for (int g = 0; g < static_cast<int>(task.grippers.size()); ++g) {
    const GripperSummary& gripper = task.grippers[g];
    const int center = plot.x + g * group + group / 2;
    for (int m = 0; m < 3; ++m) {
      const int x = center + (m - 1) * (bar + 6) - bar / 2;
      const auto& spread = gripper.*kMetrics[m].field;
      if (!spread) {
        Text(img, "n/a", {x + bar / 2, plot.br().y - 6}, 0.4, Align::kCenter, kMuted);
        continue;
      }
      if (scale[m] <= 0) {  // every gripper scored 0: say so rather than draw nothing
        Text(img, "0", {x + bar / 2, plot.br().y - 6}, 0.4, Align::kCenter, kMuted);
        continue;
      }
      const auto y = [&](double v) {
        return YOf(plot, axis, std::clamp(v / scale[m], 0.0, axis.hi));
      };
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
    const Fitted name = FitText(gripper.gripper, group - 10, kBody, 2);
    for (std::size_t i = 0; i < name.lines.size(); ++i) {
      Text(img, name.lines[i], {center, plot.br().y + 22 + 18 * static_cast<int>(i)}, name.scale,
           Align::kCenter);
    }
  }
  cv::line(img, {plot.x, plot.br().y}, plot.br(), kInk);

  // The table: one scale for every cell, so the columns read evenly.
  double cell_scale = kBody;
  for (const GripperSummary& g : task.grippers) {
    for (const Metric& metric : kMetrics) {
      cell_scale = std::min(
          cell_scale, FitText(Cell(g.*metric.field, metric.decimals), group - 8, kBody, 1).scale);
    }
  }
  for (int m = 0; m < 4; ++m) {
    const int y = table_top + m * kTableRow;
    if (m % 2 == 0) {
      cv::rectangle(img, cv::Rect(30, y, plot.br().x - 30, kTableRow), kBand, cv::FILLED);
    }
    DrawMark(img, kMetrics[m].mark, {34, y + 6, 14, 14}, kMetrics[m].color);
    Text(img, kMetrics[m].name, {54, y + 18}, kBody);
    for (int g = 0; g < static_cast<int>(task.grippers.size()); ++g) {
      Text(img, Cell(task.grippers[g].*kMetrics[m].field, kMetrics[m].decimals),
           {plot.x + g * group + group / 2, y + 18}, cell_scale, Align::kCenter);
    }
  }
  Save(img, png);
}

void WriteRepeatsChart(const TaskSummary& task, const std::filesystem::path& png) {
  const auto color = [](std::size_t g) { return kPalette[g % kPalette.size()]; };
  std::vector<LegendEntry> entries;
  for (std::size_t g = 0; g < task.grippers.size(); ++g) {
    entries.push_back({Mark::kDot, color(g), task.grippers[g].gripper});
  }
  entries.push_back({Mark::kDot, kMuted, "one seed"});
  entries.push_back({Mark::kCross, kMuted, "mean over seeds"});
  const cv::Size legend = Legend(nullptr, {}, 1, entries);  // one entry per row

  constexpr int kWidth = 1400, kTop = 70;
  const int height = std::max(700, kTop + legend.height + 40);
  const int panel = (kWidth - legend.width - 50) / 2;
  cv::Mat img(height, kWidth, CV_8UC3, kWhite);
  DrawTitle(img, task.task + ": repeated runs");
  Legend(&img, {kWidth - legend.width - 30, kTop}, 1, entries);

  struct Projection {
    std::optional<double> RepeatPoint::*point;
    SpreadField mean;
    const char* label;
  };
  const std::array<Projection, 2> projections = {{
      {&RepeatPoint::C, &GripperSummary::C, "C (coverage)"},
      {&RepeatPoint::W, &GripperSummary::W, "W (mean epsilon)"},
  }};
  for (std::size_t p = 0; p < projections.size(); ++p) {
    const Projection& proj = projections[p];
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
    const Axis x_axis = FitAxis(lo.x, hi.x), y_axis = FitAxis(lo.y, hi.y);
    const cv::Rect plot(static_cast<int>(p) * panel + 110, kTop + 10, panel - 140, 540);
    DrawYAxis(img, plot, y_axis, proj.label);
    DrawXAxis(img, plot, x_axis, "S (success ratio)");
    if (points.empty()) {
      Text(img, "no defined values", (plot.tl() + plot.br()) / 2, kBody, Align::kCenter, kMuted);
    }
    // Means last, so no run hides them.
    std::stable_partition(points.begin(), points.end(), [](const Point& p) { return !p.mean; });
    for (const Point& point : points) {
      const cv::Point at(XOf(plot, x_axis, point.value.x), YOf(plot, y_axis, point.value.y));
      const int half = point.mean ? 9 : 5;
      DrawMark(img, point.mean ? Mark::kCross : Mark::kDot,
               cv::Rect(at - cv::Point(half, half), cv::Size(2 * half + 1, 2 * half + 1)),
               color(point.gripper));
    }
  }
  Save(img, png);
}

}  // namespace ge::app
