#include "ge/core/jaw_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <locale>
#include <sstream>
#include <utility>

#include "ge/core/error.h"
#include "polygon.h"

namespace ge {
namespace {

using Eigen::Vector2d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;

std::string Num(double value) {
  std::ostringstream out;
  out.imbue(std::locale::classic());  // "0.025" whatever the global locale
  out << value;
  return out.str();
}

// Half the cutout's extent along z (m): a V's mouth, a shallow arc's chord, or an undercut
// arc's full circle.
double CutoutHalfExtent(const JawCutout& cutout) {
  if (cutout.type == CutoutType::kPrismatic) return cutout.depth * std::tan(0.5 * cutout.angle);
  if (cutout.depth <= cutout.radius) {
    return std::sqrt(cutout.depth * (2 * cutout.radius - cutout.depth));
  }
  return cutout.radius;
}

// The chamfer face from the tip, (0, D - chamfer_depth), back to the outer face, (-run, D),
// in (z, y); only meaningful when chamfer_depth > 0.
std::pair<Vector2d, Vector2d> ChamferFace(const JawParams& jaw) {
  const double run = jaw.chamfer_depth / std::tan(jaw.chamfer_angle);
  return {Vector2d(0, jaw.depth - jaw.chamfer_depth), Vector2d(-run, jaw.depth)};
}

double DistanceToSegment(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
  const Vector2d ab = b - a;
  const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + s * ab - p).norm();
}

// Appends p unless it repeats the last point, so a knife edge (or a chamfer as long as the
// jaw) leaves no zero-length edge.
void AppendDistinct(const Vector2d& p, std::vector<Vector2d>* polygon) {
  if (polygon->empty() || polygon->back() != p) polygon->push_back(p);
}

// JawProfile without the validity checks; the parameters' scalar checks must have passed.
std::vector<Vector2d> BuildProfile(const JawParams& jaw, int arc_segments) {
  GE_DEMAND(arc_segments >= 2);
  const double length = jaw.length;
  const double depth = jaw.depth;
  const JawCutout& cutout = jaw.cutout;
  std::vector<Vector2d> profile;
  profile.emplace_back(-length, 0);
  // The cutout, in (z, y), from the base side to the tip side; it dents the inner face.
  const double z_c = -cutout.position;
  if (cutout.type == CutoutType::kPrismatic) {
    const double half_width = CutoutHalfExtent(cutout);
    profile.emplace_back(z_c - half_width, 0);
    profile.emplace_back(z_c, cutout.depth);
    profile.emplace_back(z_c + half_width, 0);
  } else if (cutout.type == CutoutType::kRound) {
    const double r = cutout.radius;
    const double y_c = cutout.depth - r;
    const double half_chord = std::sqrt(cutout.depth * (2 * r - cutout.depth));
    // Angle from +y (towards +z) of the arc's ends, as seen from the circle's centre.
    const double half_angle = std::acos(-y_c / r);
    profile.emplace_back(z_c - half_chord, 0);
    for (int k = 1; k < arc_segments; ++k) {
      const double t = half_angle * (2 * k - arc_segments) / arc_segments;
      profile.emplace_back(z_c + r * std::sin(t), y_c + r * std::cos(t));
    }
    profile.emplace_back(z_c + half_chord, 0);
  }
  profile.emplace_back(0, 0);
  AppendDistinct(Vector2d(0, depth - jaw.chamfer_depth), &profile);
  if (jaw.chamfer_depth > 0) AppendDistinct(ChamferFace(jaw).second, &profile);
  AppendDistinct(Vector2d(-length, depth), &profile);
  return profile;
}

}  // namespace

