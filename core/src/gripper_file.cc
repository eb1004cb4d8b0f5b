#include "ge/core/gripper_file.h"

#include <cmath>
#include <filesystem>

#include "ge/core/jaw_mesh.h"
#include "ge/core/mesh_io.h"
#include "yaml_input.h"

namespace ge {
namespace {

using internal::MapReader;
using internal::ReadParams;
using internal::ReadParamsMap;

// The parametric jaw's box, and its chamfer (the `chamfer:` mapping's depth and angle).
const ParamSpec<JawParams>& JawSpec() {
  using P = JawParams;
  static const ParamSpec<P> spec{
      "jaw",
      {Required(LengthField(
           "length", &P::length, [](const P& p) { return p.length > 0; }, "be positive")),
       Required(LengthField(
           "width", &P::width, [](const P& p) { return p.width > 0; }, "be positive")),
       Required(LengthField(
           "depth", &P::depth, [](const P& p) { return p.depth > 0; }, "be positive"))}};
  return spec;
}

const ParamSpec<JawParams>& ChamferSpec() {
  using P = JawParams;
  static const ParamSpec<P> spec{
      "jaw.chamfer",
      {Required(LengthField(
           "depth", &P::chamfer_depth, [](const P& p) { return p.chamfer_depth >= 0; },
           "be zero or more")),
       Required(AngleField(
           "angle", &P::chamfer_angle,
           [](const P& p) { return p.chamfer_angle > 0 && p.chamfer_angle < M_PI / 2; },
           "be between 0 and 90 degrees (exclusive)"))}};
  return spec;
}

// A cutout's fields: those of every type, then those of a prismatic or a round one.
const ParamSpec<JawCutout>& CutoutSpec() {
  using P = JawCutout;
  static const ParamSpec<P> spec{
      "jaw.cutout",
      {Required(LengthField(
           "depth", &P::depth, [](const P& p) { return p.depth > 0; }, "be positive")),
       Required(LengthField("position", &P::position, nullptr, ""))}};
  return spec;
}

const ParamSpec<JawCutout>& PrismaticCutoutSpec() {
  using P = JawCutout;
  static const ParamSpec<P> spec{
      "jaw.cutout",
      {Required(AngleField(
          "angle", &P::angle, [](const P& p) { return p.angle > 0 && p.angle < M_PI; },
          "be between 0 and 180 degrees (exclusive)"))}};
  return spec;
}

const ParamSpec<JawCutout>& RoundCutoutSpec() {
  using P = JawCutout;
  static const ParamSpec<P> spec{
      "jaw.cutout",
      {Required(LengthField(
          "radius", &P::radius, [](const P& p) { return p.radius > 0; }, "be positive"))}};
  return spec;
}

const ParamSpec<GripperDesign>& GripperSpec() {
  using P = GripperDesign;
  static const ParamSpec<P> spec{
      "",
      {LengthField(
           "tcp_offset", &P::tcp_offset,
           [](const P& g) { return g.tcp_offset >= 0 && g.tcp_offset < g.JawLength(); },
           "be zero or more and less than the jaw length"),
       Required(LengthField(
           "max_opening", &P::max_opening, [](const P& g) { return g.max_opening > 0; },
           "be positive")),
       Required(NumberField(
           "max_force", &P::max_force, [](const P& g) { return g.max_force > 0; },
           "be positive (N)")),
       NumberField(
           "max_speed", &P::max_speed, [](const P& g) { return g.max_speed > 0; },
           "be positive (m/s)"),
       NumberField(
           "friction", &P::friction, [](const P& g) { return g.friction >= 0; }, "be zero or more"),
       UnitField(
           FieldKind::kStress, "stress_limit", &P::stress_limit,
           [](const P& g) { return g.stress_limit > 0; }, "be positive (MPa)"),
       UnitField(
           FieldKind::kVolume, "volume_limit", &P::volume_limit,
           [](const P& g) { return g.volume_limit > 0; }, "be positive (cm^3)")}};
  return spec;
}

const ParamSpec<GripperBase>& BaseSpec() {
  using P = GripperBase;
  static const ParamSpec<P> spec{
      "base",
      {LengthField(
           "width", &P::width, [](const P& p) { return p.width > 0; }, "be positive"),
       LengthField(
           "height", &P::height, [](const P& p) { return p.height > 0; }, "be positive")}};
  return spec;
}

void ReadCutout(MapReader& jaw_in, JawCutout* cut) {
  std::optional<MapReader> maybe = jaw_in.MaybeMap("cutout");
  if (!maybe) return;
  MapReader& in = *maybe;
  const std::string type = in.Choice("type", {"prismatic", "round"}, "prismatic");
  cut->type = type == "round" ? CutoutType::kRound : CutoutType::kPrismatic;
  ReadParams(in, CutoutSpec(), cut);
  ReadParams(in, cut->type == CutoutType::kPrismatic ? PrismaticCutoutSpec() : RoundCutoutSpec(),
             cut);
  in.Finish();
}

void ReadJaw(MapReader& gripper_in, GripperDesign* g) {
  MapReader in = gripper_in.Map("jaw");
  if (in.Has("mesh")) {
    const std::filesystem::path dir = std::filesystem::path(in.file()).parent_path();
    MeshLoadOptions options;
    options.scale = in.Choice("mesh_units", {"m", "mm"}, "m") == "mm" ? 1e-3 : 1.0;
    const std::string file = (dir / in.String("mesh", std::nullopt)).lexically_normal().string();
    try {
      g->jaw_mesh = LoadMesh(file, options, nullptr);
    } catch (const InputError& e) {
      ThrowInputError(internal::LocationOf(in.file(), in.node()["mesh"]),
                      "jaw.mesh: " + std::string(e.what()));
    }
    in.Finish();
    return;
  }
  JawParams& jaw = g->jaw;
  ReadParams(in, JawSpec(), &jaw);
  ReadParamsMap(in, "chamfer", ChamferSpec(), &jaw);
  ReadCutout(in, &jaw.cutout);
  // Whatever the single values allow, the parts must still fit together.
  const std::string problem = JawParamsProblem(jaw);
  if (!problem.empty()) {
    ThrowInputError(internal::LocationOf(in.file(), in.node()), "jaw: " + problem);
  }
  in.Finish();
}

}  // namespace

GripperDesign LoadGripperFile(const std::string& path) {
  const YAML::Node root = internal::LoadYamlFile(path);
  MapReader in(path, root);
  GripperDesign g;
  g.name = in.String("name", std::filesystem::path(path).stem().string());
  ReadJaw(in, &g);
  ReadParams(in, GripperSpec(), &g);
  ReadParamsMap(in, "base", BaseSpec(), &g.base);
  in.Finish();
  return g;
}

}  // namespace ge
