#include "polygon.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <utility>

#include "ge/core/error.h"

namespace ge::internal {
namespace {

using Eigen::Vector2d;

// a + b == *sum + *error exactly (Knuth's TwoSum, round-to-nearest).
void TwoSum(double a, double b, double* sum, double* error) {
  *sum = a + b;
  const double b_virtual = *sum - a;
  const double a_virtual = *sum - b_virtual;
  *error = (a - a_virtual) + (b - b_virtual);
}

// Sign (+1, 0, -1) of the exact cross product (b - a) x (c - a): +1 when a, b, c turn
// counter-clockwise. Exact, so collinear and touching cases (a notch apex on the chamfer
// face, straight vertices left by ear clipping) follow the geometry, not the rounding. The
// determinant is expanded into six products of the inputs, each split exactly by fma into two
// doubles, and summed into a nonoverlapping expansion whose largest component carries the sign
// (Shewchuk's Grow-Expansion).
int Orientation(const Vector2d& a, const Vector2d& b, const Vector2d& c) {
  const std::array<std::pair<double, double>, 6> products = {{{b.x(), c.y()},
                                                              {-b.x(), a.y()},
                                                              {-a.x(), c.y()},
                                                              {-b.y(), c.x()},
                                                              {a.x(), b.y()},
                                                              {a.y(), c.x()}}};
  std::array<double, 2 * products.size()> expansion{};
  int size = 0;
  const auto grow = [&](double term) {
    for (int i = 0; i < size; ++i) TwoSum(term, expansion[i], &term, &expansion[i]);
    expansion[size++] = term;
  };
  for (const auto& [u, v] : products) {
    const double product = u * v;
    grow(std::fma(u, v, -product));
    grow(product);
  }
  for (int i = size - 1; i >= 0; --i) {
    if (expansion[i] != 0) return expansion[i] > 0 ? 1 : -1;
  }
  return 0;
}

// Whether r, known to be collinear with p and q, lies on the closed segment pq.
bool OnSegment(const Vector2d& p, const Vector2d& q, const Vector2d& r) {
  return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) &&
         std::min(p.y(), q.y()) <= r.y() && r.y() <= std::max(p.y(), q.y());
}

// Whether the closed segments ab and cd share a point, touching and overlapping included.
bool SegmentsIntersect(const Vector2d& a, const Vector2d& b, const Vector2d& c, const Vector2d& d) {
  const int abc = Orientation(a, b, c);
  const int abd = Orientation(a, b, d);
  const int cda = Orientation(c, d, a);
  const int cdb = Orientation(c, d, b);
  if (abc * abd < 0 && cda * cdb < 0) return true;
  return (abc == 0 && OnSegment(a, b, c)) || (abd == 0 && OnSegment(a, b, d)) ||
         (cda == 0 && OnSegment(c, d, a)) || (cdb == 0 && OnSegment(c, d, b));
}

// Whether the tip of (prev, tip, next) is an ear of the remaining polygon: strictly convex,
// with no other remaining vertex in the closed triangle. The closed test keeps a collinear
// vertex off the new diagonal, and strict convexity keeps zero-area triangles out.
bool IsEar(const std::vector<Vector2d>& polygon, const std::vector<int>& remaining, int prev,
           int tip, int next) {
  const Vector2d& a = polygon[prev];
  const Vector2d& b = polygon[tip];
  const Vector2d& c = polygon[next];
  if (Orientation(a, b, c) <= 0) return false;
  for (const int k : remaining) {
    if (k == prev || k == tip || k == next) continue;
    const Vector2d& p = polygon[k];
    if (Orientation(a, b, p) >= 0 && Orientation(b, c, p) >= 0 && Orientation(c, a, p) >= 0) {
      return false;
    }
  }
  return true;
}

}  // namespace

bool IsSimplePolygon(const std::vector<Vector2d>& polygon) {
  const int n = static_cast<int>(polygon.size());
  if (n < 3) return false;
  // Beyond a triangle, a zero-length edge or an edge folding back onto its neighbour makes
  // two non-adjacent edges meet, so the pairwise test below covers them.
  if (n == 3) return Orientation(polygon[0], polygon[1], polygon[2]) != 0;
  for (int i = 0; i < n; ++i) {
    // Edge i runs from point i to point i + 1; skip its two neighbours.
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;
      if (SegmentsIntersect(polygon[i], polygon[i + 1], polygon[j], polygon[(j + 1) % n])) {
        return false;
      }
    }
  }
  return true;
}

std::vector<Eigen::Vector3i> TriangulatePolygon(const std::vector<Vector2d>& polygon) {
  GE_DEMAND(polygon.size() >= 3);
  std::vector<int> remaining(polygon.size());
  std::iota(remaining.begin(), remaining.end(), 0);
  std::vector<Eigen::Vector3i> triangles;
  int i = 0;
  int misses = 0;
  while (remaining.size() > 3) {
    const int m = static_cast<int>(remaining.size());
    const int prev = remaining[(i + m - 1) % m];
    const int tip = remaining[i];
    const int next = remaining[(i + 1) % m];
    if (IsEar(polygon, remaining, prev, tip, next)) {
      triangles.emplace_back(prev, tip, next);
      remaining.erase(remaining.begin() + i);
      if (i == m - 1) i = 0;
      misses = 0;
    } else {
      i = (i + 1) % m;
      ++misses;
      // Every simple polygon with more than three vertices has an ear (Meisters).
      GE_DEMAND(misses < m);
    }
  }
  GE_DEMAND(Orientation(polygon[remaining[0]], polygon[remaining[1]], polygon[remaining[2]]) > 0);
  triangles.emplace_back(remaining[0], remaining[1], remaining[2]);
  return triangles;
}

std::vector<std::vector<int>> ConvexPartition(const std::vector<Vector2d>& polygon) {
  std::vector<std::vector<int>> parts;
  for (const Eigen::Vector3i& t : TriangulatePolygon(polygon)) parts.push_back({t[0], t[1], t[2]});
  // A merged part stays convex when no vertex of it turns clockwise.
  auto convex = [&](const std::vector<int>& part) {
    const size_t n = part.size();
    for (size_t k = 0; k < n; ++k) {
      if (Orientation(polygon[part[k]], polygon[part[(k + 1) % n]], polygon[part[(k + 2) % n]]) <
          0) {
        return false;
      }
    }
    return true;
  };
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t a = 0; a < parts.size() && !merged; ++a) {
      for (size_t b = a + 1; b < parts.size() && !merged; ++b) {
        // A shared edge runs u -> v in part a and v -> u in part b.
        const std::vector<int>& pa = parts[a];
        const std::vector<int>& pb = parts[b];
        for (size_t i = 0; i < pa.size() && !merged; ++i) {
          const int u = pa[i], v = pa[(i + 1) % pa.size()];
          for (size_t j = 0; j < pb.size(); ++j) {
            if (pb[j] != v || pb[(j + 1) % pb.size()] != u) continue;
            // Walk a from v round to u, then b from u round to v.
            std::vector<int> joined;
            for (size_t k = 0; k < pa.size(); ++k) joined.push_back(pa[(i + 1 + k) % pa.size()]);
            for (size_t k = 2; k < pb.size(); ++k) joined.push_back(pb[(j + k) % pb.size()]);
            if (!convex(joined)) break;
            parts[a] = joined;
            parts.erase(parts.begin() + static_cast<long>(b));
            merged = true;
            break;
          }
        }
      }
    }
  }
  return parts;
}

}  // namespace ge::internal
