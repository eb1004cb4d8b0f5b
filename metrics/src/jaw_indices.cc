#include "ge/metrics/jaw_indices.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ge/core/error.h"

namespace ge::metrics {
namespace {

// A cross-section's area moments in its (x, y) plane, over the boundary segments the
// triangles cut out of the plane (Green's theorem: each segment adds its own share, so the
// loops need not be assembled).
struct Section {
  double area{0};
  double first_y{0};   // integral of y dA
  double second_y{0};  // integral of y^2 dA
  double y_min{std::numeric_limits<double>::infinity()};
  double y_max{-std::numeric_limits<double>::infinity()};

  // p -> q runs counter-clockwise around the material, seen from +z.
  void Add(const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
    const double cross = p.x() * q.y() - q.x() * p.y();
    area += cross / 2;
    first_y += (p.y() + q.y()) * cross / 6;
    second_y += (p.y() * p.y() + p.y() * q.y() + q.y() * q.y()) * cross / 12;
    y_min = std::min({y_min, p.y(), q.y()});
    y_max = std::max({y_max, p.y(), q.y()});
  }
};

// The section of `mesh` by the plane z = z0. A vertex on the plane counts as below it, as
// if the plane were a hair higher, so that every loop closes.
Section Slice(const TriangleMesh& mesh, double z0) {
  Section s;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d* v[3] = {&mesh.vertices[t[0]], &mesh.vertices[t[1]],
                                   &mesh.vertices[t[2]]};
    // Around a triangle the side of the plane changes an even number of times: 0 or 2.
    Eigen::Vector2d cut[2];
    int cuts = 0;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& a = *v[k];
      const Eigen::Vector3d& b = *v[(k + 1) % 3];
      if ((a.z() > z0) == (b.z() > z0)) continue;
      const double u = (z0 - a.z()) / (b.z() - a.z());
      cut[cuts++] = (a + u * (b - a)).head<2>();
    }
    if (cuts == 0) continue;
    // The boundary runs along z x n for an outward normal n.
    const Eigen::Vector3d n = (*v[1] - *v[0]).cross(*v[2] - *v[0]);
    const Eigen::Vector2d along(-n.y(), n.x());
    if ((cut[1] - cut[0]).dot(along) >= 0) {
      s.Add(cut[0], cut[1]);
    } else {
      s.Add(cut[1], cut[0]);
    }
  }
  return s;
}

}  // namespace

JawStress CantileverStress(const TriangleMesh& jaw_J, double force, double load, int sections) {
  GE_DEMAND(!jaw_J.triangles.empty() && force >= 0 && sections >= 1);
  const Eigen::AlignedBox3d bounds = jaw_J.Bounds();
  const double base = bounds.min().z();
  const double z_load = bounds.max().z() - load;
  GE_DEMAND(load >= 0 && z_load > base);
  JawStress out;
  out.at = base;
  for (int k = 0; k < sections; ++k) {
    const double z = base + (k + 0.5) / sections * (z_load - base);
    const Section s = Slice(jaw_J, z);
    if (!(s.area > 0)) continue;
    const double y_c = s.first_y / s.area;
    const double inertia = s.second_y - s.area * y_c * y_c;
    const double fibre = std::max(s.y_max - y_c, y_c - s.y_min);
    const double stress = force * (z_load - z) * fibre / inertia;
    if (stress > out.max) {
      out.max = stress;
      out.at = z;
    }
  }
  return out;
}

double StressIndex(double stress, double limit) {
  GE_DEMAND(limit > 0);
  return std::max(0.0, 1 - stress / limit);
}

double VolumeIndex(double volume, double limit) {
  GE_DEMAND(limit > 0);
  return std::max(0.0, 1 - volume / limit);
}

JawIndices JawIndicesOf(const GripperDesign& g) {
  const TriangleMesh jaw_J = JawMesh(g);
  JawIndices out;
  out.stress = CantileverStress(jaw_J, g.max_force, g.tcp_offset);
  out.stress_index = StressIndex(out.stress.max, g.stress_limit);
  out.volume = 2 * jaw_J.SignedVolume();
  out.volume_index = VolumeIndex(out.volume, g.volume_limit);
  return out;
}

}  // namespace ge::metrics
