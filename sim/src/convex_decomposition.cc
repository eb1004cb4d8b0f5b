#include "ge/sim/convex_decomposition.h"

#include <unistd.h>

// HACD's headers trip -Wdeprecated-copy; keep -Werror builds working without SYSTEM includes.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-copy"
#include <HACD/hacdHACD.h>
#pragma GCC diagnostic pop
#include <LinearMath/btConvexHullComputer.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>
#include <utility>

#include "ge/core/error.h"
#include "ge/core/hash.h"

namespace ge::sim {
namespace {

namespace fs = std::filesystem;
using Points = std::vector<Eigen::Vector3d>;

// Part of every cache key: bump it whenever the algorithm or a fixed HACD setting changes.
constexpr std::uint64_t kAlgorithmVersion = 1;
// Cache file layout (native byte order; the cache is per machine): magic, key, method
// (u32 length + bytes), u32 hull count, per hull u32 n + n * 3 doubles, then FNV-1a of
// everything before it.
constexpr char kMagic[8] = {'G', 'E', 'H', 'U', 'L', 'L', 'S', '1'};
constexpr std::uint32_t kMaxCachedCount = 1u << 24;  // sanity bound on stored counts

// HACD maps the mesh's bounding-box diagonal to 2 * kHacdScale units (NormalizeData).
constexpr double kHacdScale = 1000.0;
// HACD's own defaults, in its normalised units: components closer than this are linked
// (30 units = 1.5 % of the diagonal), and the weight of compactness in the merge cost.
constexpr double kHacdConnectDistance = 30.0;
constexpr double kHacdCompactnessWeight = 0.1;
// A mesh whose volume is within this fraction of its hull's is treated as convex.
constexpr double kConvexVolumeTolerance = 1e-3;

// HACD has global state (gCancelRequest): one decomposition at a time per process.
std::mutex g_hacd_mutex;

/// One planar face of a hull: points p with normal.dot(p) <= offset are inside.
struct HullFace {
  Eigen::Vector3d normal;
  double offset{0};
};

/// A convex hull in double precision: its vertices are input points (exact copies).
struct Hull {
  Points vertices;
  std::vector<HullFace> faces;
  double volume{0};  // m^3
};

/// Convex hull of `points` with Bullet's exact-arithmetic hull; vertices keep the input
/// coordinates. Fewer than 4 points, or a flat set, gives zero volume.
Hull ComputeHull(const Points& points) {
  Hull hull;
  if (points.empty()) return hull;
  btConvexHullComputer computer;
  computer.compute(points.front().data(), static_cast<int>(sizeof(Eigen::Vector3d)),
                   static_cast<int>(points.size()), 0, 0);
  hull.vertices.reserve(computer.vertices.size());
  for (int i = 0; i < computer.vertices.size(); ++i) {
    const int original = computer.original_vertex_index[i];
    GE_DEMAND(original >= 0 && original < static_cast<int>(points.size()));
    hull.vertices.push_back(points[original]);
  }
  if (hull.vertices.size() < 4) return hull;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : hull.vertices) centroid += v;
  centroid /= static_cast<double>(hull.vertices.size());
  for (int f = 0; f < computer.faces.size(); ++f) {
    const btConvexHullComputer::Edge* const first = &computer.edges[computer.faces[f]];
    const btConvexHullComputer::Edge* edge = first;
    // Newell's method: the sum of v_k x v_k+1 is twice the polygon's area times its normal.
    Eigen::Vector3d twice_area_normal = Eigen::Vector3d::Zero();
    Eigen::Vector3d face_centroid = Eigen::Vector3d::Zero();
    int count = 0;
    do {
      const Eigen::Vector3d& a = hull.vertices[edge->getSourceVertex()];
      const Eigen::Vector3d& b = hull.vertices[edge->getTargetVertex()];
      twice_area_normal += a.cross(b);
      face_centroid += a;
      ++count;
      edge = edge->getNextEdgeOfFace();
    } while (edge != first);
    const double twice_area = twice_area_normal.norm();
    if (count < 3 || twice_area == 0) continue;
    HullFace face;
    face.normal = twice_area_normal / twice_area;
    face.offset = face.normal.dot(face_centroid / count);
    if (face.normal.dot(centroid) > face.offset) {  // orient outwards
      face.normal = -face.normal;
      face.offset = -face.offset;
    }
    // A pyramid from the centroid over each face.
    hull.volume += 0.5 * twice_area * (face.offset - face.normal.dot(centroid)) / 3.0;
    hull.faces.push_back(face);
  }
  return hull;
}

/// How far p lies outside the hull's face planes (<= 0 inside).
double OutsideDistance(const Hull& hull, const Eigen::Vector3d& p) {
  double distance = -std::numeric_limits<double>::infinity();
  for (const HullFace& face : hull.faces) {
    distance = std::max(distance, face.normal.dot(p) - face.offset);
  }
  return distance;
}

/// At most max_vertices of the hull's vertices, chosen greedily: a spanning tetrahedron,
/// then repeatedly the vertex farthest outside the hull chosen so far (the farthest from
/// the chosen set while that hull is still flat).
Points SimplifyHull(const Hull& full, int max_vertices) {
  const Points& candidates = full.vertices;
  const int n = static_cast<int>(candidates.size());
  if (n <= max_vertices) return candidates;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : candidates) centroid += v;
  centroid /= n;
  std::vector<char> taken(n, 0);
  Points chosen;
  const auto take_best = [&](const std::function<double(const Eigen::Vector3d&)>& score) {
    int best = -1;
    double best_score = 0;
    for (int i = 0; i < n; ++i) {
      if (taken[i]) continue;
      const double s = score(candidates[i]);
      if (best < 0 || s > best_score) {
        best = i;
        best_score = s;
      }
    }
    taken[best] = 1;
    chosen.push_back(candidates[best]);
  };
  // Spanning tetrahedron: far from the centroid, far from that, from their line, their plane.
  take_best([&](const Eigen::Vector3d& p) { return (p - centroid).squaredNorm(); });
  take_best([&](const Eigen::Vector3d& p) { return (p - chosen[0]).squaredNorm(); });
  const Eigen::Vector3d axis = (chosen[1] - chosen[0]).normalized();
  take_best([&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - chosen[0];
    return (d - d.dot(axis) * axis).squaredNorm();
  });
  const Eigen::Vector3d normal = axis.cross(chosen[2] - chosen[0]).normalized();
  take_best([&](const Eigen::Vector3d& p) { return std::abs(normal.dot(p - chosen[0])); });
  const double scale = (full.vertices.front() - centroid).norm() + 1e-300;
  while (static_cast<int>(chosen.size()) < max_vertices) {
    const Hull partial = ComputeHull(chosen);
    const bool flat = partial.faces.size() < 4 || partial.volume <= 1e-12 * scale * scale * scale;
    if (flat) {
      take_best([&](const Eigen::Vector3d& p) {
        double nearest = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector3d& c : chosen) nearest = std::min(nearest, (p - c).squaredNorm());
        return nearest;
      });
    } else {
      take_best([&](const Eigen::Vector3d& p) { return OutsideDistance(partial, p); });
    }
  }
  // Earlier picks that later ones swallowed drop out here.
  return ComputeHull(chosen).vertices;
}

