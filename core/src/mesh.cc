#include "ge/core/mesh.h"

#include <cmath>

namespace ge {

Eigen::Vector3d TriangleMesh::Normal(int t) const {
  const Eigen::Vector3i& f = triangles[t];
  const Eigen::Vector3d n =
      (vertices[f[1]] - vertices[f[0]]).cross(vertices[f[2]] - vertices[f[0]]);
  return n.normalized();
}

double TriangleMesh::Area(int t) const {
  const Eigen::Vector3i& f = triangles[t];
  return 0.5 * (vertices[f[1]] - vertices[f[0]]).cross(vertices[f[2]] - vertices[f[0]]).norm();
}

double TriangleMesh::SurfaceArea() const {
  double area = 0;
  for (int t = 0; t < static_cast<int>(triangles.size()); ++t) area += Area(t);
  return area;
}

double TriangleMesh::SignedVolume() const {
  double six_v = 0;
  for (const Eigen::Vector3i& f : triangles) {
    six_v += vertices[f[0]].dot(vertices[f[1]].cross(vertices[f[2]]));
  }
  return six_v / 6.0;
}

Eigen::AlignedBox3d TriangleMesh::Bounds() const {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : vertices) box.extend(v);
  return box;
}

void TriangleMesh::Transform(const Eigen::Isometry3d& X) {
  for (Eigen::Vector3d& v : vertices) v = X * v;
}

void TriangleMesh::Append(const TriangleMesh& other, const Eigen::Isometry3d& X) {
  const Eigen::Vector3i base = Eigen::Vector3i::Constant(static_cast<int>(vertices.size()));
  for (const Eigen::Vector3d& v : other.vertices) vertices.push_back(X * v);
  for (const Eigen::Vector3i& t : other.triangles) triangles.push_back(t + base);
}

}  // namespace ge

namespace ge {

TriangleMesh MakeBoxMesh(const Eigen::Vector3d& size) {
  TriangleMesh mesh;
  const Eigen::Vector3d h = 0.5 * size;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                               (i & 4) ? h.z() : -h.z());
  }
  // Two triangles per face, wound counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : faces) {
    mesh.triangles.emplace_back(q[0], q[1], q[2]);
    mesh.triangles.emplace_back(q[0], q[2], q[3]);
  }
  return mesh;
}

TriangleMesh MakeCylinderMesh(double radius, double height, int segments) {
  TriangleMesh mesh;
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * M_PI * i / segments;
    const Eigen::Vector2d p(radius * std::cos(a), radius * std::sin(a));
    mesh.vertices.emplace_back(p.x(), p.y(), 0.0);
    mesh.vertices.emplace_back(p.x(), p.y(), height);
  }
  const int bottom = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0, 0, 0);
  mesh.vertices.emplace_back(0, 0, height);
  const int top = bottom + 1;
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    const int b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * j, t1 = 2 * j + 1;
    mesh.triangles.emplace_back(b0, b1, t1);
    mesh.triangles.emplace_back(b0, t1, t0);
    mesh.triangles.emplace_back(bottom, b1, b0);
    mesh.triangles.emplace_back(top, t0, t1);
  }
  return mesh;
}

}  // namespace ge
