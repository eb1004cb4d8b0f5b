#include "ge/core/object_model.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>

#include "ge/core/mesh_io.h"
#include "object_input.h"
#include "yaml_input.h"

namespace ge {
namespace {

double TorqueRadius(const TriangleMesh& mesh, const Eigen::Vector3d& com) {
  double r = 0;
  for (const Eigen::Vector3d& v : mesh.vertices) r = std::max(r, (v - com).norm());
  return r;
}

}  // namespace

ObjectModel MakeObjectModel(std::string name, TriangleMesh mesh, double mass, double friction) {
  ObjectModel object;
  object.name = std::move(name);
  object.source = "built-in";
  object.mass = mass;
  object.friction = friction;
  object.mass_properties = ComputeMassProperties(mesh, mass);
  object.torque_radius = TorqueRadius(mesh, object.mass_properties.com);
  object.mesh = std::move(mesh);
  return object;
}

namespace internal {
namespace {

// The cylinder of a part made in code (a box needs only BoxSizeSpec()).
struct CylinderShape {
  double radius{0};           // m
  double height{0};           // m, base on z = 0
  std::int64_t segments{32};  // around the axis
};

const ParamSpec<CylinderShape>& CylinderSpec() {
  using P = CylinderShape;
  static const ParamSpec<P> spec{
      "",
      {Required(LengthField(
           "radius", &P::radius, [](const P& p) { return p.radius > 0; }, "be positive")),
       Required(LengthField(
           "height", &P::height, [](const P& p) { return p.height > 0; }, "be positive")),
       IntegerField(
           "segments", &P::segments,
           [](const P& p) { return p.segments >= 3 && p.segments <= 1024; },
           "be between 3 and 1024")}};
  return spec;
}

// A part made in code: `shape: {type: cylinder, radius_mm, height_mm, segments}` (base on
// z = 0) or `shape: {type: box, size_mm: [x, y, z]}` (centred).
TriangleMesh ReadShape(MapReader& in) {
  if (in.Choice("type", {"cylinder", "box"}, "box") == "box") {
    Box box;
    ReadParams(in, BoxSizeSpec(), &box);
    return MakeBoxMesh(box.size);
  }
  CylinderShape cylinder;
  ReadParams(in, CylinderSpec(), &cylinder);
  return MakeCylinderMesh(cylinder.radius, cylinder.height, static_cast<int>(cylinder.segments));
}

// The physical properties an object file gives besides its shape.
const ParamSpec<ObjectModel>& ObjectSpec() {
  using P = ObjectModel;
  static const ParamSpec<P> spec{
      "",
      {NumberField(
           "mass", &P::mass, [](const P& p) { return p.mass > 0; }, "be positive (kg)"),
       NumberField(
           "friction", &P::friction, [](const P& p) { return p.friction >= 0; },
           "be zero or more")}};
  return spec;
}

}  // namespace

const ParamSpec<Box>& BoxSizeSpec() {
  static const ParamSpec<Box> spec{
      "",
      {Required(LengthVectorField(
          "size", &Box::size, [](const Box& b) { return (b.size.array() > 0).all(); },
          "hold three positive lengths"))}};
  return spec;
}

ObjectModel ReadObject(MapReader& in, const std::string& default_name) {
  const std::filesystem::path dir = std::filesystem::path(in.file()).parent_path();
  ObjectModel object;
  object.source = in.file();
  object.name = in.String("name", default_name);
  std::optional<MapReader> shape = in.MaybeMap("shape");
  MeshLoadOptions options;
  if (shape) {
    if (in.Has("mesh")) in.Fail("mesh", "not be given together with shape");
    object.mesh = ReadShape(*shape);
    shape->Finish();
  } else {
    object.mesh_file = (dir / in.String("mesh", std::nullopt)).lexically_normal().string();
    options.scale = in.Choice("mesh_units", {"m", "mm"}, "m") == "mm" ? 1e-3 : 1.0;
    options.holes = in.Choice("holes", {"error", "cap"}, "error") == "cap" ? HolePolicy::kCap
                                                                           : HolePolicy::kError;
  }
  ReadParams(in, ObjectSpec(), &object);
  const bool has_com = in.Has("com");
  const bool has_inertia = in.Has("inertia");
  if (has_com != has_inertia) {
    in.Fail(has_com ? "com" : "inertia",
            "be given together with " + std::string(has_com ? "inertia" : "com"));
  }
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  if (has_com) {
    com = in.Vector("com", std::nullopt);
    const YAML::Node node = in.Child("inertia");
    std::vector<double> v;
    if (node.IsSequence() && node.size() == 6) {
      for (const YAML::Node& x : node) {
        double d = 0;
        if (!x.IsScalar() || !YAML::convert<double>::decode(x, d) || !std::isfinite(d)) break;
        v.push_back(d);
      }
    }
    in.Require(v.size() == 6, "inertia", "be six finite numbers [ixx, iyy, izz, ixy, ixz, iyz]");
    inertia << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
    const Eigen::Vector3d p = eig.eigenvalues();  // ascending
    in.Require(p[0] > 0 && p[0] + p[1] >= p[2], "inertia",
               "be positive definite and satisfy the triangle inequality");
  }
  if (!shape) {
    try {
      object.mesh = LoadMesh(object.mesh_file, options, &object.mesh_report);
    } catch (const InputError& e) {
      // Blame the key that named the mesh too, so the user finds the line to fix.
      ThrowInputError(LocationOf(in.file(), in.node()["mesh"]), in.prefix() + "mesh: " + e.what());
    }
  }
  if (has_com) {
    object.mass_properties.volume = object.mesh.SignedVolume();
    object.mass_properties.com = com;
    object.mass_properties.inertia = inertia;
    object.mass_properties_given = true;
  } else {
    object.mass_properties = ComputeMassProperties(object.mesh, object.mass);
  }
  object.torque_radius = TorqueRadius(object.mesh, object.mass_properties.com);
  return object;
}

}  // namespace internal

ObjectModel LoadObjectFile(const std::string& path) {
  const YAML::Node root = internal::LoadYamlFile(path);
  internal::MapReader in(path, root);
  ObjectModel object = internal::ReadObject(in, std::filesystem::path(path).stem().string());
  in.Finish();
  return object;
}

}  // namespace ge
