#include "ge/core/task_spec.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "ge/core/mesh_io.h"
#include "object_input.h"
#include "yaml_input.h"

namespace ge {
namespace {

using internal::MapReader;

// A file named relative to the YAML file that names it; it must exist.
std::string ExistingFile(MapReader& in, const std::string& key, const std::string& what) {
  const std::filesystem::path dir = std::filesystem::path(in.file()).parent_path();
  const std::string file = (dir / in.String(key, std::nullopt)).lexically_normal().string();
  in.Require(std::filesystem::is_regular_file(file), key,
             "name an existing " + what + " (looked for " + file + ")");
  return file;
}

// `key` is either a path to an object file or an inline object mapping.
ObjectModel ReadObjectRef(MapReader& in, const std::string& key) {
  const YAML::Node node = in.Child(key);
  if (node.IsMap()) {
    MapReader object_in = in.Map(key);
    ObjectModel object = internal::ReadObject(object_in, key);
    object_in.Finish();
    return object;
  }
  return LoadObjectFile(ExistingFile(in, key, "object file"));
}

// Runs `read` on each mapping of the list under `key` (an absent key is an empty list).
template <typename ReadItem>
void ForEachItem(MapReader& in, const std::string& key, ReadItem read) {
  const YAML::Node list = in.Child(key);
  if (!list.IsDefined()) return;
  in.Require(list.IsSequence(), key, "be a list");
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string prefix = in.prefix() + key + "[" + std::to_string(i) + "].";
    if (!list[i].IsMap()) {
      ThrowInputError(internal::LocationOf(in.file(), list[i]), prefix + " must be a mapping");
    }
    MapReader item(in.file(), list[i], prefix);
    read(item);
    item.Finish();
  }
}

CaptureSettings ReadCapture(MapReader& in) {
  CaptureSettings c;
  in.Require(in.Has("cloud") != in.Has("depth"), in.Has("cloud") ? "depth" : "cloud",
             "be given, or else the other of cloud and depth, not both");
  if (in.Has("cloud")) {
    c.cloud = ExistingFile(in, "cloud", "point cloud file");
  } else {
    c.depth = ExistingFile(in, "depth", "depth image");
    in.Require(in.Has("intrinsics"), "intrinsics", "name the depth camera's intrinsics file");
    c.intrinsics = ExistingFile(in, "intrinsics", "intrinsics file");
  }
  if (in.Has("sensor_pose")) c.X_AS = in.Pose("sensor_pose");
  if (std::optional<MapReader> crop = in.MaybeMap("crop")) {
    c.crop = Eigen::AlignedBox3d(crop->LengthVector("min", std::nullopt),
                                 crop->LengthVector("max", std::nullopt));
    crop->Finish();
  }
  c.voxel_size = in.Length("voxel", c.voxel_size);
  c.outlier_neighbours = static_cast<int>(in.Integer("outlier_neighbours", c.outlier_neighbours));
  c.outlier_stddev = in.Number("outlier_stddev", c.outlier_stddev);
  c.level = in.Bool("level", c.level);
  c.plane_distance = in.Length("plane_distance", c.plane_distance);
  c.remove_tolerance = in.Length("remove_tolerance", c.remove_tolerance);
  c.resolution = in.Length("resolution", c.resolution);
  c.max_range = in.Length("max_range", c.max_range);
  internal::ValidateAt(in, c);
  in.Finish();
  return c;
}

Environment ReadEnvironment(MapReader& task_in) {
  Environment env;
  std::optional<MapReader> in = task_in.MaybeMap("environment");
  if (!in) return env;
  ForEachItem(*in, "planes", [&](MapReader& item) {
    Plane plane;
    plane.normal = item.Vector("normal", Eigen::Vector3d::UnitZ());
    item.Require(plane.normal.norm() > 1e-9, "normal", "be a non-zero vector");
    plane.normal.normalize();
    plane.offset = item.Length("offset", 0.0);
    env.planes.push_back(plane);
  });
  ForEachItem(*in, "boxes", [&](MapReader& item) {
    Box box;
    box.size = item.LengthVector("size", std::nullopt);
    item.Require((box.size.array() > 0).all(), item.Has("size") ? "size" : "size_mm",
                 "hold three positive lengths");
    box.X_WB = item.Pose("pose");
    env.boxes.push_back(box);
  });
  ForEachItem(*in, "meshes", [&](MapReader& item) {
    StaticMesh mesh;
    const std::filesystem::path dir = std::filesystem::path(item.file()).parent_path();
    mesh.file = (dir / item.String("file", std::nullopt)).lexically_normal().string();
    MeshLoadOptions options;
    options.scale = item.Choice("units", {"m", "mm"}, "m") == "mm" ? 1e-3 : 1.0;
    // A fixed obstacle need not be closed: it only has to be touched, never filled.
    options.holes = HolePolicy::kCap;
    mesh.X_WM = item.Pose("pose");
    try {
      mesh.mesh = LoadMesh(mesh.file, options, nullptr);
    } catch (const InputError& e) {
      ThrowInputError(internal::LocationOf(item.file(), item.node()["file"]),
                      item.prefix() + "file: " + e.what());
    }
    env.meshes.push_back(std::move(mesh));
  });
  if (in->Has("octomap")) {
    env.octomap_file = ExistingFile(*in, "octomap", "OctoMap .bt file");
  }
  if (std::optional<MapReader> c = in->MaybeMap("capture")) {
    in->Require(env.octomap_file.empty(), "capture", "be left out when octomap is given");
    env.capture = ReadCapture(*c);
  }
  in->Finish();
  return env;
}

}  // namespace

