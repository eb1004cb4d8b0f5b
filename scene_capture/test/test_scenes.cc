#include "test_scenes.h"

#include <cmath>
#include <filesystem>
#include <limits>

#include "ge/collision/ray_caster.h"
#include "part_removal.h"

namespace ge::scene::testing {

std::string RealScanPath() {
  return GE_SOURCE_DIR "/../shared/data/clouds/pcl_table_scene_mug_stereo_textured.pcd";
}

std::string FreshDir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("ge_scene_capture_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

TriangleMesh BoxesMesh(const std::vector<PlacedBox>& boxes) {
  TriangleMesh all;
  for (const PlacedBox& box : boxes) {
    TriangleMesh mesh = MakeBoxMesh(box.size);
    mesh.Transform(box.X_WB);
    const int base = static_cast<int>(all.vertices.size());
    all.vertices.insert(all.vertices.end(), mesh.vertices.begin(), mesh.vertices.end());
    for (const Eigen::Vector3i& t : mesh.triangles) {
      all.triangles.push_back(t + Eigen::Vector3i::Constant(base));
    }
  }
  return all;
}

std::vector<float> RenderDepth(const TriangleMesh& mesh_W, const Eigen::Isometry3d& X_WC,
                               const CameraIntrinsics& k, int width, int height) {
  const collision::RayCaster caster(mesh_W);
  std::vector<float> depth(static_cast<std::size_t>(width) * height, 0.0f);
  std::vector<collision::RayHit> hits;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3d d_C =
          Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0).normalized();
      caster.CastAll(X_WC.translation(), X_WC.linear() * d_C, 0.0,
                     std::numeric_limits<double>::infinity(), &hits);
      if (!hits.empty()) depth[static_cast<std::size_t>(v) * width + u] = hits[0].t * d_C.z();
    }
  }
  return depth;
}

Eigen::Isometry3d LookDown(double height) {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();  // x along x, y along -y, z down
  X_WC.translation() = Eigen::Vector3d(0, 0, height);
  return X_WC;
}

std::vector<Eigen::Vector3d> SampleBoxSurface(const PlacedBox& box, double spacing) {
  std::vector<Eigen::Vector3d> points;
  const Eigen::Vector3d h = box.size / 2;
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    const int na = std::max(1, static_cast<int>(std::round(box.size[a] / spacing)));
    const int nb = std::max(1, static_cast<int>(std::round(box.size[b] / spacing)));
    for (const double side : {-1.0, 1.0}) {
      for (int i = 0; i <= na; ++i) {
        for (int j = 0; j <= nb; ++j) {
          Eigen::Vector3d p_B;
          p_B[axis] = side * h[axis];
          p_B[a] = -h[a] + box.size[a] * i / na;
          p_B[b] = -h[b] + box.size[b] * j / nb;
          points.push_back(box.X_WB * p_B);
        }
      }
    }
  }
  return points;
}

double DistanceToMesh(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d q = internal::ClosestPointOnTriangle(
        p, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
    best = std::min(best, (q - p).norm());
  }
  return best;
}

}  // namespace ge::scene::testing
