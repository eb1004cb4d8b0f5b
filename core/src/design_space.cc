#include "ge/core/design_space.h"

#include <algorithm>
#include <array>
#include <map>

#include "ge/core/gripper_file.h"
#include "study_input.h"
#include "yaml_input.h"

namespace ge {
namespace {

using internal::MapReader;

// A gripper parameter a space may vary: its name, how its bounds are written, and which
// member of a design it is (taken mutable, so that one table serves reading and writing).
struct GripperParameter {
  const char* name;
  FieldKind kind;  // kLength, kAngle or kNumber
  double& (*of)(GripperDesign&);
};

const std::array<GripperParameter, 15> kGripperParameters{{
    {"jaw.length", FieldKind::kLength, [](GripperDesign& g) -> double& { return g.jaw.length; }},
    {"jaw.width", FieldKind::kLength, [](GripperDesign& g) -> double& { return g.jaw.width; }},
    {"jaw.depth", FieldKind::kLength, [](GripperDesign& g) -> double& { return g.jaw.depth; }},
    {"jaw.chamfer.depth", FieldKind::kLength,
     [](GripperDesign& g) -> double& { return g.jaw.chamfer_depth; }},
    {"jaw.chamfer.angle", FieldKind::kAngle,
     [](GripperDesign& g) -> double& { return g.jaw.chamfer_angle; }},
    {"jaw.cutout.depth", FieldKind::kLength,
     [](GripperDesign& g) -> double& { return g.jaw.cutout.depth; }},
    {"jaw.cutout.radius", FieldKind::kLength,
     [](GripperDesign& g) -> double& { return g.jaw.cutout.radius; }},
    {"jaw.cutout.position", FieldKind::kLength,
     [](GripperDesign& g) -> double& { return g.jaw.cutout.position; }},
    {"jaw.cutout.angle", FieldKind::kAngle,
     [](GripperDesign& g) -> double& { return g.jaw.cutout.angle; }},
    {"tcp_offset", FieldKind::kLength, [](GripperDesign& g) -> double& { return g.tcp_offset; }},
    {"max_opening", FieldKind::kLength, [](GripperDesign& g) -> double& { return g.max_opening; }},
    {"max_force", FieldKind::kNumber, [](GripperDesign& g) -> double& { return g.max_force; }},
    {"friction", FieldKind::kNumber, [](GripperDesign& g) -> double& { return g.friction; }},
    {"base.width", FieldKind::kLength, [](GripperDesign& g) -> double& { return g.base.width; }},
    {"base.height", FieldKind::kLength, [](GripperDesign& g) -> double& { return g.base.height; }},
}};

const GripperParameter* FindGripperParameter(const std::string& name) {
  for (const GripperParameter& p : kGripperParameters) {
    if (name == p.name) return &p;
  }
  return nullptr;
}

const GripperParameter& GripperParameterNamed(const std::string& name) {
  const GripperParameter* p = FindGripperParameter(name);
  GE_DEMAND(p != nullptr);
  return *p;
}

const std::vector<std::string>& ParameterNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const GripperParameter& p : kGripperParameters) out.emplace_back(p.name);
    return out;
  }();
  return names;
}

// The quality indices, as the objective's weights name them.
const std::vector<std::string>& IndexNames() {
  static const std::vector<std::string> names{"success",    "coverage",  "wrench", "wrench_top20",
                                              "robustness", "alignment", "stress", "volume"};
  return names;
}

// Calls read(name) for each key of the mapping `in`, in the file's order; each must be one
// of `names` (each a `what`) and given once.
template <typename Read>
void ForEachNamedKey(const MapReader& in, const std::vector<std::string>& names,
                     const std::string& what, Read read) {
  std::map<std::string, int> first_line;
  for (const auto& entry : in.node()) {
    const std::string name = internal::KeyText(in.file(), in.prefix(), entry.first);
    const SourceLocation at = internal::LocationOf(in.file(), entry.first);
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      ThrowInputError(at, "unknown " + what + " " + in.prefix() + name + " (it must " +
                              internal::ChoiceMust(names) + ")");
    }
    if (const auto [it, first] = first_line.emplace(name, at.line); !first) {
      ThrowInputError(at, in.prefix() + name + " is given twice (first on line " +
                              std::to_string(it->second) + ")");
    }
    read(name);
  }
}

