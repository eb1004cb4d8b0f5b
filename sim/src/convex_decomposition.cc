#include "ge/sim/convex_decomposition.h"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <utility>

#include "ge/core/content_cache.h"
#include "ge/core/error.h"
#include "ge/core/hash.h"
#include "hacd_clusters.h"
#include "hull_math.h"

namespace ge::sim {
namespace {

using internal::ComputeHull;
using internal::HacdClusters;
using internal::Hull;
using internal::Points;
using internal::SimplifyHull;
using internal::UsedVertices;

// Part of every cache key: bump it whenever the algorithm or a fixed HACD setting changes.
constexpr std::uint64_t kAlgorithmVersion = 1;
// Cache entry layout (native byte order; the cache is per machine): magic, key, method
// (u32 length + bytes), u32 hull count, per hull u32 n + n * 3 doubles, then FNV-1a of
// everything before it.
constexpr char kMagic[8] = {'G', 'E', 'H', 'U', 'L', 'L', 'S', '1'};
constexpr std::uint32_t kMaxCachedCount = 1u << 24;  // sanity bound on stored counts

// A mesh whose volume is within this fraction of its hull's is treated as convex.
constexpr double kConvexVolumeTolerance = 1e-3;

/// The decomposition itself, without the cache.
ConvexDecomposition Compute(const TriangleMesh& mesh, const DecompositionParams& params) {
  ConvexDecomposition result;
  const Hull hull = ComputeHull(UsedVertices(mesh));
  if (std::abs(hull.volume - mesh.SignedVolume()) <= kConvexVolumeTolerance * hull.volume) {
    result.method = "single-hull";
    result.hulls.push_back(SimplifyHull(hull, params.max_hull_vertices));
    return result;
  }
  for (const Points& cluster : HacdClusters(mesh, params)) {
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

/// The stored decomposition, or nothing if the bytes are truncated, corrupt or for another key.
std::optional<ConvexDecomposition> Deserialize(const std::string& bytes, std::uint64_t key) {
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

}  // namespace

const ParamSpec<DecompositionParams>& DecompositionParams::Spec() {
  using P = DecompositionParams;
  static const ParamSpec<P> spec{
      "",
      {NumberField(
           "concavity", &P::concavity,
           [](const P& p) { return p.concavity > 0 && std::isfinite(p.concavity); },
           "be positive and finite"),
       IntegerField(
           "max_hull_vertices", &P::max_hull_vertices,
           [](const P& p) { return p.max_hull_vertices >= 4; }, "be at least 4"),
       IntegerField(
           "min_clusters", &P::min_clusters, [](const P& p) { return p.min_clusters >= 1; },
           "be at least 1")}};
  return spec;
}

ConvexDecomposition DecomposeConvex(const TriangleMesh& mesh, const DecompositionParams& params,
                                    const std::string& cache_dir) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  GE_DEMAND(params.IsValid());
  GE_DEMAND(!mesh.empty());
  const int num_vertices = static_cast<int>(mesh.vertices.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    GE_DEMAND(t.minCoeff() >= 0 && t.maxCoeff() < num_vertices);
  }

  const ContentCache cache(cache_dir, {"", "decomposition-", ".bin"});
  const std::uint64_t key = CacheKey(mesh, params);
  if (const std::optional<std::string> bytes = cache.Read(key)) {
    if (std::optional<ConvexDecomposition> cached = Deserialize(*bytes, key)) {
      cached->from_cache = true;
      cached->seconds = elapsed();
      return *std::move(cached);
    }
  }
  ConvexDecomposition result = Compute(mesh, params);
  cache.Write(key, Serialize(key, result));
  result.seconds = elapsed();
  return result;
}

}  // namespace ge::sim
