#include "ge/metrics/wrench_quality.h"

#include <libqhullcpp/Qhull.h>
#include <libqhullcpp/QhullError.h>
#include <libqhullcpp/QhullFacet.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ge/core/error.h"

namespace ge::metrics {
namespace {

constexpr int kWrenchDim = 6;
// A full-dimensional hull needs at least d + 1 points.
constexpr int kMinHullPoints = kWrenchDim + 1;
// Physics engines report float-precision normals.
constexpr double kUnitNormalTolerance = 1e-5;
// qhull's error for a flat initial simplex: the wrenches span less than 6-D.
constexpr int kQhullFlatError = 6154;
// Tried in order. Without merging ("Q0") qhull is 2-3x faster on generic input but rejects
// inputs with exactly coplanar wrenches (axis-aligned contacts); the second set is qhull's
// 6-D default (exact pre-merges), which handles them. Never a scaling option (QbB, Qbb):
// they change the distances epsilon is made of; nor "Qt": triangulating adds time and no
// new hyperplanes.
constexpr const char* kQhullOptions[] = {"Q0", "C-0 Qx"};

void DemandValidInput(const std::vector<Contact>& contacts, const Eigen::Vector3d& p_OCom,
                      double torque_radius, const WrenchParams& params) {
  GE_DEMAND(params.IsValid());
  GE_DEMAND(std::isfinite(torque_radius) && torque_radius > 0);
  GE_DEMAND(p_OCom.allFinite());
  for (const Contact& contact : contacts) {
    GE_DEMAND(contact.p.allFinite());
    GE_DEMAND(std::abs(contact.n.norm() - 1) <= kUnitNormalTolerance);
    GE_DEMAND(std::isfinite(contact.mu) && contact.mu >= 0);
  }
}

// One column per cone edge, [force; torque / r]; contiguous, as qhull reads it.
Eigen::Matrix<double, kWrenchDim, Eigen::Dynamic> EdgeWrenches(const std::vector<Contact>& contacts,
                                                               const Eigen::Vector3d& p_OCom,
                                                               double torque_radius,
                                                               int cone_edges) {
  int num_wrenches = 0;
  for (const Contact& contact : contacts) num_wrenches += contact.mu > 0 ? cone_edges : 1;
  Eigen::Matrix<double, kWrenchDim, Eigen::Dynamic> wrenches(kWrenchDim, num_wrenches);
  int column = 0;
  for (const Contact& contact : contacts) {
    const Eigen::Vector3d lever = (contact.p - p_OCom) / torque_radius;
    const Eigen::Vector3d t1 = contact.n.unitOrthogonal();
    const Eigen::Vector3d t2 = contact.n.cross(t1);
    const int edges = contact.mu > 0 ? cone_edges : 1;
    for (int j = 0; j < edges; ++j) {
      const auto angle = static_cast<double>(2 * EIGEN_PI * j / edges);  // in long double
      const Eigen::Vector3d f =
          contact.n + contact.mu * (std::cos(angle) * t1 + std::sin(angle) * t2);
      wrenches.col(column).head<3>() = f;
      wrenches.col(column).tail<3>() = lever.cross(f);
      ++column;
    }
  }
  return wrenches;
}

struct Hull {
  double nearest_facet;  // signed distance of the origin inside the nearest facet's plane
  double roundoff;       // qhull's bound on the error of that distance
  int num_facets;
};

// Throws QhullError when qhull rejects the input with these options. One Qhull (and so one
// qhT) per call keeps concurrent calls independent.
Hull BuildHull(const Eigen::Matrix<double, kWrenchDim, Eigen::Dynamic>& wrenches,
               const char* options) {
  orgQhull::Qhull qhull;
  qhull.runQhull("", kWrenchDim, static_cast<int>(wrenches.cols()), wrenches.data(), options);
  Hull hull{std::numeric_limits<double>::infinity(), qhull.distanceEpsilon(), qhull.facetCount()};
  // Unit outward normals, so -offset is the origin's distance inside each facet's plane.
  for (orgQhull::QhullFacet facet = qhull.beginFacet(); facet != qhull.endFacet();
       facet = facet.next()) {
    hull.nearest_facet = std::min(hull.nearest_facet, -facet.hyperplane().offset());
  }
  return hull;
}

}  // namespace

const ParamSpec<WrenchParams>& WrenchParams::Spec() {
  static const ParamSpec<WrenchParams> spec{
      "",
      {IntegerField(
          "cone_edges", &WrenchParams::cone_edges,
          [](const WrenchParams& p) { return p.cone_edges >= 3; }, "be at least 3")}};
  return spec;
}

std::string_view ToString(WrenchStatus status) {
  switch (status) {
    case WrenchStatus::kForceClosure:
      return "force_closure";
    case WrenchStatus::kNoContacts:
      return "no_contacts";
    case WrenchStatus::kDegenerate:
      return "degenerate";
    case WrenchStatus::kOriginOutside:
      return "origin_outside";
  }
  return "?";
}

WrenchQuality EvaluateWrenchQuality(const std::vector<Contact>& contacts,
                                    const Eigen::Vector3d& p_OCom, double torque_radius,
                                    const WrenchParams& params) {
  DemandValidInput(contacts, p_OCom, torque_radius, params);
  WrenchQuality quality;
  if (contacts.empty()) return quality;

  const auto wrenches = EdgeWrenches(contacts, p_OCom, torque_radius, params.cone_edges);
  quality.num_wrenches = static_cast<int>(wrenches.cols());
  quality.status = WrenchStatus::kDegenerate;
  if (quality.num_wrenches < kMinHullPoints) return quality;

  for (const char* options : kQhullOptions) {
    try {
      const Hull hull = BuildHull(wrenches, options);
      quality.num_facets = hull.num_facets;
      // Closer than qhull's roundoff bound counts as on the boundary, not inside.
      if (hull.nearest_facet <= hull.roundoff) {
        quality.status = WrenchStatus::kOriginOutside;
      } else {
        quality.status = WrenchStatus::kForceClosure;
        quality.epsilon = hull.nearest_facet;
      }
      return quality;
    } catch (const orgQhull::QhullError& error) {
      if (error.errorCode() == kQhullFlatError) break;
      // Otherwise a precision error: the next option set may cope.
    }
  }
  return quality;  // qhull rejected the wrenches as degenerate with every option set
}

double FerrariCannyEpsilon(const std::vector<Contact>& contacts, const Eigen::Vector3d& p_OCom,
                           double torque_radius, const WrenchParams& params) {
  return EvaluateWrenchQuality(contacts, p_OCom, torque_radius, params).epsilon;
}

}  // namespace ge::metrics
