#include "ge/core/jaw_mesh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace ge {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

double Deg(double degrees) { return degrees * kPi / 180; }

JawParams Box(double length, double width, double depth) {
  JawParams jaw;
  jaw.length = length;
  jaw.width = width;
  jaw.depth = depth;
  return jaw;
}

JawParams Chamfered(JawParams jaw, double chamfer_depth, double chamfer_angle) {
  jaw.chamfer_depth = chamfer_depth;
  jaw.chamfer_angle = chamfer_angle;
  return jaw;
}

JawParams WithV(JawParams jaw, double depth, double angle, double position) {
  jaw.cutout = {CutoutType::kPrismatic, depth, angle, 0, position};
  return jaw;
}

JawParams WithRound(JawParams jaw, double depth, double radius, double position) {
  jaw.cutout = {CutoutType::kRound, depth, 0, radius, position};
  return jaw;
}

// SPEC §4, a–g (L x W x D).
std::vector<std::pair<std::string, JawParams>> ReferenceDesigns() {
  const JawParams standard = Box(0.1, 0.02, 0.025);
  const JawParams chamfered = Chamfered(standard, 0.025, Deg(45));
  return {{"a standard", standard},
          {"b chamfered", chamfered},
          {"c flat", Box(0.1, 0.025, 0.005)},
          {"d square", Box(0.1, 0.01, 0.01)},
          {"e cutout", WithV(standard, 0.01, Deg(120), 0.02)},
          {"f chamfered cutout", WithV(chamfered, 0.01, Deg(120), 0.02)},
          {"g clumsy", Box(0.1, 0.02, 0.05)}};
}

double ShoelaceArea(const std::vector<Vector2d>& polygon) {
  double twice_area = 0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Vector2d& p = polygon[i];
    const Vector2d& q = polygon[(i + 1) % polygon.size()];
    twice_area += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * twice_area;
}

// Every directed edge exactly once and its reverse exactly once: closed, manifold and
// consistently wound.
::testing::AssertionResult IsWatertight(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> uses;
  for (const Eigen::Vector3i& f : mesh.triangles) {
    for (int k = 0; k < 3; ++k) ++uses[{f[k], f[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : uses) {
    if (count != 1) {
      return ::testing::AssertionFailure()
             << "edge " << edge.first << "->" << edge.second << " used " << count << " times";
    }
    if (uses.count({edge.second, edge.first}) == 0) {
      return ::testing::AssertionFailure()
             << "edge " << edge.first << "->" << edge.second << " has no opposite";
    }
  }
  return ::testing::AssertionSuccess();
}

// No repeated vertex, every vertex used, no triangle with repeated or collinear corners.
::testing::AssertionResult IsClean(const TriangleMesh& mesh) {
  std::vector<std::array<double, 3>> sorted;
  for (const Vector3d& v : mesh.vertices) sorted.push_back({v.x(), v.y(), v.z()});
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
    return ::testing::AssertionFailure() << "a vertex is repeated";
  }
  std::vector<bool> used(mesh.vertices.size(), false);
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const Eigen::Vector3i& f = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) used[f[k]] = true;
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0] || !(mesh.Area(t) > 1e-15)) {
      return ::testing::AssertionFailure() << "triangle " << t << " is degenerate";
    }
  }
  if (std::find(used.begin(), used.end(), false) != used.end()) {
    return ::testing::AssertionFailure() << "a vertex is unused";
  }
  return ::testing::AssertionSuccess();
}

