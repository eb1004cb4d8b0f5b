// How well the convex decomposition fits each reference part under HACD's settings: pieces,
// hull vertices, the volume the hulls add outside the mesh and miss inside it (Monte Carlo,
// 400 000 points, fixed seed), the farthest any added volume lies from the mesh's surface,
// and HACD's time. Decompositions are cached like the tool's, so a second run is quick.
//   build/bench/ge_bench_decomposition

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "ge/core/content_cache.h"
#include "ge/core/object_model.h"
#include "ge/core/random.h"
#include "ge/sim/convex_decomposition.h"
#include "hull_math.h"

namespace {

using ge::sim::internal::Hull;

// Inside a closed mesh: a ray along a slightly skewed +x crosses it an odd number of times.
bool InsideMesh(const ge::TriangleMesh& mesh, const Eigen::Vector3d& p, Eigen::Vector3d d) {
  d.normalize();
  int crossings = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d e1 = mesh.vertices[t[1]] - a, e2 = mesh.vertices[t[2]] - a;
    const Eigen::Vector3d h = d.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-15) continue;
    const Eigen::Vector3d s = p - a;
    const double u = s.dot(h) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    crossings += e2.dot(q) / det > 0;
  }
  return crossings % 2 == 1;
}

bool InsideHull(const Hull& hull, const Eigen::Vector3d& p) {
  for (const auto& f : hull.faces) {
    if (f.normal.dot(p) > f.offset) return false;
  }
  return !hull.faces.empty();
}

double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
  const Eigen::Vector3d q = p - n.dot(p - a) * n;
  const auto inside_edge = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    return (v - u).cross(q - u).dot(n) >= 0;
  };
  if (inside_edge(a, b) && inside_edge(b, c) && inside_edge(c, a)) return (p - q).norm();
  const auto segment = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    const double t = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
    return (p - (u + t * (v - u))).norm();
  };
  return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

double SurfaceDistance(const ge::TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : mesh.triangles) {
    best = std::min(best, PointTriangleDistance(p, mesh.vertices[t[0]], mesh.vertices[t[1]],
                                                mesh.vertices[t[2]]));
  }
  return best;
}

void Measure(const char* name, const ge::TriangleMesh& mesh, double concavity, int max_vertices,
             const std::vector<Eigen::Vector3d>& points, const std::vector<bool>& in_mesh,
             double box_volume) {
  ge::sim::DecompositionParams params;
  params.concavity = concavity;
  params.max_hull_vertices = max_vertices;
  const ge::sim::ConvexDecomposition d =
      ge::sim::DecomposeConvex(mesh, params, ge::DefaultCacheDir());
  std::vector<Hull> hulls;
  std::size_t vertices = 0;
  for (const auto& h : d.hulls) {
    hulls.push_back(ge::sim::internal::ComputeHull(h));
    vertices += h.size();
  }
  std::size_t added = 0, missed = 0;
  double deviation = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const bool in_hulls = std::any_of(hulls.begin(), hulls.end(),
                                      [&](const Hull& h) { return InsideHull(h, points[i]); });
    if (in_hulls && !in_mesh[i]) {
      ++added;
      deviation = std::max(deviation, SurfaceDistance(mesh, points[i]));
    }
    missed += !in_hulls && in_mesh[i];
  }
  const double per_point = box_volume / static_cast<double>(points.size());
  const double volume = mesh.SignedVolume();
  std::printf("%-12s %6.1f %5d %6zu %8zu %8.2f%% %8.2f%% %7.2f %8.2f%s\n", name, 1e3 * concavity,
              max_vertices, d.hulls.size(), vertices, 100 * added * per_point / volume,
              100 * missed * per_point / volume, 1e3 * deviation, d.seconds,
              d.from_cache ? " (cached)" : "");
}

}  // namespace

int main() {
  const std::string data = std::string(GE_SOURCE_DIR) + "/data/objects/";
  std::printf("%-12s %6s %5s %6s %8s %9s %9s %7s %8s\n", "part", "conc", "verts", "pieces",
              "vertices", "added", "missed", "dev mm", "hacd s");
  for (const char* part : {"rotorcap", "dolt_tthing"}) {
    const ge::ObjectModel object = ge::LoadObjectFile(data + part + ".yaml");
    const ge::TriangleMesh& mesh = object.mesh;
    Eigen::AlignedBox3d box;
    for (const auto& v : mesh.vertices) box.extend(v);
    box.min().array() -= 0.002;
    box.max().array() += 0.002;
    ge::Rng rng(7, 0);
    std::vector<Eigen::Vector3d> points(400000);
    std::vector<bool> in_mesh(points.size());
    std::size_t ambiguous = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      for (int k = 0; k < 3; ++k) points[i][k] = box.min()[k] + rng.Uniform() * box.sizes()[k];
      const int votes = InsideMesh(mesh, points[i], {1, 1e-3, 2e-3}) +
                        InsideMesh(mesh, points[i], {2e-3, 1, 1e-3}) +
                        InsideMesh(mesh, points[i], {1e-3, 2e-3, 1});
      in_mesh[i] = votes >= 2;
      ambiguous += votes == 1 || votes == 2;
    }
    std::printf("%s: %zu of %zu points inside by some rays and outside by others\n", part,
                ambiguous, points.size());
    for (const double concavity : {0.001, 0.002, 0.004, 0.008}) {
      for (const int max_vertices : {64, 32, 16}) {
        Measure(part, mesh, concavity, max_vertices, points, in_mesh, box.volume());
      }
    }
  }
  return 0;
}
