#include "ge/sim/convex_decomposition.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ge/core/error.h"
#include "ge/core/mesh.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ge::sim {
namespace {

namespace fs = std::filesystem;
using Points = std::vector<Eigen::Vector3d>;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

/// A fresh folder per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / (std::string("ge_") + info->test_suite_name() + "_" +
                                         info->name() + "_" + std::to_string(getpid()));
    fs::remove_all(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string path() const { return path_.string(); }
  /// The files in the folder (none if it does not exist).
  std::vector<fs::path> Files() const {
    std::vector<fs::path> files;
    if (!fs::exists(path_)) return files;
    for (const auto& entry : fs::directory_iterator(path_)) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
  }

 private:
  fs::path path_;
};

std::string MeshPath(const std::string& name) {
  return (fs::path(GE_SOURCE_DIR) / ".." / "shared" / "data" / "meshes" / name)
      .lexically_normal()
      .string();
}

/// An ASCII STL: every "vertex x y z" line, identical coordinates welded, zero-area
/// (repeated-vertex) triangles dropped.
TriangleMesh LoadAsciiStl(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  TriangleMesh mesh;
  std::map<std::array<double, 3>, int> index;
  std::vector<int> corners;
  std::string word;
  while (in >> word) {
    if (word != "vertex") continue;
    std::array<double, 3> p{};
    in >> p[0] >> p[1] >> p[2];
    const auto [it, inserted] = index.emplace(p, static_cast<int>(mesh.vertices.size()));
    if (inserted) mesh.vertices.emplace_back(p[0], p[1], p[2]);
    corners.push_back(it->second);
    if (corners.size() == 3) {
      if (corners[0] != corners[1] && corners[1] != corners[2] && corners[2] != corners[0]) {
        mesh.triangles.emplace_back(corners[0], corners[1], corners[2]);
      }
      corners.clear();
    }
  }
  return mesh;
}

// The U: a 2D outline in the x-z plane (m), extruded over |y| <= kHalfDepth. A base
// x in [-3, 3] cm, z in [0, 1] cm carries two posts x in [-3, -1] and [1, 3] cm up to
// z = 4 cm; the notch between them is x in [-1, 1] cm, z in [1, 4] cm.
constexpr double kHalfDepth = 0.01;
const std::vector<Eigen::Vector2d> kOutline = {{-0.03, 0.0},  {0.03, 0.0},  {0.03, 0.04},
                                               {0.01, 0.04},  {0.01, 0.01}, {-0.01, 0.01},
                                               {-0.01, 0.04}, {-0.03, 0.04}};
// A triangulation of kOutline, counter-clockwise in (x, z).
const std::vector<Eigen::Vector3i> kOutlineTriangles = {{0, 1, 4}, {1, 2, 3}, {1, 3, 4},
                                                        {0, 4, 5}, {0, 5, 6}, {0, 6, 7}};
const Eigen::Vector3d kNotchCentre(0.0, 0.0, 0.025);

TriangleMesh MakeUMesh() {
  TriangleMesh mesh;
  const int n = static_cast<int>(kOutline.size());
  for (const double y : {-kHalfDepth, kHalfDepth}) {
    for (const Eigen::Vector2d& p : kOutline) mesh.vertices.emplace_back(p.x(), y, p.y());
  }
  // Counter-clockwise in (x, z) means a right-hand normal along -y: the back cap as is,
  // the front cap reversed, and each outline edge a quad facing away from the outline.
  for (const Eigen::Vector3i& t : kOutlineTriangles) {
    mesh.triangles.emplace_back(t[0], t[1], t[2]);
    mesh.triangles.emplace_back(n + t[0], n + t[2], n + t[1]);
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    mesh.triangles.emplace_back(i, n + i, n + j);
    mesh.triangles.emplace_back(i, n + j, j);
  }
  return mesh;
}