// The key of a bound as the file spells it: `min`, `min_mm` or `min_deg`.
std::string SpelledKey(const MapReader& in, const FieldInfo& info) {
  const std::string mm = info.key + "_mm";
  return info.kind == FieldKind::kLength && in.Has(mm) ? mm : internal::DisplayKey(info);
}

SpaceParameter ReadBounds(MapReader& parameters, const std::string& name) {
  MapReader bounds = parameters.Map(name);
  const FieldKind kind = GripperParameterNamed(name).kind;
  const FieldInfo min{"min", kind, "", {}, true};
  const FieldInfo max{"max", kind, "", {}, true};
  SpaceParameter p{name};
  internal::ReadField(bounds, min, &p.lower);
  internal::ReadField(bounds, max, &p.upper);
  bounds.Finish();
  if (p.upper <= p.lower) {
    const std::string min_key = SpelledKey(bounds, min);
    const std::string must =
        "be more than " + min_key + " (" + bounds.node()[min_key].Scalar() + ")";
    bounds.Fail("max", p.upper == p.lower ? must + ": the range is empty" : must);
  }
  return p;
}

std::vector<SpaceParameter> ReadParameters(MapReader& in) {
  const YAML::Node node = in.Child("parameters");
  in.Require(node.IsMap() && node.size() > 0, "parameters",
             "be a mapping of one parameter or more to its {min, max}");
  MapReader parameters = in.Map("parameters");
  std::vector<SpaceParameter> out;
  ForEachNamedKey(parameters, ParameterNames(), "parameter",
                  [&](const std::string& name) { out.push_back(ReadBounds(parameters, name)); });
  return out;
}

std::vector<IndexConstraint> ReadConstraints(MapReader& in) {
  std::vector<IndexConstraint> out;
  std::optional<MapReader> constraints = in.MaybeMap("constraints");
  if (!constraints) return out;
  ForEachNamedKey(*constraints, IndexNames(), "index", [&](const std::string& index) {
    const double at_least = constraints->Number(index, std::nullopt);
    constraints->Require(at_least >= 0 && at_least <= 1, index, "be between 0 and 1");
    out.push_back({index, at_least});
  });
  return out;
}

}  // namespace

DesignSpace LoadDesignSpace(const std::string& path) {
  const YAML::Node root = internal::LoadYamlFile(path);
  MapReader in(path, root);
  DesignSpace space;
  space.source = path;
  space.parameters = ReadParameters(in);
  QualityParams objective;
  if (internal::ReadParamsMap(in, "objective", QualityParams::Spec(), &objective)) {
    space.objective = objective;
  }
  space.constraints = ReadConstraints(in);
  if (in.Has("samples")) space.samples = internal::ReadSampleCount(in, "samples");
  if (in.Has("seeds")) space.seeds = internal::ReadSeeds(in);
  space.algorithm =
      in.Choice("algorithm", {"bobyqa", "neldermead", "cobyla", "direct", "crs"}, space.algorithm);
  const std::int64_t budget = in.Integer("budget", space.budget);
  in.Require(budget >= 1 && budget <= 1'000'000, "budget", "be between 1 and 1000000");
  space.budget = static_cast<int>(budget);
  if (in.Has("compare")) {
    internal::ReadFiles<GripperDesign>(
        in, "compare", "a space's compare list", LoadGripperFile,
        [](const GripperDesign& g) { return g.name; }, &space.compare_files, &space.compare);
  }
  in.Finish();
  return space;
}

std::vector<double> ParameterValues(const GripperDesign& g, const DesignSpace& space) {
  GripperDesign read = g;  // the table's accessors are mutable
  std::vector<double> x;
  for (const SpaceParameter& p : space.parameters) {
    x.push_back(GripperParameterNamed(p.name).of(read));
  }
  return x;
}

GripperDesign WithParameters(const GripperDesign& start, const DesignSpace& space,
                             const std::vector<double>& x) {
  GE_DEMAND(x.size() == space.parameters.size());
  GripperDesign g = start;
  for (std::size_t i = 0; i < x.size(); ++i) {
    GripperParameterNamed(space.parameters[i].name).of(g) = x[i];
  }
  return g;
}

}  // namespace ge