std::string JawParamsProblem(const JawParams& jaw) {
  const JawCutout& cutout = jaw.cutout;
  const std::array<std::pair<const char*, double>, 9> fields = {
      {{"length", jaw.length},
       {"width", jaw.width},
       {"depth", jaw.depth},
       {"chamfer_depth", jaw.chamfer_depth},
       {"chamfer_angle", jaw.chamfer_angle},
       {"cutout.depth", cutout.depth},
       {"cutout.angle", cutout.angle},
       {"cutout.radius", cutout.radius},
       {"cutout.position", cutout.position}}};
  for (const auto& [name, value] : fields) {
    if (!std::isfinite(value)) return std::string(name) + " (" + Num(value) + ") must be finite";
  }
  // The first three fields are the box's sides.
  for (int i = 0; i < 3; ++i) {
    if (!(fields[i].second > 0)) {
      return std::string(fields[i].first) + " (" + Num(fields[i].second) + ") must be positive";
    }
  }
  if (jaw.chamfer_depth < 0 || jaw.chamfer_depth > jaw.depth) {
    return "chamfer_depth (" + Num(jaw.chamfer_depth) + ") must be between 0 and depth (" +
           Num(jaw.depth) + ")";
  }
  if (jaw.chamfer_depth > 0) {
    if (!(jaw.chamfer_angle > 0 && jaw.chamfer_angle < 0.5 * kPi)) {
      return "chamfer_angle (" + Num(jaw.chamfer_angle * kDegPerRad) +
             " deg) must be between 0 and 90 deg when chamfer_depth is positive";
    }
    const double run = -ChamferFace(jaw).second.x();
    if (run > jaw.length) {
      return "chamfer_depth (" + Num(jaw.chamfer_depth) + ") / tan(chamfer_angle (" +
             Num(jaw.chamfer_angle * kDegPerRad) + " deg)) = " + Num(run) +
             " m must not exceed length (" + Num(jaw.length) + ")";
    }
  }
  if (cutout.type == CutoutType::kNone) return "";

  if (!(cutout.depth > 0)) return "cutout.depth (" + Num(cutout.depth) + ") must be positive";
  if (cutout.type == CutoutType::kPrismatic && !(cutout.angle > 0 && cutout.angle < kPi)) {
    return "cutout.angle (" + Num(cutout.angle * kDegPerRad) +
           " deg) must be between 0 and 180 deg";
  }
  if (cutout.type == CutoutType::kRound) {
    if (!(cutout.radius > 0)) return "cutout.radius (" + Num(cutout.radius) + ") must be positive";
    if (cutout.depth >= 2 * cutout.radius) {
      return "cutout.depth (" + Num(cutout.depth) + ") must be less than twice cutout.radius (" +
             Num(cutout.radius) + ")";
    }
  }
  if (cutout.depth >= jaw.depth) {
    return "cutout.depth (" + Num(cutout.depth) + ") must be less than depth (" + Num(jaw.depth) +
           ")";
  }
  const double half_extent = CutoutHalfExtent(cutout);
  const double from = cutout.position - half_extent;
  const double to = cutout.position + half_extent;
  if (!(from > 0 && to < jaw.length)) {
    return "cutout.position (" + Num(cutout.position) + ") must keep the cutout (from " +
           Num(from) + " to " + Num(to) + " m behind the tip) within length (" + Num(jaw.length) +
           ") and clear of the tip";
  }
  const std::string reaches_chamfer =
      "the cutout (cutout.depth " + Num(cutout.depth) + " at cutout.position " +
      Num(cutout.position) + ") reaches the chamfer (chamfer_depth " + Num(jaw.chamfer_depth) +
      " at chamfer_angle " + Num(jaw.chamfer_angle * kDegPerRad) + " deg)";
  // The arc is inscribed in its circle, so a circle clear of the chamfer keeps every
  // polygonal approximation clear too.
  if (cutout.type == CutoutType::kRound && jaw.chamfer_depth > 0) {
    const auto [tip_end, outer_end] = ChamferFace(jaw);
    const Vector2d centre(-cutout.position, cutout.depth - cutout.radius);
    if (DistanceToSegment(centre, tip_end, outer_end) <= cutout.radius) return reaches_chamfer;
  }
  // Past the checks above only a notch crossing the chamfer can make the outline cross itself.
  if (!internal::IsSimplePolygon(BuildProfile(jaw, kDefaultArcSegments))) return reaches_chamfer;
  return "";
}

std::vector<Vector2d> JawProfile(const JawParams& jaw, int arc_segments) {
  GE_DEMAND(JawParamsProblem(jaw).empty());
  std::vector<Vector2d> profile = BuildProfile(jaw, arc_segments);
  GE_DEMAND(internal::IsSimplePolygon(profile));
  return profile;
}

TriangleMesh MakeJawMesh(const JawParams& jaw, int arc_segments) {
  // JawProfile demands JawParamsProblem(jaw).empty() and a simple outline.
  const std::vector<Vector2d> profile = JawProfile(jaw, arc_segments);
  const int n = static_cast<int>(profile.size());
  const double half_width = 0.5 * jaw.width;
  TriangleMesh mesh;
  mesh.vertices.reserve(2 * n);
  for (const double x : {-half_width, half_width}) {
    for (const Vector2d& p : profile) mesh.vertices.emplace_back(x, p.y(), p.x());
  }
  // Counter-clockwise in (z, y) is clockwise seen from +x, so the x = -W/2 cap keeps the
  // ear-clipping winding (normal -x) and the x = +W/2 cap reverses it.
  for (const Eigen::Vector3i& t : internal::TriangulatePolygon(profile)) {
    mesh.triangles.push_back(t);
    mesh.triangles.emplace_back(t[0] + n, t[2] + n, t[1] + n);
  }
  // One quad per profile edge i -> j, split along the diagonal from i at -x to j at +x.
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    mesh.triangles.emplace_back(i, j + n, j);
    mesh.triangles.emplace_back(i, i + n, j + n);
  }
  return mesh;
}

std::vector<std::vector<Eigen::Vector3d>> JawConvexPieces(const JawParams& jaw, int arc_segments) {
  const std::vector<Vector2d> profile = JawProfile(jaw, arc_segments);
  std::vector<std::vector<Eigen::Vector3d>> pieces;
  for (const std::vector<int>& part : internal::ConvexPartition(profile)) {
    std::vector<Eigen::Vector3d>& piece = pieces.emplace_back();
    for (double x : {-jaw.width / 2, jaw.width / 2}) {
      for (int k : part) piece.emplace_back(x, profile[k].y(), profile[k].x());  // (z, y) points
    }
  }
  return pieces;
}

}  // namespace ge