/// A closed tube along z: outer radius 40 mm, bore 35 mm, height 100 mm, 32 segments.
TriangleMesh MakeTubeMesh() {
  constexpr int kSegments = 32;
  constexpr double kOuter = 0.04, kInner = 0.035, kHeight = 0.1;
  TriangleMesh mesh;
  for (int i = 0; i < kSegments; ++i) {
    const double a = 2 * M_PI * i / kSegments;
    for (const double r : {kOuter, kInner}) {
      for (const double z : {0.0, kHeight}) {
        mesh.vertices.emplace_back(r * std::cos(a), r * std::sin(a), z);
      }
    }
  }
  const auto quad = [&mesh](int a, int b, int c, int d) {  // counter-clockwise from outside
    mesh.triangles.emplace_back(a, b, c);
    mesh.triangles.emplace_back(a, c, d);
  };
  for (int i = 0; i < kSegments; ++i) {
    const int o = 4 * i, p = 4 * ((i + 1) % kSegments);  // outer bottom, outer top,
    quad(o, p, p + 1, o + 1);                            // inner bottom, inner top
    quad(o + 2, o + 3, p + 3, p + 2);
    quad(o + 1, p + 1, p + 3, o + 3);
    quad(o, o + 2, p + 2, p);
  }
  return mesh;
}

bool InsideU(const Eigen::Vector3d& p) {
  if (std::abs(p.y()) > kHalfDepth || p.x() < -0.03 || p.x() > 0.03 || p.z() < 0 || p.z() > 0.04) {
    return false;
  }
  return p.z() <= 0.01 || std::abs(p.x()) >= 0.01;
}

struct TestPlane {
  Eigen::Vector3d normal;
  double offset;
};

/// The supporting planes of a small point set's hull, by brute force over triples
/// (independent of the code under test).
std::vector<TestPlane> HullPlanes(const Points& points) {
  std::vector<TestPlane> planes;
  const int n = static_cast<int>(points.size());
  double extent = 0;
  for (const Eigen::Vector3d& p : points) extent = std::max(extent, (p - points[0]).norm());
  const double eps = 1e-9 * extent;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (int k = j + 1; k < n; ++k) {
        Eigen::Vector3d normal = (points[j] - points[i]).cross(points[k] - points[i]);
        if (normal.norm() <= eps * extent) continue;
        normal.normalize();
        double lo = 0, hi = 0;
        for (const Eigen::Vector3d& p : points) {
          const double d = normal.dot(p - points[i]);
          lo = std::min(lo, d);
          hi = std::max(hi, d);
        }
        if (hi <= eps) planes.push_back({normal, normal.dot(points[i])});
        if (lo >= -eps) planes.push_back({-normal, -normal.dot(points[i])});
      }
    }
  }
  return planes;
}

bool InsideHull(const std::vector<TestPlane>& planes, const Eigen::Vector3d& p, double margin = 0) {
  if (planes.empty()) return false;  // flat or degenerate: no interior
  for (const TestPlane& plane : planes) {
    if (plane.normal.dot(p) > plane.offset - margin) return false;
  }
  return true;
}

void ExpectInsideBounds(const ConvexDecomposition& d, const TriangleMesh& mesh, double tolerance) {
  Eigen::AlignedBox3d bounds = mesh.Bounds();
  bounds.min().array() -= tolerance;
  bounds.max().array() += tolerance;
  for (const Points& hull : d.hulls) {
    for (const Eigen::Vector3d& v : hull) EXPECT_TRUE(bounds.contains(v)) << v.transpose();
  }
}

int TotalVertices(const ConvexDecomposition& d) {
  int total = 0;
  for (const Points& hull : d.hulls) total += static_cast<int>(hull.size());
  return total;
}

TEST(DecompositionParamsTest, DefaultsValidate) {
  EXPECT_NO_THROW(DecompositionParams{}.ValidateOrThrow());
  EXPECT_TRUE(DecompositionParams{}.IsValid());
}

