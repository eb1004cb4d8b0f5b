#include "register_mesh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "ge/core/object_model.h"
#include "ge/core/random.h"
#include "ge/scene_capture/scene_capture.h"
#include "part_removal.h"
#include "pcl_stages.h"
#include "test_scenes.h"

namespace ge::scene {
namespace {

using internal::Points;

constexpr double kDegree = M_PI / 180;

const ObjectModel& Dolt() {
  static const ObjectModel dolt =
      LoadObjectFile(std::string(GE_SOURCE_DIR) + "/data/objects/dolt_tthing.yaml");
  return dolt;
}

// How far the centre of mass of `mesh`, turned by R, stands above its lowest vertex (m).
double ComHeight(const ObjectModel& part, const Eigen::Matrix3d& R) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& v : part.mesh.vertices) lowest = std::min(lowest, (R * v).z());
  return (R * part.mass_properties.com).z() - lowest;
}

// The orientation a part let down at R settles in: tilts that lower its centre of mass,
// finer and finer.
Eigen::Matrix3d Settle(const ObjectModel& part, Eigen::Matrix3d R) {
  for (double step = 8 * kDegree; step > 0.05 * kDegree; step /= 2) {
    for (bool lowered = true; lowered;) {
      lowered = false;
      for (const Eigen::Vector3d axis : {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()}) {
        for (const double sign : {-1.0, 1.0}) {
          const Eigen::Matrix3d tilted = Eigen::AngleAxisd(sign * step, axis) * R;
          if (ComHeight(part, tilted) < ComHeight(part, R) - 1e-9) R = tilted, lowered = true;
        }
      }
    }
  }
  return R;
}

// The part's stable resting orientations: settled from each face of its box down, distinct,
// and still lowest against tilts of 5 degrees every way (not a knife-edge balance).
std::vector<Eigen::Matrix3d> RestingOrientations(const ObjectModel& part) {
  std::vector<Eigen::Matrix3d> rests;
  for (const Eigen::Matrix3d& start :
       {Eigen::Matrix3d(Eigen::AngleAxisd(0, Eigen::Vector3d::UnitX())),
        Eigen::Matrix3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())),
        Eigen::Matrix3d(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX())),
        Eigen::Matrix3d(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX())),
        Eigen::Matrix3d(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY())),
        Eigen::Matrix3d(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()))}) {
    const Eigen::Matrix3d R = Settle(part, start);
    const Eigen::Vector3d down_M = R.transpose() * -Eigen::Vector3d::UnitZ();
    bool seen = false;
    for (const Eigen::Matrix3d& rest : rests) {
      seen |= down_M.dot(rest.transpose() * -Eigen::Vector3d::UnitZ()) > std::cos(5 * kDegree);
    }
    bool stable = true;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d axis(std::cos(k * M_PI / 4), std::sin(k * M_PI / 4), 0);
      stable &= ComHeight(part, Eigen::AngleAxisd(5 * kDegree, axis) * R) > ComHeight(part, R);
    }
    if (!seen && stable) rests.push_back(R);
  }
  return rests;
}

// The half-turn about the T's stem (x) that maps the Dolt onto itself, to within 0.9 mm RMS:
// its scans cannot tell X_WM from X_WM * S. Refined from the turn about the centre of mass
// by ICP of the turned vertices onto the mesh.
Eigen::Isometry3d HalfTurn(const ObjectModel& part) {
  const Eigen::Vector3d com = part.mass_properties.com;
  Eigen::Isometry3d S = Eigen::Translation3d(com) *
                        Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) *
                        Eigen::Translation3d(-com);
  const TriangleMesh& mesh = part.mesh;
  const int n = static_cast<int>(mesh.vertices.size() + 3) / 4;
  for (int iteration = 0; iteration < 8; ++iteration) {
    Eigen::Matrix3Xd from(3, n), to(3, n);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p = S * mesh.vertices[4 * i];
      Eigen::Vector3d closest = p;
      double best = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3i& t : mesh.triangles) {
        const Eigen::Vector3d q = internal::ClosestPointOnTriangle(
            p, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
        if ((q - p).squaredNorm() < best) best = (q - p).squaredNorm(), closest = q;
      }
      from.col(i) = mesh.vertices[4 * i];
      to.col(i) = closest;
    }
    S.matrix() = Eigen::umeyama(from, to, /*with_scaling=*/false);
  }
  return S;
}

