#include "ge/core/mass_properties.h"

#include "ge/core/error.h"

namespace ge {

MassProperties ComputeMassProperties(const TriangleMesh& mesh, double mass) {
  // Each triangle and the origin span a signed tetrahedron. For the tetrahedron with edge
  // matrix A = [a b c], the second moment about the origin is det(A) A C0 A^T with
  // C0 = [[2,1,1],[1,2,1],[1,1,2]] / 120, the unit tetrahedron's.
  Eigen::Matrix3d C0;
  C0 << 2, 1, 1, 1, 2, 1, 1, 1, 2;
  C0 /= 120.0;
  double volume = 0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second_moment = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3i& f : mesh.triangles) {
    Eigen::Matrix3d A;
    A << mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]];
    const double det = A.determinant();
    volume += det / 6.0;
    first_moment += det / 24.0 * (A.col(0) + A.col(1) + A.col(2));
    second_moment += det * A * C0 * A.transpose();
  }
  GE_DEMAND(volume > 0);
  MassProperties out;
  out.volume = volume;
  out.com = first_moment / volume;
  const double density = mass / volume;
  const Eigen::Matrix3d about_com = second_moment - volume * out.com * out.com.transpose();
  out.inertia = density * (about_com.trace() * Eigen::Matrix3d::Identity() - about_com);
  return out;
}

}  // namespace ge