/// The vertices the triangles use, in index order.
Points UsedVertices(const TriangleMesh& mesh) {
  std::vector<char> used(mesh.vertices.size(), 0);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) used[t[k]] = 1;
  }
  Points points;
  for (std::size_t i = 0; i < used.size(); ++i) {
    if (used[i]) points.push_back(mesh.vertices[i]);
  }
  return points;
}

/// HACD's clusters as vertex sets of the original mesh; empty when HACD fails.
std::vector<Points> RunHacd(const TriangleMesh& mesh, const DecompositionParams& params) {
  std::vector<HACD::Vec3<HACD::Real>> points;
  points.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<HACD::Vec3<long>> triangles;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
    triangles.emplace_back(t[0], t[1], t[2]);
  }
  const double diagonal = mesh.Bounds().diagonal().norm();
  if (triangles.empty() || !(diagonal > 0)) return {};

  HACD::HACD hacd;                // no call-back is set, so it prints nothing
  hacd.SetPoints(points.data());  // HACD normalises these in place and restores them
  hacd.SetNPoints(points.size());
  hacd.SetTriangles(triangles.data());
  hacd.SetNTriangles(triangles.size());
  hacd.SetScaleFactor(kHacdScale);
  hacd.SetConcavity(params.concavity * 2.0 * kHacdScale / diagonal);
  hacd.SetNClusters(static_cast<std::size_t>(params.min_clusters));
  hacd.SetNVerticesPerCH(static_cast<std::size_t>(params.max_hull_vertices));
  hacd.SetConnectDist(kHacdConnectDistance);
  hacd.SetCompacityWeight(kHacdCompactnessWeight);
  hacd.SetVolumeWeight(0.0);
  hacd.SetAddFacesPoints(true);
  hacd.SetAddExtraDistPoints(true);
  hacd.SetAddNeighboursDistPoints(false);
  try {
    const std::lock_guard<std::mutex> lock(g_hacd_mutex);
    if (!hacd.Compute(/*fullCH=*/false, /*exportDistPoints=*/false)) return {};
  } catch (const std::exception&) {
    return {};
  }
  const std::size_t num_clusters = hacd.GetNClusters();
  const long* partition = hacd.GetPartition();
  if (num_clusters == 0 || partition == nullptr) return {};

  // Each cluster's vertex indices, deduplicated and in index order.
  std::vector<std::vector<int>> cluster_vertices(num_clusters);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const long c = partition[t];
    if (c < 0 || c >= static_cast<long>(num_clusters)) return {};
    for (long v : {triangles[t].X(), triangles[t].Y(), triangles[t].Z()}) {
      cluster_vertices[c].push_back(static_cast<int>(v));
    }
  }
  std::vector<Points> clusters;
  for (std::vector<int>& ids : cluster_vertices) {
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    Points cluster;
    for (int id : ids) cluster.push_back(mesh.vertices[id]);
    if (!cluster.empty()) clusters.push_back(std::move(cluster));
  }
  return clusters;
}