// Winding number of the mesh around p (sum of solid angles, van Oosterom & Strackee):
// 1 inside an outward-wound closed mesh, 0 outside.
double WindingNumber(const TriangleMesh& mesh, const Vector3d& p) {
  double solid_angle = 0;
  for (const Eigen::Vector3i& f : mesh.triangles) {
    const Vector3d a = mesh.vertices[f[0]] - p;
    const Vector3d b = mesh.vertices[f[1]] - p;
    const Vector3d c = mesh.vertices[f[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    solid_angle += 2 * std::atan2(a.dot(b.cross(c)),
                                  la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la);
  }
  return solid_angle / (4 * kPi);
}

// Each face's normal points out of the solid: a step of 1 um along it leaves the solid and
// a step against it enters.
::testing::AssertionResult NormalsPointOutward(const TriangleMesh& mesh) {
  constexpr double kStep = 1e-6;  // m
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const Eigen::Vector3i& f = mesh.triangles[t];
    const Vector3d centroid = (mesh.vertices[f[0]] + mesh.vertices[f[1]] + mesh.vertices[f[2]]) / 3;
    const double outside = WindingNumber(mesh, centroid + kStep * mesh.Normal(t));
    const double inside = WindingNumber(mesh, centroid - kStep * mesh.Normal(t));
    if (std::abs(outside) > 1e-6 || std::abs(inside - 1) > 1e-6) {
      return ::testing::AssertionFailure() << "triangle " << t << ": winding number " << outside
                                           << " outside, " << inside << " inside";
    }
  }
  return ::testing::AssertionSuccess();
}

void ExpectBoundsOfJaw(const TriangleMesh& mesh, const JawParams& jaw) {
  const Eigen::AlignedBox3d bounds = mesh.Bounds();
  EXPECT_EQ(bounds.min(), Vector3d(-jaw.width / 2, 0, -jaw.length));
  EXPECT_EQ(bounds.max(), Vector3d(jaw.width / 2, jaw.depth, 0));
}

// Area of the notch a round cutout cuts when its arc is the inscribed polygon of
// `segments` chords: the fan of chord triangles from the centre less the centre's
// triangle on the inner face (m^2).
double InscribedNotchArea(double depth, double radius, int segments) {
  const double half_angle = std::acos((radius - depth) / radius);
  return 0.5 * radius * radius *
         (segments * std::sin(2 * half_angle / segments) - std::sin(2 * half_angle));
}

// Area of the circular segment of height `depth` (m^2).
double SegmentArea(double depth, double radius) {
  const double half_angle = std::acos((radius - depth) / radius);
  return radius * radius * (half_angle - 0.5 * std::sin(2 * half_angle));
}

TEST(JawProfileTest, BoxIsCounterClockwiseFromTheBaseInnerCorner) {
  const JawParams jaw = Box(0.1, 0.02, 0.025);
  const std::vector<Vector2d> profile = JawProfile(jaw);
  EXPECT_THAT(profile, ElementsAre(Vector2d(-0.1, 0), Vector2d(0, 0), Vector2d(0, 0.025),
                                   Vector2d(-0.1, 0.025)));
  EXPECT_NEAR(ShoelaceArea(profile), 0.1 * 0.025, 1e-15);
}

TEST(JawProfileTest, KnifeEdgeChamferLeavesOneTipVertex) {
  const JawParams jaw = Chamfered(Box(0.1, 0.02, 0.025), 0.025, Deg(30));
  const double run = 0.025 / std::tan(Deg(30));
  EXPECT_THAT(JawProfile(jaw), ElementsAre(Vector2d(-0.1, 0), Vector2d(0, 0), Vector2d(-run, 0.025),
                                           Vector2d(-0.1, 0.025)));
}

TEST(JawProfileTest, PrismaticCutoutIsAVInTheInnerFace) {
  const JawParams jaw = WithV(Box(0.1, 0.02, 0.025), 0.01, Deg(90), 0.05);
  const std::vector<Vector2d> profile = JawProfile(jaw);
  ASSERT_EQ(profile.size(), 7u);
  EXPECT_TRUE(profile[1].isApprox(Vector2d(-0.06, 0), 1e-15));
  EXPECT_EQ(profile[2], Vector2d(-0.05, 0.01));
  EXPECT_TRUE(profile[3].isApprox(Vector2d(-0.04, 0), 1e-15));
}

TEST(JawProfileTest, RoundCutoutVerticesLieOnItsCircle) {
  constexpr int kSegments = 10;
  for (const double depth : {0.004, 0.013}) {  // shallow, and an undercut past the centre
    SCOPED_TRACE(depth);
    const JawParams jaw = WithRound(Box(0.1, 0.02, 0.025), depth, 0.008, 0.05);
    const std::vector<Vector2d> profile = JawProfile(jaw, kSegments);
    ASSERT_EQ(profile.size(), 4u + kSegments + 1);
    const Vector2d centre(-0.05, depth - 0.008);
    for (int k = 1; k <= kSegments + 1; ++k) {
      EXPECT_NEAR((profile[k] - centre).norm(), 0.008, 1e-15) << "vertex " << k;
    }
    EXPECT_EQ(profile[1].y(), 0);
    EXPECT_EQ(profile[kSegments + 1].y(), 0);
    EXPECT_EQ(profile[1 + kSegments / 2], Vector2d(-0.05, depth));
    EXPECT_GT(ShoelaceArea(profile), 0);
  }
}

TEST(JawMeshTest, BoxHasExactVolumeAndAxisNormals) {
  const JawParams jaw = Box(0.1, 0.02, 0.025);
  const TriangleMesh mesh = MakeJawMesh(jaw);
  EXPECT_EQ(mesh.vertices.size(), 8u);
  EXPECT_EQ(mesh.triangles.size(), 12u);
  EXPECT_NEAR(mesh.SignedVolume(), 0.1 * 0.02 * 0.025, 1e-12 * 0.1 * 0.02 * 0.025);
  const Eigen::AlignedBox3d bounds = mesh.Bounds();
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    // The normal is the axis of the box face the triangle lies on, pointing away from it.
    const Vector3d normal = mesh.Normal(t);
    int axis;
    normal.cwiseAbs().maxCoeff(&axis);
    const double face = normal[axis] > 0 ? bounds.max()[axis] : bounds.min()[axis];
    EXPECT_TRUE(normal.isApprox(std::copysign(1.0, normal[axis]) * Vector3d::Unit(axis), 1e-12))
        << "triangle " << t;
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(mesh.vertices[mesh.triangles[t][k]][axis], face) << "triangle " << t;
    }
  }
}