// A camera `distance` (m) from `target`, tilted `from_vertical` (rad) off looking straight
// down, from the side given by `azimuth` (rad about z); x right, y down, z forward.
Eigen::Isometry3d LookAt(const Eigen::Vector3d& target, double distance, double from_vertical,
                         double azimuth) {
  const Eigen::Vector3d back(std::sin(from_vertical) * std::cos(azimuth),
                             std::sin(from_vertical) * std::sin(azimuth), std::cos(from_vertical));
  const Eigen::Vector3d z = -back;
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear().col(0) = x;
  X_WC.linear().col(1) = z.cross(x);
  X_WC.linear().col(2) = z;
  X_WC.translation() = target + distance * back;
  return X_WC;
}

constexpr int kWidth = 640, kHeight = 480;
const CameraIntrinsics kKinect{525, 525, 320, 240};

// A Kinect-like scan of `mesh_W` lying on a floor at z = 0, as RegisterMesh takes it: depth
// noise of 1.5 mm at 1 m (growing as depth squared), pixels seen more than 75 degrees off
// their surface's normal and 5% of the rest dropped; points above 1 cm, 5 mm voxels.
Points Scan(const TriangleMesh& mesh_W, const Eigen::Isometry3d& X_WC, std::uint64_t seed) {
  // Only the window round the part is rendered: the floor's own points go anyway.
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  Eigen::AlignedBox2d window;
  for (const Eigen::Vector3d& v_W : mesh_W.vertices) {
    const Eigen::Vector3d v = X_CW * v_W;
    window.extend(Eigen::Vector2d(kKinect.fx * v.x() / v.z() + kKinect.cx,
                                  kKinect.fy * v.y() / v.z() + kKinect.cy));
  }
  const int u0 = std::max(0, static_cast<int>(window.min().x()) - 4);
  const int v0 = std::max(0, static_cast<int>(window.min().y()) - 4);
  const int w = std::min(kWidth, static_cast<int>(window.max().x()) + 5) - u0;
  const int h = std::min(kHeight, static_cast<int>(window.max().y()) + 5) - v0;
  if (w <= 1 || h <= 1) return {};
  const CameraIntrinsics k{kKinect.fx, kKinect.fy, kKinect.cx - u0, kKinect.cy - v0};

  TriangleMesh scene_W = testing::BoxesMesh(
      {{Eigen::Vector3d(2, 2, 0.02), Eigen::Isometry3d(Eigen::Translation3d(0, 0, -0.01))}});
  scene_W.Append(mesh_W, Eigen::Isometry3d::Identity());
  const std::vector<float> depth = testing::RenderDepth(scene_W, X_WC, k, w, h);
  const auto at = [&](int u, int v) {
    const double z = depth[static_cast<std::size_t>(v) * w + u];
    return Eigen::Vector3d(z * (u - k.cx) / k.fx, z * (v - k.cy) / k.fy, z);
  };

  Rng rng(seed, /*stream=*/1);
  Points points_W;
  for (int v = 0; v + 1 < h; ++v) {
    for (int u = 0; u + 1 < w; ++u) {
      const double drop = rng.Uniform(), noise = rng.Gaussian();
      const Eigen::Vector3d p = at(u, v);
      if (!(p.z() > 0) || !(at(u + 1, v).z() > 0) || !(at(u, v + 1).z() > 0)) continue;
      const Eigen::Vector3d n = (at(u + 1, v) - p).cross(at(u, v + 1) - p).normalized();
      if (std::abs(n.dot(p.normalized())) < std::cos(75 * kDegree) || drop < 0.05) continue;
      const Eigen::Vector3d p_W = X_WC * (p * (1 + noise * 1.5e-3 * p.z()));
      if (p_W.z() >= 0.01) points_W.push_back(p_W);
    }
  }
  return internal::VoxelDownsample(points_W, 0.005);
}

// The Dolt resting in orientation R, turned `yaw` (rad) about z, at (x, y) on the floor.
Eigen::Isometry3d Resting(const Eigen::Matrix3d& R, double yaw, double x, double y) {
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();
  X_WM.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * R;
  double lowest = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& v : Dolt().mesh.vertices) {
    lowest = std::min(lowest, (X_WM.linear() * v).z());
  }
  X_WM.translation() = Eigen::Vector3d(x, y, -lowest);
  return X_WM;
}

TriangleMesh Placed(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WM) {
  TriangleMesh placed = mesh;
  placed.Transform(X_WM);
  return placed;
}