/// The decomposition itself, without the cache.
ConvexDecomposition Compute(const TriangleMesh& mesh, const DecompositionParams& params) {
  ConvexDecomposition result;
  const Hull hull = ComputeHull(UsedVertices(mesh));
  if (std::abs(hull.volume - mesh.SignedVolume()) <= kConvexVolumeTolerance * hull.volume) {
    result.method = "single-hull";
    result.hulls.push_back(SimplifyHull(hull, params.max_hull_vertices));
    return result;
  }
  for (const Points& cluster : RunHacd(mesh, params)) {
    Points part = SimplifyHull(ComputeHull(cluster), params.max_hull_vertices);
    if (part.size() >= 3) result.hulls.push_back(std::move(part));
  }
  if (result.hulls.empty()) {
    result.method = "single-hull (hacd failed)";
    result.hulls.push_back(SimplifyHull(hull, params.max_hull_vertices));
    return result;
  }
  result.method = "hacd";
  return result;
}

std::uint64_t CacheKey(const TriangleMesh& mesh, const DecompositionParams& params) {
  Fnv1a h;
  h.AddValue(kAlgorithmVersion);
  h.AddValue(static_cast<std::uint64_t>(mesh.vertices.size()));
  for (const Eigen::Vector3d& v : mesh.vertices) {
    for (int k = 0; k < 3; ++k) h.AddValue(v[k]);
  }
  h.AddValue(static_cast<std::uint64_t>(mesh.triangles.size()));
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) h.AddValue(static_cast<std::int32_t>(t[k]));
  }
  h.AddValue(params.concavity);
  h.AddValue(static_cast<std::int32_t>(params.max_hull_vertices));
  h.AddValue(static_cast<std::int32_t>(params.min_clusters));
  return h.value();
}

fs::path CacheFile(const std::string& cache_dir, std::uint64_t key) {
  char name[64];
  std::snprintf(name, sizeof(name), "decomposition-%016llx.bin",
                static_cast<unsigned long long>(key));
  return fs::path(cache_dir) / name;
}

template <typename T>
void Append(std::string* out, const T& value) {
  out->append(reinterpret_cast<const char*>(&value), sizeof(value));
}

std::string Serialize(std::uint64_t key, const ConvexDecomposition& d) {
  std::string out(kMagic, sizeof(kMagic));
  Append(&out, key);
  Append(&out, static_cast<std::uint32_t>(d.method.size()));
  out += d.method;
  Append(&out, static_cast<std::uint32_t>(d.hulls.size()));
  for (const Points& hull : d.hulls) {
    Append(&out, static_cast<std::uint32_t>(hull.size()));
    for (const Eigen::Vector3d& v : hull) {
      for (int k = 0; k < 3; ++k) Append(&out, v[k]);
    }
  }
  Fnv1a h;
  h.Add(out.data(), out.size());
  Append(&out, h.value());
  return out;
}