TEST(JawMeshTest, ChamferRemovesItsTriangle) {
  for (const auto& [chamfer_depth, angle] : {std::pair{0.01, Deg(30)}, {0.025, Deg(45)}}) {
    SCOPED_TRACE(chamfer_depth);
    const JawParams jaw = Chamfered(Box(0.1, 0.02, 0.025), chamfer_depth, angle);
    const double run = chamfer_depth / std::tan(angle);
    const double volume = (0.1 * 0.025 - 0.5 * chamfer_depth * run) * 0.02;
    const TriangleMesh mesh = MakeJawMesh(jaw);
    EXPECT_NEAR(mesh.SignedVolume(), volume, 1e-12 * volume);
    EXPECT_TRUE(IsWatertight(mesh));
  }
}

TEST(JawMeshTest, KnifeEdgeChamferIsWatertightAndOutward) {
  const JawParams jaw = Chamfered(Box(0.1, 0.02, 0.025), 0.025, Deg(20));
  const TriangleMesh mesh = MakeJawMesh(jaw);
  EXPECT_TRUE(IsWatertight(mesh));
  EXPECT_TRUE(IsClean(mesh));
  EXPECT_TRUE(NormalsPointOutward(mesh));
  ExpectBoundsOfJaw(mesh, jaw);
}

TEST(JawMeshTest, PrismaticCutoutRemovesItsTriangle) {
  const JawParams jaw = WithV(Box(0.1, 0.02, 0.025), 0.01, Deg(120), 0.02);
  const double notch = 0.01 * 0.01 * std::tan(Deg(60));
  const double volume = (0.1 * 0.025 - notch) * 0.02;
  const TriangleMesh mesh = MakeJawMesh(jaw);
  EXPECT_NEAR(mesh.SignedVolume(), volume, 1e-12 * volume);
  EXPECT_TRUE(IsWatertight(mesh));
  EXPECT_TRUE(NormalsPointOutward(mesh));
}

