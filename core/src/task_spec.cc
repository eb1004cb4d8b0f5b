#include "ge/core/task_spec.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "ge/core/mesh_io.h"
#include "object_input.h"
#include "study_input.h"
#include "yaml_input.h"

namespace ge {
namespace {

using internal::MapReader;
using internal::ReadParams;
using internal::ReadParamsMap;

// A file named relative to the YAML file that names it; it must exist.
std::string ExistingFile(MapReader& in, const std::string& key, const std::string& what) {
  const std::filesystem::path dir = std::filesystem::path(in.file()).parent_path();
  const std::string file = (dir / in.String(key, std::nullopt)).lexically_normal().string();
  std::error_code ec;  // a name the system refuses (too long) is no file either
  in.Require(std::filesystem::is_regular_file(file, ec), key,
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

const ParamSpec<Plane>& PlaneSpec() {
  static const ParamSpec<Plane> spec{
      "",
      {VectorField(
           "normal", &Plane::normal, [](const Plane& p) { return p.normal.norm() > 1e-9; },
           "be a non-zero vector"),
       LengthField("offset", &Plane::offset, nullptr, "")}};
  return spec;
}

CaptureSettings ReadCapture(MapReader& in) {
  CaptureSettings c;
  in.Require(in.Has("cloud") != in.Has("depth"), in.Has("cloud") ? "depth" : "cloud",
             "be given, or else the other of cloud and depth, not both");
  const bool cloud = in.Has("cloud");
  const std::string key = cloud ? "cloud" : "depth";
  std::string& file = cloud ? c.cloud : c.depth;
  const YAML::Node entry = in.Child(key);
  if (entry.IsScalar() && entry.Scalar().find_first_of("*?[") != std::string::npos) {
    // A template over recordings: ExpandRecordings makes one task per match.
    c.recordings = internal::Expand(in.file(), entry, in.prefix() + key);
    c.recordings_key = internal::LocationOf(in.file(), entry).ToString() + ": " + in.prefix() +
                       key + " (" + entry.Scalar() + ")";
    file = c.recordings.front();
  } else {
    file = ExistingFile(in, key, cloud ? "point cloud file" : "depth image");
  }
  if (!cloud) {
    in.Require(in.Has("intrinsics"), "intrinsics", "name the depth camera's intrinsics file");
    c.intrinsics = ExistingFile(in, "intrinsics", "intrinsics file");
  }
  if (in.Has("sensor_pose")) c.X_AS = in.Pose("sensor_pose");
  ReadParams(in, CaptureSettings::Spec(), &c);
  in.Finish();
  return c;
}

Environment ReadEnvironment(MapReader& task_in) {
  Environment env;
  std::optional<MapReader> in = task_in.MaybeMap("environment");
  if (!in) return env;
  ForEachItem(*in, "planes", [&](MapReader& item) {
    Plane plane;
    ReadParams(item, PlaneSpec(), &plane);
    plane.normal.normalize();
    env.planes.push_back(plane);
  });
  ForEachItem(*in, "boxes", [&](MapReader& item) {
    Box box;
    ReadParams(item, internal::BoxSizeSpec(), &box);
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

// Refuses a bin its part cannot lie in, or whose pile could not fit in it.
void CheckFillFits(MapReader& bin_in, MapReader& fill_in, const BinSpec& bin,
                   const ObjectModel& part) {
  const Eigen::AlignedBox3d bounds = part.mesh.Bounds();
  Eigen::Vector3d part_size = bounds.sizes();
  Eigen::Vector3d inner = bin.params.inner;
  std::sort(part_size.data(), part_size.data() + 3);
  std::sort(inner.data(), inner.data() + 3);
  const auto mm = internal::FormatSizeMm;
  bin_in.Require((part_size.array() <= inner.array()).all(), "inner",
                 "hold the part (the bin is " + mm(bin.params.inner) +
                     " inside; the part's bounding box is " + mm(bounds.sizes()) + ")");
  const double pile = static_cast<double>(bin.fill.count) * bounds.volume();
  const double space = bin.params.inner.prod();
  char figures[160];
  std::snprintf(figures, sizeof figures,
                "fit in the bin (%lld parts' bounding boxes take %.1f l; the bin holds %.1f l)",
                static_cast<long long>(bin.fill.count), 1e3 * pile, 1e3 * space);
  fill_in.Require(pile <= space, "count", figures);
  const double radius = bounds.sizes().norm() / 2;
  fill_in.Require(bin.fill.drop_height > radius, "drop_height",
                  "be over the part's half diagonal (" +
                      std::to_string(static_cast<int>(std::lround(1e3 * radius))) +
                      " mm), or it starts in the floor");
}

// `bin:` of a task file; its part goes to `part`.
BinSpec ReadBin(MapReader& in, ObjectModel* part) {
  BinSpec bin;
  bin.location = internal::LocationOf(in.file(), in.node()).ToString();
  ReadParams(in, BinParams::Spec(), &bin.params);
  bin.X_WB = in.Pose("pose");
  MapReader fill = in.Map("fill");
  *part = ReadObjectRef(fill, "object");
  ReadParams(fill, BinFillParams::Spec(), &bin.fill);
  CheckFillFits(in, fill, bin, *part);
  fill.Finish();
  in.Finish();
  return bin;
}

}  // namespace

TaskSpec LoadTaskFile(const std::string& path) {
  const YAML::Node root = internal::LoadYamlFile(path);
  MapReader in(path, root);
  TaskSpec task;
  task.source = path;
  task.name = in.String("name", std::filesystem::path(path).stem().string());
  if (std::optional<MapReader> bin = in.MaybeMap("bin")) {
    for (const char* key : {"object", "object_pose", "neighbours"}) {
      in.Require(!in.Has(key), key, "be left out: the bin's fill gives it");
    }
    task.bin = ReadBin(*bin, &task.object);
  } else {
    task.object = ReadObjectRef(in, "object");
    if (in.Has("locate")) {
      in.Require(!in.Has("object_pose"), "object_pose", "be left out: locate finds the part");
      task.locate.emplace();
      ReadParamsMap(in, "locate", LocateSettings::Spec(), &*task.locate);
    } else {
      task.X_WO = in.Pose("object_pose");
    }
  }
  task.environment = ReadEnvironment(in);
  if (task.locate) {
    in.Require(task.environment.capture.has_value(), "locate",
               "come with a scan to find the part in (environment.capture)");
  }
  if (task.bin) {
    for (const Box& wall : task.bin->Walls()) task.environment.boxes.push_back(wall);
  }
  ForEachItem(in, "neighbours", [&](MapReader& item) {
    Neighbour n;
    n.object = ReadObjectRef(item, "object");
    n.X_WN = item.Pose("pose");
    task.neighbours.push_back(std::move(n));
  });
  if (ReadParamsMap(in, "approach", ApproachSpec::Spec(), &task.approach)) {
    task.approach.direction.normalize();
  }
  ReadParamsMap(in, "thresholds", Thresholds::Spec(), &task.thresholds);
  ReadParamsMap(in, "sampling", SamplerParams::Spec(), &task.sampling);
  ReadParamsMap(in, "filter", FilterParams::Spec(), &task.filter);
  ReadParamsMap(in, "coverage_filter", FilterParams::CoverageSpec(), &task.coverage_filter);
  ReadParamsMap(in, "simulation", SimParams::Spec(), &task.simulation);
  ReadParamsMap(in, "planning", PlanningParams::Spec(), &task.planning);
  ReadParamsMap(in, "robustness", RobustnessParams::Spec(), &task.robustness);
  ReadParamsMap(in, "quality", QualityParams::Spec(), &task.quality);
  const std::int64_t seed = in.Integer("seed", 0);
  in.Require(seed >= 0, "seed", "be zero or more");
  task.seed = static_cast<std::uint64_t>(seed);
  in.Finish();
  return task;
}

std::vector<TaskSpec> ExpandRecordings(const TaskSpec& task) {
  if (!task.environment.capture || task.environment.capture->recordings.empty()) return {task};
  std::vector<TaskSpec> tasks;
  for (const std::string& file : task.environment.capture->recordings) {
    TaskSpec& one = tasks.emplace_back(task);
    CaptureSettings& capture = *one.environment.capture;
    (capture.cloud.empty() ? capture.depth : capture.cloud) = file;
    capture.recordings.clear();
    one.name = task.name + "@" + std::filesystem::path(file).stem().string();
    one.template_name = task.name;
    one.recording = file;
  }
  return tasks;
}

TaskSpec SingleRecording(const TaskSpec& task) {
  std::vector<TaskSpec> tasks = ExpandRecordings(task);
  if (tasks.size() > 1) {
    throw InputError(task.environment.capture->recordings_key + " matches " +
                     std::to_string(tasks.size()) +
                     " recordings; this command runs one: name one file, or run them all in a "
                     "study");
  }
  return std::move(tasks.front());
}

}  // namespace ge