// How far the part's box centre lands from where it lies (m) and the angle between the
// two orientations (rad), against the nearer of X_WM and its look-alike X_WM * S.
struct PoseError {
  double translation{0};
  double rotation{0};
  bool Within(double metres, double radians) const {
    return translation <= metres && rotation <= radians;
  }
};
PoseError ErrorOf(const Eigen::Isometry3d& found, const Eigen::Isometry3d& X_WM) {
  static const Eigen::Isometry3d S = HalfTurn(Dolt());
  const Eigen::Vector3d centre_M = Dolt().mesh.Bounds().center();
  PoseError best{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  for (const Eigen::Isometry3d& truth : {X_WM, Eigen::Isometry3d(X_WM * S)}) {
    const PoseError e{(found * centre_M - truth * centre_M).norm(),
                      Eigen::AngleAxisd(found.linear().transpose() * truth.linear()).angle()};
    if (e.rotation < best.rotation) best = e;
  }
  return best;
}

// 0.9 m from a point above the floor's origin, 50 degrees off vertical.
const Eigen::Isometry3d kCamera = LookAt(Eigen::Vector3d(0, 0, 0.03), 0.9, 50 * kDegree, -2.0);

TEST(RegisterMeshTest, LocatesTheDoltOnTheFloor) {
  const std::vector<Eigen::Matrix3d> rests = RestingOrientations(Dolt());
  ASSERT_FALSE(rests.empty());
  const Eigen::Isometry3d X_WM = Resting(rests[0], 0.6, 0.02, -0.01);
  const Points scene_W = Scan(Placed(Dolt().mesh, X_WM), kCamera, 7);
  ASSERT_GT(scene_W.size(), 100u);

  const auto start = std::chrono::steady_clock::now();
  const internal::MeshRegistration found =
      internal::RegisterMesh(scene_W, Dolt().mesh, kCamera.translation(), {});
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
  const PoseError error = ErrorOf(found.X_WM, X_WM);
  std::cout << "registration: " << scene_W.size() << " points, " << took.count() << " s, error "
            << error.translation * 1e3 << " mm " << error.rotation / kDegree << " deg, rms "
            << found.rms * 1e3 << " mm, fitness " << found.fitness << "\n";
  EXPECT_TRUE(found.found) << found.reason;
  EXPECT_LT(error.translation, 0.005);
  EXPECT_LT(error.rotation, 3 * kDegree);
  EXPECT_LE(found.rms, 0.004);
  EXPECT_GE(found.fitness, 0.5);
  EXPECT_GT(found.inliers, static_cast<std::int64_t>(scene_W.size()) / 2);

  // The same input, the same pose.
  const internal::MeshRegistration again =
      internal::RegisterMesh(scene_W, Dolt().mesh, kCamera.translation(), {});
  EXPECT_TRUE(again.X_WM.matrix() == found.X_WM.matrix());
}

// Random resting faces (the Dolt has four), turns and places on the floor. 19 of 20 land
// within 5 mm and 3 degrees in Release at this commit; the floor leaves room for other
// rounding (the sanitizers' -O1) to tip a close call.
TEST(RegisterMeshTest, LocatesTwentyRestingPoses) {
  const std::vector<Eigen::Matrix3d> rests = RestingOrientations(Dolt());
  ASSERT_FALSE(rests.empty());
  Rng rng(3, 0);
  int within = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto rest = static_cast<std::size_t>(rng.Uniform() * static_cast<double>(rests.size()));
    const double yaw = rng.Uniform(-M_PI, M_PI);
    const double x = rng.Uniform(-0.08, 0.08), y = rng.Uniform(-0.08, 0.08);
    const Eigen::Isometry3d X_WM = Resting(rests[rest], yaw, x, y);
    const Points scene_W = Scan(Placed(Dolt().mesh, X_WM), kCamera, 100 + trial);
    const internal::MeshRegistration found =
        internal::RegisterMesh(scene_W, Dolt().mesh, kCamera.translation(), {});
    const PoseError error = ErrorOf(found.X_WM, X_WM);
    const bool right = found.found && error.Within(0.005, 3 * kDegree);
    within += right;
    if (!right) {
      std::cout << "missed: trial " << trial << " rest " << rest << " points " << scene_W.size()
                << " found " << found.found << " error " << error.translation * 1e3 << " mm "
                << error.rotation / kDegree << " deg rms " << found.rms * 1e3 << " fitness "
                << found.fitness << " " << found.reason << "\n";
    }
  }
  std::cout << "registration: " << within << " of 20 within 5 mm and 3°\n";
  RecordProperty("within", within);
  EXPECT_GE(within, 16);
}