TEST(JawMeshTest, RoundCutoutRemovesItsInscribedPolygon) {
  // Shallow, a half circle, and an undercut deeper than the radius.
  for (const double depth : {0.003, 0.008, 0.014}) {
    for (const int segments : {2, 3, 16}) {
      SCOPED_TRACE(::testing::Message() << "depth " << depth << ", segments " << segments);
      const JawParams jaw =
          WithRound(Chamfered(Box(0.1, 0.02, 0.025), 0.01, Deg(30)), depth, 0.008, 0.05);
      const double volume = (0.1 * 0.025 - 0.5 * 0.01 * 0.01 / std::tan(Deg(30)) -
                             InscribedNotchArea(depth, 0.008, segments)) *
                            0.02;
      const TriangleMesh mesh = MakeJawMesh(jaw, segments);
      EXPECT_NEAR(mesh.SignedVolume(), volume, 1e-12 * volume);
      EXPECT_TRUE(IsWatertight(mesh));
      EXPECT_TRUE(IsClean(mesh));
      EXPECT_TRUE(NormalsPointOutward(mesh));
      // 2(n - 2) cap and 2n side triangles over the 2n vertices of n profile points.
      EXPECT_EQ(mesh.triangles.size(), 2 * mesh.vertices.size() - 4);
    }
  }
}

TEST(JawMeshTest, RoundCutoutConvergesToTheCircularSegment) {
  for (const double depth : {0.003, 0.014}) {
    SCOPED_TRACE(depth);
    const JawParams jaw = WithRound(Box(0.1, 0.02, 0.025), depth, 0.008, 0.05);
    const double segment = SegmentArea(depth, 0.008);
    double previous_error = 0;
    for (int segments = 8; segments <= 256; segments *= 2) {
      const double notch = 0.1 * 0.025 - MakeJawMesh(jaw, segments).SignedVolume() / 0.02;
      const double error = segment - notch;
      EXPECT_GT(error, 0) << segments << " segments";
      // The chords' sagittas shrink as 1/n^2.
      if (previous_error > 0) {
        EXPECT_NEAR(error / previous_error, 0.25, 0.01) << segments << " segments";
      }
      previous_error = error;
    }
    EXPECT_LT(previous_error, 1e-4 * segment);
  }
}

TEST(JawMeshTest, ReferenceDesignsAreClosedOutwardAndBounded) {
  for (const auto& [name, jaw] : ReferenceDesigns()) {
    SCOPED_TRACE(name);
    ASSERT_EQ(JawParamsProblem(jaw), "");
    const TriangleMesh mesh = MakeJawMesh(jaw);
    EXPECT_TRUE(IsWatertight(mesh));
    EXPECT_TRUE(IsClean(mesh));
    EXPECT_TRUE(NormalsPointOutward(mesh));
    EXPECT_GT(mesh.SignedVolume(), 0);
    ExpectBoundsOfJaw(mesh, jaw);
  }
}

TEST(JawParamsProblemTest, DefaultsAreValid) { EXPECT_EQ(JawParamsProblem(JawParams{}), ""); }

TEST(JawParamsProblemTest, RejectsNegativeLength) {
  JawParams jaw;
  jaw.length = -0.1;
  EXPECT_EQ(JawParamsProblem(jaw), "length (-0.1) must be positive");
}

TEST(JawParamsProblemTest, RejectsNanWidth) {
  JawParams jaw;
  jaw.width = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(JawParamsProblem(jaw), "width (nan) must be finite");
}

TEST(JawParamsProblemTest, RejectsChamferDeeperThanTheJaw) {
  EXPECT_EQ(JawParamsProblem(Chamfered(Box(0.1, 0.02, 0.025), 0.03, Deg(45))),
            "chamfer_depth (0.03) must be between 0 and depth (0.025)");
}

TEST(JawParamsProblemTest, RejectsChamferWithoutAnAngle) {
  EXPECT_EQ(JawParamsProblem(Chamfered(Box(0.1, 0.02, 0.025), 0.01, 0)),
            "chamfer_angle (0 deg) must be between 0 and 90 deg when chamfer_depth is positive");
}

TEST(JawParamsProblemTest, RejectsChamferLongerThanTheJaw) {
  EXPECT_EQ(JawParamsProblem(Chamfered(Box(0.1, 0.02, 0.025), 0.025, Deg(10))),
            "chamfer_depth (0.025) / tan(chamfer_angle (10 deg)) = 0.141782 m must not exceed "
            "length (0.1)");
}