void SimParams::ValidateOrThrow() const {
  auto require = [](bool ok, const char* field, double value, const char* must) {
    if (!ok) {
      throw InputError("simulation." + std::string(field) + " (" + std::to_string(value) +
                       ") must " + must);
    }
  };
  require(time_step > 0 && time_step <= 0.02, "time_step", time_step, "be in (0, 0.02] s");
  require(solver_iterations >= 1, "solver_iterations", solver_iterations, "be at least 1");
  require(approach_distance >= 0, "approach_distance", approach_distance, "be zero or more");
  require(approach_speed > 0, "approach_speed", approach_speed, "be positive");
  require(close_timeout > 0, "close_timeout", close_timeout, "be positive");
  require(rest_speed > 0, "rest_speed", rest_speed, "be positive");
  require(rest_time >= 0, "rest_time", rest_time, "be zero or more");
  require(settle_time >= 0, "settle_time", settle_time, "be zero or more");
  require(lift_height >= 0, "lift_height", lift_height, "be zero or more");
  require(lift_speed > 0, "lift_speed", lift_speed, "be positive");
  require(hold_time >= 0, "hold_time", hold_time, "be zero or more");
  require(max_time > 0, "max_time", max_time, "be positive");
  require(slip_limit > 0, "slip_limit", slip_limit, "be positive");
  require(collision_margin > 0 && collision_margin < 0.01, "collision_margin", collision_margin,
          "be in (0, 0.01) m");
  require(jaw_mass > 0, "jaw_mass", jaw_mass, "be positive");
  require(max_body_speed > 0, "max_body_speed", max_body_speed, "be positive");
  require(max_penetration > 0, "max_penetration", max_penetration, "be positive");
  require(penetration_time > 0, "penetration_time", penetration_time, "be positive");
  require(crash_time >= 0, "crash_time", crash_time, "be zero or more");
  require(touch_distance > 0, "touch_distance", touch_distance, "be positive");
  require(contact_threshold >= touch_distance, "contact_threshold", contact_threshold,
          "be at least touch_distance");
  require(patch_time > 0, "patch_time", patch_time, "be positive");
  require(shake_amplitude >= 0, "shake_amplitude", shake_amplitude, "be zero or more");
  require(shake_frequency > 0, "shake_frequency", shake_frequency, "be positive");
}

int SimParams::Steps(double seconds) const {
  return std::max(1, static_cast<int>(std::lround(seconds / time_step)));
}

void PlanningParams::ValidateOrThrow() const {
  auto require = [](bool ok, const char* field, const std::string& value, const char* must) {
    if (!ok) throw InputError("planning." + std::string(field) + " (" + value + ") must " + must);
  };
  require(time_budget > 0, "time_budget", std::to_string(time_budget), "be positive (s)");
  require(max_iterations >= 1, "max_iterations", std::to_string(max_iterations), "be at least 1");
  require(planner == "rrtconnect" || planner == "rrt", "planner", planner,
          "be one of rrtconnect, rrt");
  require(resolution > 0, "resolution", std::to_string(resolution), "be positive (m)");
  require(workspace_margin >= 0, "workspace_margin", std::to_string(workspace_margin),
          "be zero or more (m)");
}