TEST(DecompositionParamsTest, RejectsNonPositiveConcavity) {
  DecompositionParams params;
  params.concavity = -0.001;
  EXPECT_THAT([&] { params.ValidateOrThrow(); },
              ThrowsMessage<InputError>(HasSubstr("concavity (-0.001) must be positive")));
  params.concavity = 0;
  EXPECT_THAT([&] { params.ValidateOrThrow(); },
              ThrowsMessage<InputError>(HasSubstr("concavity (0) must be positive")));
  EXPECT_FALSE(params.IsValid());
  params.concavity = std::numeric_limits<double>::infinity();
  EXPECT_THAT([&] { params.ValidateOrThrow(); },
              ThrowsMessage<InputError>(HasSubstr("concavity (inf) must be positive and finite")));
  EXPECT_FALSE(params.IsValid());
}

TEST(DecompositionParamsTest, RejectsTooFewHullVertices) {
  DecompositionParams params;
  params.max_hull_vertices = 3;
  EXPECT_THAT([&] { params.ValidateOrThrow(); },
              ThrowsMessage<InputError>(HasSubstr("max_hull_vertices (3) must be at least 4")));
  EXPECT_FALSE(params.IsValid());
  params.max_hull_vertices = 4;
  EXPECT_TRUE(params.IsValid());
}

TEST(DecompositionParamsTest, RejectsZeroMinClusters) {
  DecompositionParams params;
  params.min_clusters = 0;
  EXPECT_THAT([&] { params.ValidateOrThrow(); },
              ThrowsMessage<InputError>(HasSubstr("min_clusters (0) must be at least 1")));
  EXPECT_FALSE(params.IsValid());
}

TEST(DecomposeConvexDeathTest, DemandsValidParams) {
  DecompositionParams params;
  params.max_hull_vertices = 2;
  EXPECT_DEATH(DecomposeConvex(MakeBoxMesh(Eigen::Vector3d::Ones()), params, ""),
               "internal invariant failed: params.IsValid\\(\\)");
}

TEST(DecomposeConvexTest, BoxIsOneHullOfItsCorners) {
  const TriangleMesh box = MakeBoxMesh(Eigen::Vector3d(0.04, 0.06, 0.02));
  const ConvexDecomposition d = DecomposeConvex(box, DecompositionParams{}, "");
  EXPECT_EQ(d.method, "single-hull");
  EXPECT_FALSE(d.from_cache);
  ASSERT_EQ(d.hulls.size(), 1u);
  Points corners = d.hulls[0];
  Points expected = box.vertices;
  const auto less = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::sort(corners.begin(), corners.end(), less);
  std::sort(expected.begin(), expected.end(), less);
  EXPECT_EQ(corners, expected);  // exact input coordinates
}

TEST(DecomposeConvexTest, FineCylinderIsOneSimplifiedHull) {
  const TriangleMesh cylinder = MakeCylinderMesh(0.03, 0.1, 200);  // 402 vertices
  DecompositionParams params;
  params.max_hull_vertices = 48;
  const ConvexDecomposition d = DecomposeConvex(cylinder, params, "");
  EXPECT_EQ(d.method, "single-hull");
  ASSERT_EQ(d.hulls.size(), 1u);
  EXPECT_LE(d.hulls[0].size(), 48u);
  EXPECT_GE(d.hulls[0].size(), 40u);
  // Every kept point is a rim vertex, and both rims are represented.
  int bottom = 0, top = 0;
  for (const Eigen::Vector3d& v : d.hulls[0]) {
    EXPECT_NEAR(std::hypot(v.x(), v.y()), 0.03, 1e-12);
    (v.z() == 0 ? bottom : top) += 1;
  }
  EXPECT_GE(bottom, 16);
  EXPECT_GE(top, 16);
}