TEST(JawParamsProblemTest, RejectsCutoutDeeperThanTheJaw) {
  EXPECT_EQ(JawParamsProblem(WithV(Box(0.1, 0.02, 0.025), 0.03, Deg(60), 0.05)),
            "cutout.depth (0.03) must be less than depth (0.025)");
}

TEST(JawParamsProblemTest, RejectsRoundCutoutAsDeepAsItsDiameter) {
  EXPECT_EQ(JawParamsProblem(WithRound(Box(0.1, 0.02, 0.025), 0.016, 0.008, 0.05)),
            "cutout.depth (0.016) must be less than twice cutout.radius (0.008)");
}

TEST(JawParamsProblemTest, RejectsCutoutPastTheTip) {
  // Half-width 0.01 tan(60 deg) = 0.0173 m either side of 0.005 m.
  EXPECT_EQ(JawParamsProblem(WithV(Box(0.1, 0.02, 0.025), 0.01, Deg(120), 0.005)),
            "cutout.position (0.005) must keep the cutout (from -0.0123205 to 0.0223205 m "
            "behind the tip) within length (0.1) and clear of the tip");
}

TEST(JawParamsProblemTest, RejectsCutoutPastTheBase) {
  EXPECT_THAT(JawParamsProblem(WithRound(Box(0.1, 0.02, 0.025), 0.012, 0.008, 0.095)),
              HasSubstr("cutout.position (0.095) must keep the cutout (from 0.087 to 0.103 m"));
}

TEST(JawParamsProblemTest, RejectsNotchThroughTheChamfer) {
  // The apex, 0.02 m deep at 0.01 m, is past the 45 deg knife chamfer's face (y = -z).
  EXPECT_EQ(JawParamsProblem(
                WithV(Chamfered(Box(0.1, 0.02, 0.025), 0.025, Deg(45)), 0.02, Deg(30), 0.01)),
            "the cutout (cutout.depth 0.02 at cutout.position 0.01) reaches the chamfer "
            "(chamfer_depth 0.025 at chamfer_angle 45 deg)");
}

TEST(JawParamsProblemTest, RejectsNotchApexExactlyOnTheChamfer) {
  const JawParams chamfered = Chamfered(Box(0.1, 0.02, 0.025), 0.025, Deg(45));
  // Half the chamfer face's vector from the tip (0, 0): exactly on the face.
  const double run = 0.025 / std::tan(Deg(45));
  EXPECT_THAT(JawParamsProblem(WithV(chamfered, 0.025 / 2, Deg(60), run / 2)),
              HasSubstr("reaches the chamfer"));
  EXPECT_EQ(JawParamsProblem(WithV(chamfered, 0.025 / 2 - 1e-9, Deg(60), run / 2)), "");
}

TEST(JawParamsProblemTest, RejectsRoundCutoutGrazingTheChamferBetweenArcVertices) {
  // The circle overlaps the 45 deg knife chamfer's face (z + y = 0) by 10 um midway between
  // two vertices of the default 16-segment arc, whose chords stay clear of the face.
  const double radius = 0.008;
  const double depth = 0.01;
  const double position = (depth - radius) + std::sqrt(2.0) * (radius - 1e-5);
  const JawParams jaw =
      WithRound(Chamfered(Box(0.1, 0.02, 0.025), 0.025, Deg(45)), depth, radius, position);
  EXPECT_THAT(JawParamsProblem(jaw), HasSubstr("reaches the chamfer (chamfer_depth 0.025"));
}

TEST(JawConvexPiecesTest, PiecesSpanTheJawWidth) {
  JawParams jaw;
  jaw.cutout = {CutoutType::kPrismatic, 0.01, 2 * M_PI / 3, 0, 0.02};
  const auto pieces = JawConvexPieces(jaw);
  ASSERT_EQ(pieces.size(), 2u);
  for (const auto& piece : pieces) {
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& p : piece) box.extend(p);
    EXPECT_NEAR(box.min().x(), -0.01, 1e-15);
    EXPECT_NEAR(box.max().x(), 0.01, 1e-15);
    EXPECT_GE(box.min().z(), -0.1 - 1e-15);
    EXPECT_LE(box.max().y(), 0.025 + 1e-15);
  }
}

}  // namespace
}  // namespace ge
