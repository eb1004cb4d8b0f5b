#pragma once

// Grasp wrench-space quality: the Ferrari-Canny epsilon (SPEC §2.6, §4).
//
// Model (Ferrari & Canny 1992, "L1" / sum of unit normal forces):
//  - each contact is a hard point contact with Coulomb friction mu; its cone is linearised
//    with k edges f_j = n + mu (cos(2 pi j / k) t1 + sin(2 pi j / k) t2), t1 =
//    n.unitOrthogonal() and t2 = n x t1 (Eigen), so every edge has a unit normal component
//    (a frictionless contact contributes the single edge n);
//  - each edge gives the wrench w_j = [f_j; (p - c) x f_j / r], with c the object's centre of
//    mass and r the torque scale radius (largest COM-to-surface distance), so force and
//    torque are both in newtons per newton of normal force, and epsilon is dimensionless
//    and invariant to the object's size and placement;
//  - the grasp wrench space is the convex hull of all edge wrenches (total normal force at
//    most 1 N), and epsilon is the distance from the origin to its nearest facet: the
//    largest wrench, in any direction, the grasp resists with 1 N of summed normal force.
// A point contact cannot resist torque about its normal, so two point contacts (one per
// jaw) always give 0: a jaw face in contact must be reported as several points (e.g. the
// corners of its contact patch).

#include <Eigen/Core>
#include <string_view>
#include <vector>

#include "ge/core/grasp.h"
#include "ge/core/params.h"

namespace ge::metrics {

// Contacts are ge::Contact (core/grasp.h): what the simulation reports.

struct WrenchParams {
  int cone_edges{8};  // edges of each linearised friction cone, >= 3

  /// The fields with their checks.
  static const ParamSpec<WrenchParams>& Spec();
  bool IsValid() const { return FirstInvalidField(Spec(), *this) == nullptr; }
  /// Throws InputError naming the field and its value.
  void ValidateOrThrow() const { ValidateParamsOrThrow(Spec(), *this); }
};

/// Why epsilon has the value it has.
enum class WrenchStatus {
  kForceClosure,   // the origin is strictly inside the hull: epsilon > 0
  kNoContacts,     // empty contact set: epsilon = 0
  kDegenerate,     // wrenches span less than 6-D (fewer than 7, or flat): epsilon = 0
  kOriginOutside,  // full-dimensional hull with the origin outside or on it: epsilon = 0
};

std::string_view ToString(WrenchStatus status);

struct WrenchQuality {
  double epsilon{0};  // dimensionless, see the model above
  WrenchStatus status{WrenchStatus::kNoContacts};
  int num_wrenches{0};  // edge wrenches handed to the hull
  int num_facets{0};    // facets of the hull as qhull left them (for reports); 0 if none
};

/// Epsilon with the hull's figures. Each call builds its own hull, so concurrent calls are
/// safe. Requires unit normals (to 1e-5), mu >= 0, torque_radius > 0 and valid params; these
/// are invariants (GE_DEMAND), not input checks. The cost grows steeply with the number of
/// wrenches: 8 contacts x 8 edges take ~8 ms (~20 ms when the normals are exactly
/// axis-aligned), 4 x 8 ~1.5 ms, a flat set ~0.1 ms; 16 x 8 ~40 ms. Keep to <= 8 contacts:
/// a wrench is linear in p, so contacts sharing n and mu add nothing inside the convex hull
/// of their points, and a planar contact patch reduces exactly to its corners.
WrenchQuality EvaluateWrenchQuality(const std::vector<Contact>& contacts,
                                    const Eigen::Vector3d& p_OCom, double torque_radius,
                                    const WrenchParams& params);

/// EvaluateWrenchQuality(...).epsilon.
double FerrariCannyEpsilon(const std::vector<Contact>& contacts, const Eigen::Vector3d& p_OCom,
                           double torque_radius, const WrenchParams& params);

}  // namespace ge::metrics
