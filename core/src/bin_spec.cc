#include "ge/core/bin_spec.h"

namespace ge {

BinPickRule BinParams::Pick() const {
  if (pick == "all") return BinPickRule::kAll;
  if (pick == "visible") return BinPickRule::kVisible;
  return BinPickRule::kTop;
}

const ParamSpec<BinParams>& BinParams::Spec() {
  using P = BinParams;
  static const ParamSpec<P> spec{
      "bin",
      {LengthVectorField(
           "inner", &P::inner, [](const P& p) { return p.inner.minCoeff() > 0; },
           "be three sizes over zero"),
       LengthField(
           "wall", &P::wall, [](const P& p) { return p.wall > 0; }, "be over zero"),
       ChoiceField<P>("pick", &P::pick, {"top", "all", "visible"}),
       NumberField(
           "visible_share", &P::visible_share,
           [](const P& p) { return p.visible_share > 0 && p.visible_share <= 1; },
           "be over 0 and at most 1")}};
  return spec;
}

const ParamSpec<BinFillParams>& BinFillParams::Spec() {
  using P = BinFillParams;
  static const ParamSpec<P> spec{
      "bin.fill",
      {IntegerField(
           "count", &P::count, [](const P& p) { return p.count >= 1 && p.count <= 200; },
           "be from 1 to 200"),
       LengthField(
           "drop_height", &P::drop_height, [](const P& p) { return p.drop_height > 0; },
           "be over zero"),
       NumberField(
           "settle_time", &P::settle_time,
           [](const P& p) { return p.settle_time > 0 && p.settle_time <= 60; },
           "be over 0 and at most 60 (seconds)")}};
  return spec;
}

std::vector<Box> BinSpec::Walls() const {
  const Eigen::Vector3d& in = params.inner;
  const double t = params.wall;
  const Eigen::Vector3d outer = in + Eigen::Vector3d(2 * t, 2 * t, 0);
  // Size and centre in the bin frame of the floor, the two walls across x, the two across y.
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> parts{
      {{outer.x(), outer.y(), t}, {0, 0, -t / 2}},
      {{t, outer.y(), in.z()}, {-(in.x() + t) / 2, 0, in.z() / 2}},
      {{t, outer.y(), in.z()}, {(in.x() + t) / 2, 0, in.z() / 2}},
      {{in.x(), t, in.z()}, {0, -(in.y() + t) / 2, in.z() / 2}},
      {{in.x(), t, in.z()}, {0, (in.y() + t) / 2, in.z() / 2}}};
  std::vector<Box> boxes;
  for (const auto& [size, centre] : parts) {
    Box box;
    box.size = size;
    box.X_WB = X_WB * Eigen::Translation3d(centre);
    boxes.push_back(box);
  }
  return boxes;
}

bool BinSpec::Inside(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d p = X_WB.inverse() * p_W;
  const Eigen::Vector3d& in = params.inner;
  return std::abs(p.x()) <= in.x() / 2 && std::abs(p.y()) <= in.y() / 2 && p.z() >= 0 &&
         p.z() <= in.z();
}

}  // namespace ge