TEST(DecomposeConvexTest, USplitsAroundItsNotch) {
  const TriangleMesh u = MakeUMesh();
  const double mesh_volume = (0.06 * 0.01 + 2 * 0.02 * 0.03) * 2 * kHalfDepth;
  ASSERT_NEAR(u.SignedVolume(), mesh_volume, 1e-12);  // closed and outward-wound

  const ConvexDecomposition d = DecomposeConvex(u, DecompositionParams{}, "");
  EXPECT_EQ(d.method, "hacd");
  EXPECT_GE(d.hulls.size(), 2u);
  std::vector<std::vector<TestPlane>> planes;
  for (const Points& hull : d.hulls) planes.push_back(HullPlanes(hull));
  for (const auto& p : planes) EXPECT_FALSE(InsideHull(p, kNotchCentre));

  // Union of the hulls against the mesh, on a grid of cell centres over the bounds.
  const Eigen::AlignedBox3d bounds = u.Bounds();
  constexpr int kCells = 40;
  int in_mesh = 0, in_union = 0, in_both = 0;
  for (int i = 0; i < kCells; ++i) {
    for (int j = 0; j < kCells; ++j) {
      for (int k = 0; k < kCells; ++k) {
        const Eigen::Vector3d f((i + 0.5) / kCells, (j + 0.5) / kCells, (k + 0.5) / kCells);
        const Eigen::Vector3d p = bounds.min() + f.cwiseProduct(bounds.sizes());
        const bool mesh_hit = InsideU(p);
        const bool union_hit = std::any_of(planes.begin(), planes.end(),
                                           [&](const auto& h) { return InsideHull(h, p); });
        in_mesh += mesh_hit;
        in_union += union_hit;
        in_both += mesh_hit && union_hit;
      }
    }
  }
  EXPECT_NEAR(static_cast<double>(in_union) / in_mesh, 1.0, 0.25);
  EXPECT_GE(static_cast<double>(in_both) / in_mesh, 0.75);
}

TEST(DecomposeConvexTest, TubeKeepsItsBoreOpen) {
  const TriangleMesh tube = MakeTubeMesh();
  ASSERT_NEAR(tube.SignedVolume(), M_PI * (0.04 * 0.04 - 0.035 * 0.035) * 0.1, 1e-5);
  const ConvexDecomposition d = DecomposeConvex(tube, DecompositionParams{}, "");
  EXPECT_EQ(d.method, "hacd");
  EXPECT_GE(d.hulls.size(), 8u);  // 2 mm of concavity allows a few of the 32 segments each
  for (const Points& hull : d.hulls) {
    const std::vector<TestPlane> planes = HullPlanes(hull);
    for (const double z : {0.01, 0.05, 0.09}) {
      EXPECT_FALSE(InsideHull(planes, Eigen::Vector3d(0, 0, z)));
      EXPECT_FALSE(InsideHull(planes, Eigen::Vector3d(0.03, 0, z)));  // 5 mm inside the bore
    }
  }
}

TEST(DecomposeConvexTest, FallsBackToOneHullWhenHacdGivesNothing) {
  // Only repeated-index triangles: not convex by the volume test (0 against the hull's),
  // and nothing HACD can use.
  TriangleMesh mesh = MakeBoxMesh(Eigen::Vector3d(0.02, 0.02, 0.02));
  for (Eigen::Vector3i& t : mesh.triangles) t[2] = t[1];
  const ConvexDecomposition d = DecomposeConvex(mesh, DecompositionParams{}, "");
  EXPECT_EQ(d.method, "single-hull (hacd failed)");
  ASSERT_EQ(d.hulls.size(), 1u);
  EXPECT_EQ(d.hulls[0].size(), 8u);
}