TaskSpec LoadTaskFile(const std::string& path) {
  const YAML::Node root = internal::LoadYamlFile(path);
  MapReader in(path, root);
  TaskSpec task;
  task.source = path;
  task.name = in.String("name", std::filesystem::path(path).stem().string());
  task.object = ReadObjectRef(in, "object");
  task.X_WO = in.Pose("object_pose");
  task.environment = ReadEnvironment(in);
  ForEachItem(in, "neighbours", [&](MapReader& item) {
    Neighbour n;
    n.object = ReadObjectRef(item, "object");
    n.X_WN = item.Pose("pose");
    task.neighbours.push_back(std::move(n));
  });
  if (std::optional<MapReader> a = in.MaybeMap("approach")) {
    task.approach.direction = a->Vector("direction", task.approach.direction);
    a->Require(task.approach.direction.norm() > 1e-9, "direction", "be a non-zero vector");
    task.approach.direction.normalize();
    task.approach.cone_angle = a->Angle("cone", task.approach.cone_angle);
    a->Require(task.approach.cone_angle >= 0 && task.approach.cone_angle <= M_PI, "cone_deg",
               "be between 0 and 180 degrees");
    a->Finish();
  }
  if (std::optional<MapReader> t = in.MaybeMap("thresholds")) {
    Thresholds& th = task.thresholds;
    th.w_min = t->Number("w_min", th.w_min);
    t->Require(th.w_min >= 0, "w_min", "be zero or more");
    th.i_max = t->Number("i_max", th.i_max);
    t->Require(th.i_max >= 0, "i_max", "be zero or more");
    th.translation_weight = t->Number("translation_weight", th.translation_weight);
    t->Require(th.translation_weight >= 0, "translation_weight", "be zero or more");
    th.rotation_weight = t->Number("rotation_weight", th.rotation_weight);
    t->Require(th.rotation_weight >= 0, "rotation_weight", "be zero or more");
    t->Finish();
  }
  if (std::optional<MapReader> s = in.MaybeMap("sampling")) {
    SamplerParams& sp = task.sampling;
    sp.num_samples = s->Integer("n", sp.num_samples);
    s->Require(sp.num_samples > 0 && sp.num_samples <= 10'000'000, "n",
               "be between 1 and 10000000");
    sp.normal_tolerance = s->Angle("normal_tolerance", sp.normal_tolerance);
    s->Require(sp.normal_tolerance >= 0 && sp.normal_tolerance < M_PI / 2, "normal_tolerance_deg",
               "be between 0 and 90 degrees");
    sp.clearance = s->Length("clearance", sp.clearance);
    s->Require(sp.clearance >= 0, "clearance", "be zero or more");
    sp.max_draws_per_sample = s->Integer("max_draws_per_sample", sp.max_draws_per_sample);
    s->Require(sp.max_draws_per_sample >= 1, "max_draws_per_sample", "be at least 1");
    s->Finish();
  }
  if (std::optional<MapReader> f = in.MaybeMap("filter")) {
    task.filter.distance = f->Length("distance", task.filter.distance);
    f->Require(task.filter.distance >= 0, "distance", "be zero or more");
    task.filter.angle = f->Angle("angle", task.filter.angle);
    f->Require(task.filter.angle >= 0 && task.filter.angle <= M_PI, "angle_deg",
               "be between 0 and 180 degrees");
    f->Finish();
  }
  if (std::optional<MapReader> s = in.MaybeMap("simulation")) {
    SimParams& sp = task.simulation;
    sp.time_step = s->Number("time_step", sp.time_step);
    sp.solver_iterations = static_cast<int>(s->Integer("solver_iterations", sp.solver_iterations));
    sp.approach_distance = s->Length("approach_distance", sp.approach_distance);
    sp.approach_speed = s->Number("approach_speed", sp.approach_speed);
    sp.settle_time = s->Number("settle_time", sp.settle_time);
    sp.lift_height = s->Length("lift_height", sp.lift_height);
    sp.lift_speed = s->Number("lift_speed", sp.lift_speed);
    sp.hold_time = s->Number("hold_time", sp.hold_time);
    sp.max_time = s->Number("max_time", sp.max_time);
    sp.slip_limit = s->Length("slip_limit", sp.slip_limit);
    sp.shake = s->Bool("shake", sp.shake);
    internal::ValidateAt(*s, sp);
    s->Finish();
  }
  if (std::optional<MapReader> s = in.MaybeMap("planning")) {
    PlanningParams& pp = task.planning;
    pp.enabled = s->Bool("enabled", pp.enabled);
    pp.planner = s->Choice("planner", {"rrtconnect", "rrt"}, pp.planner);
    pp.max_iterations = static_cast<int>(s->Integer("max_iterations", pp.max_iterations));
    pp.time_budget = s->Number("time_budget", pp.time_budget);
    pp.resolution = s->Length("resolution", pp.resolution);
    pp.workspace_margin = s->Length("workspace_margin", pp.workspace_margin);
    internal::ValidateAt(*s, pp);
    s->Finish();
  }
  const std::int64_t seed = in.Integer("seed", 0);
  in.Require(seed >= 0, "seed", "be zero or more");
  task.seed = static_cast<std::uint64_t>(seed);
  in.Finish();
  return task;
}

}  // namespace ge
