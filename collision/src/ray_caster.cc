#include "ge/collision/ray_caster.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace ge::collision {
namespace {

constexpr int kLeafSize = 4;

// Moeller-Trumbore; returns the distance or a negative number when the ray misses.
double IntersectTriangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                         const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-18) return -1;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) * inv;
  if (u < 0 || u > 1) return -1;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0 || u + v > 1) return -1;
  return e2.dot(q) * inv;
}

// Slab test: does the ray enter the box before t_max and leave it after t_min?
bool HitsBox(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& o, const Eigen::Vector3d& inv_d,
             double t_min, double t_max) {
  for (int k = 0; k < 3; ++k) {
    double t0 = (box.min()[k] - o[k]) * inv_d[k];
    double t1 = (box.max()[k] - o[k]) * inv_d[k];
    if (t0 > t1) std::swap(t0, t1);
    t_min = std::max(t_min, t0);
    t_max = std::min(t_max, t1);
    if (t_max < t_min) return false;
  }
  return true;
}

}  // namespace

RayCaster::RayCaster(const TriangleMesh& mesh) : mesh_(mesh) {
  order_.resize(mesh_.triangles.size());
  std::iota(order_.begin(), order_.end(), 0);
  nodes_.reserve(2 * order_.size() / kLeafSize + 2);
  if (!order_.empty()) Build(0, static_cast<int>(order_.size()));
}

int RayCaster::Build(int begin, int end) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::AlignedBox3d box, centres;
  for (int i = begin; i < end; ++i) {
    const Eigen::Vector3i& f = mesh_.triangles[order_[i]];
    for (int k = 0; k < 3; ++k) box.extend(mesh_.vertices[f[k]]);
    centres.extend((mesh_.vertices[f[0]] + mesh_.vertices[f[1]] + mesh_.vertices[f[2]]) / 3);
  }
  nodes_[index].box = box;
  if (end - begin <= kLeafSize) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  // Median split along the longest axis of the triangle centres.
  int axis = 0;
  centres.sizes().maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int a, int b) {
                     const auto& fa = mesh_.triangles[a];
                     const auto& fb = mesh_.triangles[b];
                     return mesh_.vertices[fa[0]][axis] + mesh_.vertices[fa[1]][axis] +
                                mesh_.vertices[fa[2]][axis] <
                            mesh_.vertices[fb[0]][axis] + mesh_.vertices[fb[1]][axis] +
                                mesh_.vertices[fb[2]][axis];
                   });
  Build(begin, mid);  // the left child is always index + 1
  const int right = Build(mid, end);
  nodes_[index].first = right;
  return index;
}

void RayCaster::CastAll(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                        double t_min, double t_max, std::vector<RayHit>* hits) const {
  hits->clear();
  if (nodes_.empty()) return;
  const Eigen::Vector3d inv_d = direction.cwiseInverse();
  int stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!HitsBox(node.box, origin, inv_d, t_min, t_max)) continue;
    if (node.count == 0) {
      stack[top++] = static_cast<int>(&node - nodes_.data()) + 1;
      stack[top++] = node.first;
      continue;
    }
    for (int i = node.first; i < node.first + node.count; ++i) {
      const Eigen::Vector3i& f = mesh_.triangles[order_[i]];
      const double t = IntersectTriangle(origin, direction, mesh_.vertices[f[0]],
                                         mesh_.vertices[f[1]], mesh_.vertices[f[2]]);
      if (t > t_min && t < t_max) hits->push_back({t, order_[i]});
    }
  }
  std::sort(hits->begin(), hits->end(), [](const RayHit& a, const RayHit& b) { return a.t < b.t; });
}

bool RayCaster::Contains(const Eigen::Vector3d& p) const {
  if (nodes_.empty() || !nodes_[0].box.contains(p)) return false;
  // An irrational-looking direction makes passing exactly through an edge unlikely.
  const Eigen::Vector3d d = Eigen::Vector3d(0.5773, 0.5774, 0.5773503).normalized();
  std::vector<RayHit> hits;
  CastAll(p, d, 0.0, std::numeric_limits<double>::infinity(), &hits);
  return hits.size() % 2 == 1;
}

}  // namespace ge::collision
