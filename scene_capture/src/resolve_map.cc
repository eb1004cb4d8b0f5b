#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <utility>

#include "ge/core/content_cache.h"
#include "ge/core/error.h"
#include "ge/core/hash.h"
#include "ge/scene_capture/scene_capture.h"

namespace ge::scene {
namespace {

// Bump when Capture's output changes for the same input, so that old cached maps go stale.
constexpr char kCacheVersion[] = "ge.scene_capture.map.v1";

void AddString(const std::string& s, Fnv1a* hash) {
  hash->AddValue(static_cast<std::uint64_t>(s.size()));
  hash->Add(s.data(), s.size());
}

void AddPose(const Eigen::Isometry3d& X, Fnv1a* hash) {
  hash->Add(X.matrix().data(), sizeof(double) * 16);
}

void AddFile(const std::string& path, Fnv1a* hash) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": no such file, or it cannot be read");
  char buffer[1 << 16];
  std::uint64_t size = 0;
  while (in.read(buffer, sizeof(buffer)) || in.gcount() > 0) {
    hash->Add(buffer, static_cast<std::size_t>(in.gcount()));
    size += static_cast<std::uint64_t>(in.gcount());
  }
  hash->AddValue(size);
}

// What decides which points a located part takes from the map (its pose is in the parts).
void AddLocate(const LocateSettings& l, Fnv1a* hash) {
  AddString(l.fit, hash);
  hash->Add(l.near.data(), sizeof(double) * 3);
  hash->AddValue(l.size.has_value());
  if (l.size) {
    hash->Add(l.size->min().data(), sizeof(double) * 3);
    hash->Add(l.size->max().data(), sizeof(double) * 3);
  }
  hash->AddValue(l.min_height);
  hash->AddValue(l.cluster_tolerance);
  hash->AddValue(l.min_points);
  AddString(l.others, hash);
  hash->AddValue(l.count);
  hash->AddValue(l.max_rms);
  hash->AddValue(l.min_fitness);
}

// The scan's bytes, every setting and every part: what the captured map depends on.
std::uint64_t CaptureDigest(const CaptureSettings& s, const std::optional<LocateSettings>& locate,
                            const std::vector<PlacedMesh>& parts) {
  Fnv1a hash;
  AddString(kCacheVersion, &hash);
  // Absent for a task without `locate`, whose maps keep the digests they had.
  if (locate) AddLocate(*locate, &hash);
  if (!s.cloud.empty()) {
    AddFile(s.cloud, &hash);
  } else {
    AddFile(s.depth, &hash);
    AddFile(s.intrinsics, &hash);
  }
  AddString(s.cloud, &hash);
  AddString(s.depth, &hash);
  AddString(s.intrinsics, &hash);
  hash.AddValue(s.X_AS.has_value());
  if (s.X_AS) AddPose(*s.X_AS, &hash);
  hash.AddValue(s.crop.has_value());
  if (s.crop) {
    hash.Add(s.crop->min().data(), sizeof(double) * 3);
    hash.Add(s.crop->max().data(), sizeof(double) * 3);
  }
  hash.AddValue(s.voxel_size);
  hash.AddValue(s.outlier_neighbours);
  hash.AddValue(s.outlier_stddev);
  hash.AddValue(s.level);
  hash.AddValue(s.plane_distance);
  hash.AddValue(s.remove_tolerance);
  hash.AddValue(s.resolution);
  hash.AddValue(s.max_range);
  hash.AddValue(static_cast<std::uint64_t>(parts.size()));
  for (const PlacedMesh& part : parts) {
    const TriangleMesh& mesh = *part.mesh;
    hash.AddValue(static_cast<std::uint64_t>(mesh.vertices.size()));
    for (const Eigen::Vector3d& v : mesh.vertices) hash.Add(v.data(), sizeof(double) * 3);
    hash.AddValue(static_cast<std::uint64_t>(mesh.triangles.size()));
    for (const Eigen::Vector3i& t : mesh.triangles) hash.Add(t.data(), sizeof(int) * 3);
    AddPose(part.X_WM, &hash);
  }
  return hash.value();
}

}  // namespace

std::vector<PlacedMesh> TaskParts(const TaskSpec& task) {
  std::vector<PlacedMesh> parts;
  parts.push_back({&task.object.mesh, task.X_WO});
  for (const Neighbour& n : task.neighbours) parts.push_back({&n.object.mesh, n.X_WN});
  return parts;
}

void ResolveMap(TaskSpec* task, const std::string& cache_dir) {
  Environment& env = task->environment;
  if (!env.octomap_file.empty()) {
    env.map = SceneMap::Load(env.octomap_file).Occupied(env.octomap_file);
    return;
  }
  if (!env.capture) return;
  const CaptureSettings& settings = *env.capture;
  GE_DEMAND(settings.IsValid());
  const std::string source = settings.cloud.empty() ? settings.depth : settings.cloud;
  if (source.empty()) throw InputError("capture: names neither a cloud nor a depth image");
  // The parts are found on every run (they are the task's target), the map only on a miss.
  std::optional<LevelledScan> levelled;
  if (task->locate) {
    levelled = CleanAndLevel(ReadScan(settings), settings);
    PlaceLocatedParts(LocateParts(*task->locate, task->object.mesh, &*levelled), task);
  }
  const std::vector<PlacedMesh> parts = TaskParts(*task);

  // Entries are maps/<digest>.bt, OctoMap files any tool opens; the digest reads the scan's
  // bytes, so it is only made for a cache.
  const ContentCache cache(cache_dir, {"maps", "", ".bt"});
  const std::uint64_t key = cache.enabled() ? CaptureDigest(settings, task->locate, parts) : 0;
  std::optional<SceneMap> map;
  cache.ReadFile(key, [&map](const std::string& path) { map = SceneMap::Load(path); });
  if (!map) {
    map = levelled ? Capture(std::move(*levelled), settings, parts, nullptr)
                   : Capture(ReadScan(settings), settings, parts, nullptr);
    cache.WriteFile(key, [&map](const std::string& path) { map->Save(path); });
  }
  env.map = map->Occupied(source);
}

TaskSpec LoadSingleTask(const std::string& path, const std::string& cache_dir) {
  TaskSpec task = SingleRecording(LoadTaskFile(path));
  ResolveMap(&task, cache_dir);
  return task;
}

}  // namespace ge::scene
