#include "hull_math.h"

#include <LinearMath/btConvexHullComputer.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "ge/core/error.h"

namespace ge::sim::internal {
namespace {

/// How far p lies outside the hull's face planes (<= 0 inside).
double OutsideDistance(const Hull& hull, const Eigen::Vector3d& p) {
  double distance = -std::numeric_limits<double>::infinity();
  for (const HullFace& face : hull.faces) {
    distance = std::max(distance, face.normal.dot(p) - face.offset);
  }
  return distance;
}

}  // namespace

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

}  // namespace ge::sim::internal
