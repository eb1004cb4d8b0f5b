#include "chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "output.h"

namespace ge::app::chart {
namespace {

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

// The multiples of the step within the axis range.
std::vector<double> Ticks(const Axis& axis) {
  std::vector<double> ticks;
  for (auto k = static_cast<long>(std::ceil(axis.lo / axis.step - 1e-9));
       static_cast<double>(k) * axis.step <= axis.hi + 1e-9; ++k) {
    ticks.push_back(static_cast<double>(k) * axis.step);
  }
  return ticks;
}

}  // namespace

cv::Scalar Blend(const cv::Scalar& a, const cv::Scalar& b, double t) { return a * (1 - t) + b * t; }

std::string Fixed(double value, int decimals) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

int TextWidth(const std::string& text, double scale, int font) {
  return TextRun(nullptr, text, {}, scale, kInk, font);
}

void Text(cv::Mat& img, const std::string& text, cv::Point at, double scale, Align align,
          const cv::Scalar& color, int font) {
  const int width = TextWidth(text, scale, font);
  if (align == Align::kCenter) at.x -= width / 2;
  if (align == Align::kRight) at.x -= width;
  TextRun(&img, text, at, scale, color, font);
}

void DrawTitle(cv::Mat& img, const std::string& title) {
  Text(img, title, {30, 38}, 0.8, Align::kLeft, kInk, cv::FONT_HERSHEY_DUPLEX);
}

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

Axis MakeAxis(double lo, double hi, double step) {
  return {lo, hi, step, std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)))};
}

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

void SavePng(const cv::Mat& img, const std::filesystem::path& png) {
  std::vector<uchar> buffer;
  if (!cv::imencode(".png", img, buffer)) throw std::runtime_error("cannot encode " + png.string());
  WriteFileAtomically(png, std::string(buffer.begin(), buffer.end()));
}

}  // namespace ge::app::chart
