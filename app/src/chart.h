#pragma once

// A small chart toolkit over OpenCV for the study's figures: colours, text that fits, axes,
// marks, a legend and an atomic PNG writer. Pixel coordinates, y down.

#include <array>
#include <cstddef>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace ge::app::chart {

inline const cv::Scalar kWhite(255, 255, 255);
inline const cv::Scalar kInk(30, 30, 30);
inline const cv::Scalar kMuted(110, 110, 110);
inline const cv::Scalar kGrid(225, 225, 225);
inline const cv::Scalar kBand(246, 246, 246);
// Okabe-Ito (BGR): told apart with the common colour-vision deficiencies. Yellow, the
// weakest on white, comes last.
inline const std::array<cv::Scalar, 8> kPalette = {{
    {178, 114, 0},    // blue
    {0, 159, 230},    // orange
    {115, 158, 0},    // bluish green
    {0, 94, 213},     // vermillion
    {167, 121, 204},  // reddish purple
    {233, 180, 86},   // sky blue
    {0, 0, 0},        // black
    {66, 228, 240},   // yellow
}};

inline constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
// Text scales of the body and of tick numbers (OpenCV font scale).
inline constexpr double kBody = 0.5;
inline constexpr double kSmall = 0.45;
/// "±" in UTF-8; Text draws it although the Hershey fonts have no such glyph.
inline constexpr std::string_view kPlusMinus = "\xC2\xB1";

cv::Scalar Blend(const cv::Scalar& a, const cv::Scalar& b, double t);

/// `value` with `decimals` digits after the point.
std::string Fixed(double value, int decimals);

/// The width `text` takes when drawn at `scale`.
int TextWidth(const std::string& text, double scale, int font = kFont);

enum class Align { kLeft, kCenter, kRight };

/// Draws `text` with its baseline at `at`, aligned horizontally about at.x.
void Text(cv::Mat& img, const std::string& text, cv::Point at, double scale,
          Align align = Align::kLeft, const cv::Scalar& color = kInk, int font = kFont);

/// A title at the figure's top left.
void DrawTitle(cv::Mat& img, const std::string& title);

/// `text` in lines at most `width` wide, broken after '_' and shrunk below `scale` only
/// while it does not fit in `max_lines`: gripper names are long and must not run into each
/// other.
struct Fitted {
  std::vector<std::string> lines;
  double scale;
};
Fitted FitText(const std::string& text, int width, double scale, std::size_t max_lines);

/// A value range with ticks every `step` (1, 2 or 5 times a power of ten).
struct Axis {
  double lo{0}, hi{1}, step{0.2};
  int decimals{1};
};
/// The range with ticks every `step`, printed with as many decimals as the step needs.
Axis MakeAxis(double lo, double hi, double step);
/// The data range padded a little, with about five ticks. One point or equal values are
/// widened first, so nothing divides by zero.
Axis FitAxis(double lo, double hi);

/// Where the value `v` falls in `plot` along x or y.
int XOf(const cv::Rect& plot, const Axis& axis, double v);
int YOf(const cv::Rect& plot, const Axis& axis, double v);

/// The axis along the plot's left (y) or bottom (x) side: grid lines, ticks, numbers and a
/// label.
void DrawYAxis(cv::Mat& img, const cv::Rect& plot, const Axis& axis, const std::string& label);
void DrawXAxis(cv::Mat& img, const cv::Rect& plot, const Axis& axis, const std::string& label);

/// Marks fill `box`; the data and the legend swatches share them.
enum class Mark { kBar, kHollowBar, kErrorBar, kDot, kCross };
void DrawMark(cv::Mat& img, Mark mark, const cv::Rect& box, const cv::Scalar& color);

struct LegendEntry {
  Mark mark;
  cv::Scalar color;
  std::string label;
};
/// Lays the entries out in rows at most `width` wide from `origin`, drawing them when `img`
/// is set; returns the size taken (so a caller can measure first, then place).
cv::Size Legend(cv::Mat* img, cv::Point origin, int width, const std::vector<LegendEntry>& entries);

/// Writes `img` as a PNG whole or not at all; throws std::runtime_error naming `png`.
void SavePng(const cv::Mat& img, const std::filesystem::path& png);

}  // namespace ge::app::chart
