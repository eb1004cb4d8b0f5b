#include "jaw_picture.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "chart.h"

namespace ge::app {
namespace {

// A view: the screen's right and up axes in the jaw frame; the viewer looks from right × up.
struct View {
  const char* name;
  Eigen::Vector3d right, up;
};

View Oblique() {
  const Eigen::Vector3d toward = Eigen::Vector3d(1, -1.2, 0.8).normalized();  // part side, tip up
  const Eigen::Vector3d right = Eigen::Vector3d::UnitZ().cross(toward).normalized();
  return {"at an angle", right, toward.cross(right)};
}

// Draws the mesh's front faces far to near (a closed mesh needs no more), each shaded by how
// squarely it faces a light over the viewer's shoulder.
void DrawView(cv::Mat& img, const cv::Rect& cell, const TriangleMesh& mesh, const View& view,
              double px_per_m) {
  const Eigen::Vector3d toward = view.right.cross(view.up);
  const Eigen::Vector3d light = (toward + 0.5 * view.up + 0.3 * view.right).normalized();
  const Eigen::Vector3d centre = mesh.Bounds().center();
  std::vector<std::pair<double, int>> order;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    if (mesh.Normal(t).dot(toward) <= 1e-9) continue;
    double depth = 0;
    for (int k = 0; k < 3; ++k) depth += mesh.vertices[mesh.triangles[t][k]].dot(toward);
    order.emplace_back(depth, t);
  }
  std::sort(order.begin(), order.end());
  const cv::Point2d mid(cell.x + cell.width / 2.0, cell.y + cell.height / 2.0);
  for (const auto& [depth, t] : order) {
    std::array<cv::Point, 3> corners;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = mesh.vertices[mesh.triangles[t][k]] - centre;
      corners[k] = cv::Point(static_cast<int>(std::lround(mid.x + px_per_m * p.dot(view.right))),
                             static_cast<int>(std::lround(mid.y - px_per_m * p.dot(view.up))));
    }
    const double shade = 0.35 + 0.65 * std::max(0.0, mesh.Normal(t).dot(light));
    const cv::Scalar colour = chart::Blend(chart::kWhite, chart::kPalette[0], shade);
    cv::fillConvexPoly(img, corners.data(), 3, colour, cv::LINE_AA);
    cv::polylines(img, std::vector<cv::Point>(corners.begin(), corners.end()), true,
                  chart::Blend(colour, chart::kInk, 0.25), 1, cv::LINE_AA);
  }
  chart::Text(img, view.name, {cell.x + cell.width / 2, cell.br().y - 8}, chart::kBody,
              chart::Align::kCenter, chart::kMuted);
}

}  // namespace

cv::Mat JawPicture(const TriangleMesh& jaw, const std::string& title) {
  constexpr int kCell = 300, kTop = 70;
  const std::array<View, 4> views{{
      {"side (along x)", Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()},
      {"from the part (along y)", Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()},
      {"from the tip (along z)", Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()},
      Oblique(),
  }};
  cv::Mat img(kTop + kCell, 4 * kCell, CV_8UC3, chart::kWhite);
  const Eigen::Vector3d size = jaw.Bounds().sizes();
  chart::DrawTitle(img, title);
  char dims[96];
  std::snprintf(dims, sizeof dims, "%.1f x %.1f x %.1f mm (across, thick, long); tip up",
                1e3 * size.x(), 1e3 * size.y(), 1e3 * size.z());
  chart::Text(img, dims, {20, 62}, chart::kBody, chart::Align::kLeft, chart::kMuted);
  // One scale for every view: the longest side fills four fifths of a cell.
  const double px_per_m = 0.8 * (kCell - 40) / std::max(size.maxCoeff(), 1e-6);
  for (std::size_t v = 0; v < views.size(); ++v) {
    DrawView(img, cv::Rect(static_cast<int>(v) * kCell, kTop, kCell, kCell), jaw, views[v],
             px_per_m);
  }
  return img;
}

}  // namespace ge::app