// Every hull within 1 mm of the mesh's bounds; a second call comes from the cache with the
// same hulls. Records the figures for the test report.
void ExpectBoundedAndCached(const ConvexDecomposition& first, const TriangleMesh& mesh,
                            const DecompositionParams& params, const TempDir& dir) {
  ExpectInsideBounds(first, mesh, 0.001);
  const ConvexDecomposition cached = DecomposeConvex(mesh, params, dir.path());
  EXPECT_TRUE(cached.from_cache);
  EXPECT_EQ(cached.hulls, first.hulls);
  ::testing::Test::RecordProperty("hulls", static_cast<int>(first.hulls.size()));
  ::testing::Test::RecordProperty("vertices", TotalVertices(first));
  ::testing::Test::RecordProperty("first_call_ms", static_cast<int>(1000 * first.seconds));
  ::testing::Test::RecordProperty("cached_call_us", static_cast<int>(1e6 * cached.seconds));
}

TEST(DecomposeConvexTest, RotorCapHullsStayInBoundsUnderTheVertexLimit) {
  const TriangleMesh cap = LoadAsciiStl(MeshPath("rotorcap.stl"));
  ASSERT_EQ(cap.triangles.size(), 684u);
  const TempDir dir;
  const DecompositionParams params;
  const ConvexDecomposition first = DecomposeConvex(cap, params, dir.path());
  EXPECT_EQ(first.method, "hacd");
  EXPECT_FALSE(first.from_cache);
  ASSERT_GE(first.hulls.size(), 1u);
  for (const Points& hull : first.hulls) {
    EXPECT_GE(hull.size(), 3u);
    EXPECT_LE(static_cast<int>(hull.size()), params.max_hull_vertices);
  }
  ExpectBoundedAndCached(first, cap, params, dir);
}

TEST(DecomposeConvexTest, OpenDoltMeshDecomposes) {
  // Open along a slit; HACD does not need a closed surface.
  const TriangleMesh dolt = LoadAsciiStl(MeshPath("dolt_tthing.stl"));
  ASSERT_EQ(dolt.triangles.size(), 1000u);
  const TempDir dir;
  const DecompositionParams params;
  const ConvexDecomposition first = DecomposeConvex(dolt, params, dir.path());
  EXPECT_EQ(first.method, "hacd");
  ASSERT_GE(first.hulls.size(), 2u);
  for (const Points& hull : first.hulls) {
    EXPECT_LE(static_cast<int>(hull.size()), params.max_hull_vertices);
  }
  ExpectBoundedAndCached(first, dolt, params, dir);
}

TEST(DecomposeConvexTest, IsDeterministicWithoutCache) {
  const TriangleMesh dolt = LoadAsciiStl(MeshPath("dolt_tthing.stl"));
  const ConvexDecomposition a = DecomposeConvex(dolt, DecompositionParams{}, "");
  const ConvexDecomposition b = DecomposeConvex(dolt, DecompositionParams{}, "");
  EXPECT_FALSE(a.from_cache);
  EXPECT_FALSE(b.from_cache);
  EXPECT_EQ(a.method, b.method);
  EXPECT_EQ(a.hulls, b.hulls);  // bit for bit
}

TEST(DecomposeConvexTest, SecondCallComesFromCache) {
  const TempDir dir;
  const std::string cache = dir.path() + "/nested/cache";  // created on demand
  const TriangleMesh u = MakeUMesh();
  const ConvexDecomposition first = DecomposeConvex(u, DecompositionParams{}, cache);
  EXPECT_FALSE(first.from_cache);
  ASSERT_TRUE(fs::is_directory(cache));
  const ConvexDecomposition second = DecomposeConvex(u, DecompositionParams{}, cache);
  EXPECT_TRUE(second.from_cache);
  EXPECT_EQ(second.method, first.method);
  EXPECT_EQ(second.hulls, first.hulls);
  // Only the final file is left, no temporaries.
  EXPECT_EQ(std::distance(fs::directory_iterator(cache), fs::directory_iterator()), 1);
}

