#include "polygon.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numeric>
#include <utility>
#include <vector>

#include "ge/core/jaw_mesh.h"

namespace ge::internal {
namespace {

using Eigen::Vector2d;

// The signed (shoelace) area of the polygon through the listed points.
double PolygonArea(const std::vector<Eigen::Vector2d>& points, const std::vector<int>& part) {
  double twice = 0;
  for (size_t k = 0; k < part.size(); ++k) {
    const Eigen::Vector2d& a = points[part[k]];
    const Eigen::Vector2d& b = points[part[(k + 1) % part.size()]];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
}

std::vector<int> AllIndices(const std::vector<Vector2d>& points) {
  std::vector<int> all(points.size());
  std::iota(all.begin(), all.end(), 0);
  return all;
}

// A valid triangulation of the polygon: n - 2 counter-clockwise triangles of positive area
// covering its area, each polygon edge used once in its own direction and every other edge
// (a diagonal) once each way.
::testing::AssertionResult Triangulates(const std::vector<Eigen::Vector3i>& triangles,
                                        const std::vector<Vector2d>& polygon) {
  const int n = static_cast<int>(polygon.size());
  if (static_cast<int>(triangles.size()) != n - 2) {
    return ::testing::AssertionFailure() << triangles.size() << " triangles for " << n << " points";
  }
  std::map<std::pair<int, int>, int> uses;
  double area = 0;
  for (const Eigen::Vector3i& t : triangles) {
    const double triangle_area = PolygonArea(polygon, {t[0], t[1], t[2]});
    if (!(triangle_area > 0)) {
      return ::testing::AssertionFailure()
             << "triangle " << t.transpose() << " has area " << triangle_area;
    }
    area += triangle_area;
    for (int k = 0; k < 3; ++k) ++uses[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : uses) {
    const bool boundary = edge.second == (edge.first + 1) % n;
    const int opposite =
        uses.count({edge.second, edge.first}) ? uses.at({edge.second, edge.first}) : 0;
    if (count != 1 || opposite != (boundary ? 0 : 1)) {
      return ::testing::AssertionFailure() << "edge " << edge.first << "->" << edge.second;
    }
  }
  if (std::abs(area - PolygonArea(polygon, AllIndices(polygon))) > 1e-12) {
    return ::testing::AssertionFailure() << "triangles cover " << area;
  }
  return ::testing::AssertionSuccess();
}

TEST(IsSimplePolygonTest, AcceptsStraightVerticesAndRejectsCrossings) {
  EXPECT_TRUE(IsSimplePolygon({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}}));
  EXPECT_FALSE(IsSimplePolygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}));  // bow tie
}

TEST(IsSimplePolygonTest, RejectsTouchingFoldingAndRepeatedPoints) {
  EXPECT_FALSE(IsSimplePolygon({{0, 0}, {2, 0}, {2, 2}, {1, 0}, {0, 2}}));
  EXPECT_FALSE(IsSimplePolygon({{0, 0}, {2, 0}, {1, 0}, {1, 1}}));
  EXPECT_FALSE(IsSimplePolygon({{0, 0}, {1, 0}, {1, 0}, {0, 1}}));
  EXPECT_FALSE(IsSimplePolygon({{0, 0}, {1, 0}, {2, 0}}));
}

TEST(IsSimplePolygonTest, VertexExactlyOnAnEdgeTouchesDespiteRounding) {
  // p lies exactly on the edge from (-12, -36) to (24, 72) (y = 3x), but the determinant
  // evaluated in doubles puts it strictly inside, which would pass the pinch as simple.
  const double x = 0.5 + std::ldexp(100, -53);
  const Vector2d p(x, 3 * x);
  ASSERT_EQ(std::fma(3, x, -p.y()), 0);
  EXPECT_FALSE(IsSimplePolygon({{-12, -36}, {24, 72}, {-20, 72}, p, {-20, -36}}));
  const Vector2d clear(x - 1e-12, p.y());
  EXPECT_TRUE(IsSimplePolygon({{-12, -36}, {24, 72}, {-20, 72}, clear, {-20, -36}}));
}

TEST(TriangulatePolygonTest, KeepsACollinearVertexOffTheDiagonal) {
  // Clipping the first tip would leave (0, 1) on the diagonal from (0, 0) to (0, 2).
  const std::vector<Vector2d> polygon = {{2, 0}, {0, 2}, {0, 1}, {0, 0}};
  EXPECT_TRUE(Triangulates(TriangulatePolygon(polygon), polygon));
}

TEST(TriangulatePolygonTest, TriangulatesACombWithStraightVertices) {
  // Starts at a straight vertex, which must not be clipped into a zero-area triangle.
  const std::vector<Vector2d> square = {{1, 0}, {2, 0}, {2, 1}, {2, 2},
                                        {1, 2}, {0, 2}, {0, 1}, {0, 0}};
  EXPECT_TRUE(Triangulates(TriangulatePolygon(square), square));
  const std::vector<Vector2d> comb = {{0, 0}, {1, 0}, {2, 0}, {3, 0},   {4, 0}, {5, 0},
                                      {5, 3}, {4, 3}, {4, 1}, {3.5, 1}, {3, 1}, {3, 3},
                                      {2, 3}, {2, 1}, {1, 1}, {1, 3},   {0, 3}, {0, 2}};
  EXPECT_TRUE(Triangulates(TriangulatePolygon(comb), comb));
}

TEST(ConvexPartitionTest, ReferenceProfilesSplitIntoFewConvexPartsCoveringThem) {
  JawParams box;
  JawParams v_cut = box;
  v_cut.cutout = {CutoutType::kPrismatic, 0.01, 2 * M_PI / 3, 0, 0.02};
  JawParams chamfered_v = v_cut;
  chamfered_v.chamfer_depth = 0.025;
  chamfered_v.chamfer_angle = M_PI / 4;
  JawParams round = box;
  round.cutout = {CutoutType::kRound, 0.008, 0, 0.01, 0.03};
  for (const auto& [jaw, most] : std::vector<std::pair<JawParams, size_t>>{
           {box, 1}, {v_cut, 2}, {chamfered_v, 3}, {round, 18}}) {
    const std::vector<Eigen::Vector2d> profile = JawProfile(jaw);
    const std::vector<std::vector<int>> parts = ConvexPartition(profile);
    EXPECT_LE(parts.size(), most);
    double area = 0;
    for (const std::vector<int>& part : parts) {
      area += PolygonArea(profile, part);
      for (size_t k = 0; k < part.size(); ++k) {
        const Eigen::Vector2d a = profile[part[k]], b = profile[part[(k + 1) % part.size()]],
                              c = profile[part[(k + 2) % part.size()]];
        const Eigen::Vector2d ab = b - a, bc = c - b;
        EXPECT_GE(ab.x() * bc.y() - ab.y() * bc.x(), -1e-15);  // no clockwise turn
      }
    }
    EXPECT_NEAR(area, PolygonArea(profile, AllIndices(profile)), 1e-15);
  }
}

}  // namespace
}  // namespace ge::internal
