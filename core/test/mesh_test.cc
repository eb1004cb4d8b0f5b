#include "ge/core/mesh.h"

#include "gtest/gtest.h"

namespace ge {
namespace {

TEST(MeshTest, BoxMeshHasTheBoxVolumeAreaAndOutwardNormals) {
  const TriangleMesh box = MakeBoxMesh({0.1, 0.2, 0.3});
  EXPECT_NEAR(box.SignedVolume(), 0.006, 1e-15);
  EXPECT_NEAR(box.SurfaceArea(), 2 * (0.02 + 0.03 + 0.06), 1e-15);
  for (int t = 0; t < static_cast<int>(box.triangles.size()); ++t) {
    const Eigen::Vector3i& f = box.triangles[t];
    const Eigen::Vector3d centre =
        (box.vertices[f[0]] + box.vertices[f[1]] + box.vertices[f[2]]) / 3;
    EXPECT_GT(box.Normal(t).dot(centre), 0) << "triangle " << t << " points inwards";
  }
}

TEST(MeshTest, CylinderMeshVolumeIsThePrismVolume) {
  constexpr int kSegments = 64;
  const TriangleMesh cylinder = MakeCylinderMesh(0.02, 0.1, kSegments);
  const double polygon_area = 0.5 * kSegments * 0.02 * 0.02 * std::sin(2 * M_PI / kSegments);
  EXPECT_NEAR(cylinder.SignedVolume(), polygon_area * 0.1, 1e-15);
  EXPECT_NEAR(cylinder.Bounds().min().z(), 0.0, 1e-15);
  EXPECT_NEAR(cylinder.Bounds().max().z(), 0.1, 1e-15);
}

TEST(MeshTest, TransformMovesEveryVertex) {
  TriangleMesh box = MakeBoxMesh({1, 1, 1});
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(1, 2, 3);
  box.Transform(X);
  EXPECT_TRUE(box.Bounds().center().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_NEAR(box.SignedVolume(), 1.0, 1e-12);
}

}  // namespace
}  // namespace ge
