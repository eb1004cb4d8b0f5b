#include "hacd_clusters.h"

// HACD's headers trip -Wdeprecated-copy; keep -Werror builds working without SYSTEM includes.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-copy"
#include <HACD/hacdHACD.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cstddef>
#include <exception>
#include <mutex>
#include <utility>

namespace ge::sim::internal {
namespace {

// HACD maps the mesh's bounding-box diagonal to 2 * kHacdScale units (NormalizeData).
constexpr double kHacdScale = 1000.0;
// HACD's own defaults, in its normalised units: components closer than this are linked
// (30 units = 1.5 % of the diagonal), and the weight of compactness in the merge cost.
constexpr double kHacdConnectDistance = 30.0;
constexpr double kHacdCompactnessWeight = 0.1;
// HACD has global state (gCancelRequest): one decomposition at a time per process.
std::mutex g_hacd_mutex;

}  // namespace

std::vector<Points> HacdClusters(const TriangleMesh& mesh, const DecompositionParams& params) {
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

}  // namespace ge::sim::internal
