#include "ge/core/gripper_file.h"

#include <filesystem>

#include "ge/core/jaw_mesh.h"
#include "ge/core/mesh_io.h"
#include "yaml_input.h"

namespace ge {
namespace {

using internal::MapReader;

void ReadChamfer(MapReader& jaw_in, JawParams* jaw) {
  std::optional<MapReader> maybe = jaw_in.MaybeMap("chamfer");
  if (!maybe) return;
  MapReader& in = *maybe;
  jaw->chamfer_depth = in.Length("depth", std::nullopt);
  in.Require(jaw->chamfer_depth >= 0, "depth", "be zero or more");
  jaw->chamfer_angle = in.Angle("angle", std::nullopt);
  in.Require(jaw->chamfer_angle > 0 && jaw->chamfer_angle < M_PI / 2, "angle_deg",
             "be between 0 and 90 degrees (exclusive)");
  in.Finish();
}

void ReadCutout(MapReader& jaw_in, JawCutout* cut) {
  std::optional<MapReader> maybe = jaw_in.MaybeMap("cutout");
  if (!maybe) return;
  MapReader& in = *maybe;
  const std::string type = in.Choice("type", {"prismatic", "round"}, "prismatic");
  cut->type = type == "round" ? CutoutType::kRound : CutoutType::kPrismatic;
  cut->depth = in.Length("depth", std::nullopt);
  in.Require(cut->depth > 0, "depth", "be positive");
  cut->position = in.Length("position", std::nullopt);
  if (cut->type == CutoutType::kPrismatic) {
    cut->angle = in.Angle("angle", std::nullopt);
    in.Require(cut->angle > 0 && cut->angle < M_PI, "angle_deg",
               "be between 0 and 180 degrees (exclusive)");
  } else {
    cut->radius = in.Length("radius", std::nullopt);
    in.Require(cut->radius > 0, "radius", "be positive");
  }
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
  jaw.length = in.Length("length", std::nullopt);
  in.Require(jaw.length > 0, "length", "be positive");
  jaw.width = in.Length("width", std::nullopt);
  in.Require(jaw.width > 0, "width", "be positive");
  jaw.depth = in.Length("depth", std::nullopt);
  in.Require(jaw.depth > 0, "depth", "be positive");
  ReadChamfer(in, &jaw);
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
  g.tcp_offset = in.Length("tcp_offset", 0.02);
  in.Require(g.tcp_offset >= 0 && g.tcp_offset < g.JawLength(), "tcp_offset",
             "be zero or more and less than the jaw length");
  g.max_opening = in.Length("max_opening", std::nullopt);
  in.Require(g.max_opening > 0, "max_opening", "be positive");
  g.max_force = in.Number("max_force", std::nullopt);
  in.Require(g.max_force > 0, "max_force", "be positive (N)");
  g.max_speed = in.Number("max_speed", 0.1);
  in.Require(g.max_speed > 0, "max_speed", "be positive (m/s)");
  g.friction = in.Number("friction", 0.4);
  in.Require(g.friction >= 0, "friction", "be zero or more");
  if (std::optional<MapReader> base = in.MaybeMap("base")) {
    g.base.width = base->Length("width", g.base.width);
    base->Require(g.base.width > 0, "width", "be positive");
    g.base.height = base->Length("height", g.base.height);
    base->Require(g.base.height > 0, "height", "be positive");
    base->Finish();
  }
  in.Finish();
  return g;
}

}  // namespace ge