TEST(DecomposeConvexTest, ChangedMeshOrParamsUseAnotherCacheFile) {
  const TempDir dir;
  const TriangleMesh u = MakeUMesh();
  DecompositionParams params;
  DecomposeConvex(u, params, dir.path());
  ASSERT_EQ(dir.Files().size(), 1u);
  params.concavity = 0.004;
  const ConvexDecomposition other = DecomposeConvex(u, params, dir.path());
  EXPECT_FALSE(other.from_cache);
  EXPECT_EQ(dir.Files().size(), 2u);
  TriangleMesh moved = u;
  moved.vertices[3].x() += 1e-12;  // exact data: any bit changes the key
  EXPECT_FALSE(DecomposeConvex(moved, params, dir.path()).from_cache);
  EXPECT_EQ(dir.Files().size(), 3u);
  EXPECT_TRUE(DecomposeConvex(u, params, dir.path()).from_cache);
}

TEST(DecomposeConvexTest, CorruptOrTruncatedCacheFileIsIgnoredAndRewritten) {
  const TempDir dir;
  const TriangleMesh u = MakeUMesh();
  const ConvexDecomposition first = DecomposeConvex(u, DecompositionParams{}, dir.path());
  ASSERT_EQ(dir.Files().size(), 1u);
  const fs::path file = dir.Files()[0];
  const auto original_size = fs::file_size(file);

  // One flipped byte in the middle.
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(static_cast<std::streamoff>(original_size / 2));
    const char c = static_cast<char>(f.get());
    f.seekp(static_cast<std::streamoff>(original_size / 2));
    f.put(static_cast<char>(c ^ 0x5a));
  }
  const ConvexDecomposition after_flip = DecomposeConvex(u, DecompositionParams{}, dir.path());
  EXPECT_FALSE(after_flip.from_cache);
  EXPECT_EQ(after_flip.hulls, first.hulls);
  EXPECT_TRUE(DecomposeConvex(u, DecompositionParams{}, dir.path()).from_cache);  // rewritten

  // Truncated, then garbage, then empty.
  for (const std::string& content :
       {std::string("GEHULLS1"), std::string(37, 'x'), std::string()}) {
    std::ofstream(file, std::ios::binary | std::ios::trunc) << content;
    const ConvexDecomposition again = DecomposeConvex(u, DecompositionParams{}, dir.path());
    EXPECT_FALSE(again.from_cache);
    EXPECT_EQ(again.hulls, first.hulls);
    EXPECT_EQ(fs::file_size(file), original_size);
  }
  fs::resize_file(file, original_size - 5);
  EXPECT_FALSE(DecomposeConvex(u, DecompositionParams{}, dir.path()).from_cache);
  EXPECT_TRUE(DecomposeConvex(u, DecompositionParams{}, dir.path()).from_cache);
}

TEST(DecomposeConvexTest, ConcurrentCallsShareOneCacheFile) {
  const TempDir dir;
  const TriangleMesh u = MakeUMesh();
  const ConvexDecomposition expected = DecomposeConvex(u, DecompositionParams{}, "");
  std::vector<ConvexDecomposition> results(4);
  std::vector<std::thread> threads;
  for (ConvexDecomposition& r : results) {
    threads.emplace_back([&] { r = DecomposeConvex(u, DecompositionParams{}, dir.path()); });
  }
  for (std::thread& t : threads) t.join();
  for (const ConvexDecomposition& r : results) EXPECT_EQ(r.hulls, expected.hulls);
  EXPECT_EQ(dir.Files().size(), 1u);
  EXPECT_TRUE(DecomposeConvex(u, DecompositionParams{}, dir.path()).from_cache);
}

TEST(DecomposeConvexTest, UnwritableCacheDirThrows) {
  const TempDir dir;
  fs::create_directories(dir.path());
  const std::string blocker = dir.path() + "/file";
  std::ofstream(blocker) << "not a folder";
  EXPECT_THAT([&] { DecomposeConvex(MakeBoxMesh(Eigen::Vector3d::Ones()), {}, blocker); },
              ThrowsMessage<InputError>(HasSubstr("cache_dir (" + blocker + ")")));
}

}  // namespace
}  // namespace ge::sim