/// Reads fixed-size values from a byte string, failing (not throwing) past its end.
class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  template <typename T>
  bool Read(T* value) {
    if (bytes_.size() - pos_ < sizeof(T)) return false;
    std::memcpy(value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool ReadString(std::size_t size, std::string* out) {
    if (bytes_.size() - pos_ < size) return false;
    out->assign(bytes_, pos_, size);
    pos_ += size;
    return true;
  }
  std::size_t remaining() const { return bytes_.size() - pos_; }

 private:
  const std::string& bytes_;
  std::size_t pos_{0};
};

/// The cached decomposition, or nothing if the file is missing, truncated or corrupt.
std::optional<ConvexDecomposition> ReadCache(const fs::path& file, std::uint64_t key) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  constexpr std::size_t kChecksumSize = sizeof(std::uint64_t);
  if (bytes.size() < sizeof(kMagic) + kChecksumSize ||
      std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    return std::nullopt;
  }
  Fnv1a h;
  h.Add(bytes.data(), bytes.size() - kChecksumSize);
  std::uint64_t checksum = 0;
  std::memcpy(&checksum, bytes.data() + bytes.size() - kChecksumSize, kChecksumSize);
  if (checksum != h.value()) return std::nullopt;

  const std::string body =
      bytes.substr(sizeof(kMagic), bytes.size() - sizeof(kMagic) - kChecksumSize);
  Reader r(body);
  ConvexDecomposition d;
  std::uint64_t stored_key = 0;
  std::uint32_t method_size = 0, num_hulls = 0;
  if (!r.Read(&stored_key) || stored_key != key || !r.Read(&method_size) ||
      !r.ReadString(method_size, &d.method) || !r.Read(&num_hulls) || num_hulls > kMaxCachedCount ||
      num_hulls == 0) {
    return std::nullopt;
  }
  d.hulls.resize(num_hulls);
  for (Points& hull : d.hulls) {
    std::uint32_t n = 0;
    if (!r.Read(&n) || n > kMaxCachedCount || n == 0) return std::nullopt;
    hull.resize(n);
    for (Eigen::Vector3d& v : hull) {
      for (int k = 0; k < 3; ++k) {
        if (!r.Read(&v[k]) || !std::isfinite(v[k])) return std::nullopt;
      }
    }
  }
  if (r.remaining() != 0) return std::nullopt;
  return d;
}

/// Writes to a temporary file beside `file`, then renames it over `file` (atomic on POSIX).
void WriteCache(const std::string& cache_dir, const fs::path& file, const std::string& bytes) {
  std::error_code ec;
  fs::create_directories(cache_dir, ec);
  if (!fs::is_directory(cache_dir)) {
    throw InputError("cache_dir (" + cache_dir + ") could not be created: " + ec.message());
  }
  static std::atomic<unsigned> counter{0};
  std::ostringstream temp_name;
  temp_name << file.filename().string() << ".tmp." << ::getpid() << "."
            << std::hash<std::thread::id>{}(std::this_thread::get_id()) << "." << counter++;
  const fs::path temp = file.parent_path() / temp_name.str();
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      fs::remove(temp, ec);
      throw InputError("cache file (" + temp.string() + ") could not be written");
    }
  }
  fs::rename(temp, file, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw InputError("cache file (" + file.string() + ") could not be replaced: " + ec.message());
  }
}

std::string Env(const char* name) {
  const char* value = std::getenv(name);
  return value == nullptr ? std::string() : std::string(value);
}

}  // namespace

void DecompositionParams::ValidateOrThrow() const {
  if (!(concavity > 0) || !std::isfinite(concavity)) {
    std::ostringstream what;
    what << "concavity (" << concavity << ") must be positive and finite";
    throw InputError(what.str());
  }
  if (max_hull_vertices < 4) {
    throw InputError("max_hull_vertices (" + std::to_string(max_hull_vertices) +
                     ") must be at least 4");
  }
  if (min_clusters < 1) {
    throw InputError("min_clusters (" + std::to_string(min_clusters) + ") must be at least 1");
  }
}

ConvexDecomposition DecomposeConvex(const TriangleMesh& mesh, const DecompositionParams& params,
                                    const std::string& cache_dir) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  params.ValidateOrThrow();
  GE_DEMAND(!mesh.empty());
  const int num_vertices = static_cast<int>(mesh.vertices.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    GE_DEMAND(t.minCoeff() >= 0 && t.maxCoeff() < num_vertices);
  }

  const std::uint64_t key = CacheKey(mesh, params);
  fs::path file;
  if (!cache_dir.empty()) {
    file = CacheFile(cache_dir, key);
    if (std::optional<ConvexDecomposition> cached = ReadCache(file, key)) {
      cached->from_cache = true;
      cached->seconds = elapsed();
      return *std::move(cached);
    }
  }
  ConvexDecomposition result = Compute(mesh, params);
  if (!cache_dir.empty()) WriteCache(cache_dir, file, Serialize(key, result));
  result.seconds = elapsed();
  return result;
}

std::string DefaultCacheDir() {
  if (std::string dir = Env("GE_CACHE_DIR"); !dir.empty()) return dir;
  if (std::string xdg = Env("XDG_CACHE_HOME"); !xdg.empty() && fs::path(xdg).is_absolute()) {
    return (fs::path(xdg) / "gripper-eval").string();
  }
  if (std::string home = Env("HOME"); !home.empty()) {
    return (fs::path(home) / ".cache" / "gripper-eval").string();
  }
  std::error_code ec;
  fs::path temp = fs::temp_directory_path(ec);
  if (ec || temp.empty()) temp = "/tmp";
  return (temp / "gripper-eval-cache").string();
}

}  // namespace ge::sim
