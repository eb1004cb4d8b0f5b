#include "ge/core/gripper_file.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>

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

const ParamSpec<JawCutout>& CutoutTypeSpec(CutoutType type) {
  return type == CutoutType::kPrismatic ? PrismaticCutoutSpec() : RoundCutoutSpec();
}

// A jaw whose file gives a `chamfer:` mapping; one without reads as depth and angle 0.
bool HasChamfer(const JawParams& jaw) { return jaw.chamfer_depth != 0 || jaw.chamfer_angle != 0; }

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
  ReadParams(in, CutoutTypeSpec(cut->type), cut);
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

// ReadJaw's checks, in its order.
std::string JawProblem(const JawParams& jaw) {
  std::string problem = ParamsProblem(JawSpec(), jaw);
  if (problem.empty() && HasChamfer(jaw)) problem = ParamsProblem(ChamferSpec(), jaw);
  if (problem.empty() && jaw.cutout.type != CutoutType::kNone) {
    problem = ParamsProblem(CutoutSpec(), jaw.cutout);
    if (problem.empty()) problem = ParamsProblem(CutoutTypeSpec(jaw.cutout.type), jaw.cutout);
  }
  if (problem.empty()) {
    const std::string fit = JawParamsProblem(jaw);
    if (!fit.empty()) problem = "jaw: " + fit;
  }
  return problem;
}

// The shortest decimal for which the loader's to_si * d is `si` exactly, or nullopt when no
// double d gives it (rounding the product skips some doubles).
std::optional<std::string> ExactDecimal(double si, double to_si) {
  // The search below would take a denormal that the product rounds to zero, "-1e-323".
  if (si == 0) return std::string("0");
  // Every d whose product rounds to si lies within two steps of the quotient.
  double d = std::nextafter(std::nextafter(si / to_si, -INFINITY), -INFINITY);
  std::optional<std::string> best;
  int best_digits = 18;
  for (int step = 0; step < 5; ++step, d = std::nextafter(d, INFINITY)) {
    if (to_si * d != si) continue;
    for (int digits = 1; digits < best_digits; ++digits) {
      char text[32];
      const std::to_chars_result rounded_end =
          std::to_chars(text, text + sizeof(text) - 1, d, std::chars_format::general, digits);
      *rounded_end.ptr = '\0';
      const double rounded = std::strtod(text, nullptr);
      if (to_si * rounded != si) continue;
      // The same value in its shortest spelling: 100 rather than 1e+02.
      const std::to_chars_result end = std::to_chars(text, text + sizeof(text), rounded);
      best = std::string(text, end.ptr);
      best_digits = digits;
    }
  }
  return best;
}

// The nearest decimal to si / to_si.
std::string NearestDecimal(double si, double to_si) {
  char text[32];
  const std::to_chars_result end = std::to_chars(text, text + sizeof(text), si / to_si);
  return std::string(text, end.ptr);
}

// One field as the loader reads it (ReadField): a length in mm, or in m where no mm decimal
// is exact; a suffixed number in its unit; a plain number as it is.
void EmitField(const FieldInfo& info, double si, YAML::Emitter* out) {
  if (info.kind == FieldKind::kLength) {
    if (const std::optional<std::string> mm = ExactDecimal(si, kMetresPerMm)) {
      *out << YAML::Key << info.key + "_mm" << YAML::Value << *mm;
      return;
    }
  }
  const UnitSuffix unit = SuffixOf(info.kind);
  *out << YAML::Key << internal::DisplayKey(info) << YAML::Value
       << ExactDecimal(si, unit.to_si).value_or(NearestDecimal(si, unit.to_si));
}

template <typename P>
void EmitFields(const ParamSpec<P>& spec, const P& p, YAML::Emitter* out) {
  for (const ParamField<P>& field : spec.fields) {
    double P::*const* member = std::get_if<double P::*>(&field.member);
    GE_DEMAND(member != nullptr);
    EmitField(field.info, p.**member, out);
  }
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

std::string GripperDesignProblem(const GripperDesign& g) {
  std::string problem = g.jaw_mesh ? "" : JawProblem(g.jaw);
  if (problem.empty()) problem = ParamsProblem(GripperSpec(), g);
  if (problem.empty()) problem = ParamsProblem(BaseSpec(), g.base);
  return problem;
}

std::string GripperFileText(const GripperDesign& g) {
  GE_DEMAND(!g.jaw_mesh);
  const JawParams& jaw = g.jaw;
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << g.name;
  out << YAML::Key << "jaw" << YAML::Value << YAML::BeginMap;
  EmitFields(JawSpec(), jaw, &out);
  if (HasChamfer(jaw)) {
    out << YAML::Key << "chamfer" << YAML::Value << YAML::Flow << YAML::BeginMap;
    EmitFields(ChamferSpec(), jaw, &out);
    out << YAML::EndMap;
  }
  if (jaw.cutout.type != CutoutType::kNone) {
    out << YAML::Key << "cutout" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
        << "type" << YAML::Value << (jaw.cutout.type == CutoutType::kRound ? "round" : "prismatic");
    EmitFields(CutoutSpec(), jaw.cutout, &out);
    EmitFields(CutoutTypeSpec(jaw.cutout.type), jaw.cutout, &out);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  EmitFields(GripperSpec(), g, &out);
  out << YAML::Key << "base" << YAML::Value << YAML::Flow << YAML::BeginMap;
  EmitFields(BaseSpec(), g.base, &out);
  out << YAML::EndMap << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace ge
