#include "ge/core/occupancy_map.h"

#include <cmath>

#include "yaml_input.h"

namespace ge {

std::int64_t OccupancyMap::VoxelCount() const {
  std::int64_t count = 0;
  for (const Cell& cell : cells) {
    const auto per_edge = static_cast<std::int64_t>(std::lround(cell.size / resolution));
    count += per_edge * per_edge * per_edge;
  }
  return count;
}

namespace {

const ParamSpec<CameraIntrinsics>& IntrinsicsSpec() {
  using P = CameraIntrinsics;
  constexpr char kFocal[] = "be a positive focal length (pixels)";
  constexpr char kSize[] = "be a number of pixels (0: unchecked)";
  static const ParamSpec<P> spec{
      "",
      {Required(NumberField(
           "fx", &P::fx, [](const P& k) { return k.fx > 0; }, kFocal)),
       Required(NumberField(
           "fy", &P::fy, [](const P& k) { return k.fy > 0; }, kFocal)),
       Required(NumberField("cx", &P::cx, nullptr, "")),
       Required(NumberField("cy", &P::cy, nullptr, "")),
       IntegerField(
           "width", &P::width, [](const P& k) { return k.width >= 0; }, kSize),
       IntegerField(
           "height", &P::height, [](const P& k) { return k.height >= 0; }, kSize)}};
  return spec;
}

}  // namespace

CameraIntrinsics LoadIntrinsicsFile(const std::string& path) {
  internal::MapReader in(path, internal::LoadYamlFile(path));
  CameraIntrinsics k;
  internal::ReadParams(in, IntrinsicsSpec(), &k);
  in.Finish();
  return k;
}

}  // namespace ge