// A flat box of about the part's size, and no part.
TEST(RegisterMeshTest, FindsNoDoltInABox) {
  const testing::PlacedBox box{Eigen::Vector3d(0.15, 0.1, 0.03),
                               Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.015))};
  const Points scene_W = Scan(testing::BoxesMesh({box}), kCamera, 5);
  ASSERT_GT(scene_W.size(), 100u);
  const internal::MeshRegistration found =
      internal::RegisterMesh(scene_W, Dolt().mesh, kCamera.translation(), {});
  EXPECT_FALSE(found.found);
  EXPECT_FALSE(found.reason.empty());
  std::cout << "box: " << found.reason << "\n";
}

TEST(RegisterMeshTest, FindsNothingInAnEmptyOrTinyScene) {
  const internal::MeshRegistration empty =
      internal::RegisterMesh({}, Dolt().mesh, kCamera.translation(), {});
  EXPECT_FALSE(empty.found);
  EXPECT_EQ(empty.reason, "too few points (0 in the scene, 30 needed)");
  const Points five{
      {0, 0, 0.02}, {0.01, 0, 0.02}, {0, 0.01, 0.02}, {0.01, 0.01, 0.03}, {0, 0, 0.05}};
  EXPECT_FALSE(internal::RegisterMesh(five, Dolt().mesh, kCamera.translation(), {}).found);
  EXPECT_FALSE(internal::RegisterMesh({}, TriangleMesh{}, kCamera.translation(), {}).found);
}

// locate: {fit: mesh, count: 2} on two Dolts: each is found, the first removed before the
// second is sought; a third is not there, and the search stops at two.
TEST(LocateMeshTest, FindsEachInstanceOnce) {
  const std::vector<Eigen::Matrix3d> rests = RestingOrientations(Dolt());
  ASSERT_FALSE(rests.empty());
  const Eigen::Isometry3d a = Resting(rests[0], 0.6, -0.09, -0.02);
  const Eigen::Isometry3d b = Resting(rests[0], -1.2, 0.1, 0.04);
  TriangleMesh both = Placed(Dolt().mesh, a);
  both.Append(Dolt().mesh, b);
  LevelledScan scan;
  scan.source = "two_dolts.pcd";
  scan.points_W = Scan(both, kCamera, 11);
  scan.report.sensor_origin_W = kCamera.translation();
  scan.voxel_size = 0.005;
  LocateSettings locate;
  locate.fit = "mesh";
  locate.count = 3;
  const std::vector<LocatedPart> found = LocateParts(locate, Dolt().mesh, &scan);
  ASSERT_EQ(found.size(), 2u);
  for (const LocatedPart& part : found) {
    EXPECT_EQ(part.shape, "mesh");
    EXPECT_GE(part.fitness, locate.min_fitness);
    EXPECT_LE(part.rms, locate.max_rms);
    const PoseError error = std::min(
        ErrorOf(part.X_WO, a), ErrorOf(part.X_WO, b),
        [](const PoseError& x, const PoseError& y) { return x.translation < y.translation; });
    EXPECT_TRUE(error.Within(0.005, 3 * kDegree))
        << error.translation * 1e3 << " mm, " << error.rotation / kDegree << " deg";
  }
  EXPECT_GT((found[0].X_WO.translation() - found[1].X_WO.translation()).norm(), 0.1);
}

TEST(LocateMeshTest, APartThatDoesNotRegisterIsTheUsersError) {
  const testing::PlacedBox box{Eigen::Vector3d(0.15, 0.1, 0.03),
                               Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.015))};
  LevelledScan scan;
  scan.source = "box.pcd";
  scan.points_W = Scan(testing::BoxesMesh({box}), kCamera, 5);
  scan.report.sensor_origin_W = kCamera.translation();
  LocateSettings locate;
  locate.fit = "mesh";
  try {
    LocateParts(locate, Dolt().mesh, &scan);
    FAIL() << "a box is no Dolt";
  } catch (const PartNotFound& e) {
    EXPECT_THAT(e.what(),
                ::testing::StartsWith(
                    "box.pcd: locate found no part: the part's mesh does not register: "));
  }
}

}  // namespace
}  // namespace ge::scene
