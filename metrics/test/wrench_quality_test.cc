#include "ge/metrics/wrench_quality.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <thread>
#include <vector>

#include "ge/core/error.h"

namespace ge::metrics {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// A 0.10 x 0.06 x 0.04 m box with its COM at the origin, gripped on its +-y faces.
const Eigen::Vector3d kHalfSize(0.05, 0.03, 0.02);
const double kRadius = kHalfSize.norm();  // m, farthest surface point from the COM

// One contact on each y face per (x, z) position, pushing into the box.
std::vector<Contact> JawGrasp(const std::vector<Eigen::Vector2d>& xz, double mu) {
  std::vector<Contact> contacts;
  for (const Eigen::Vector2d& q : xz) {
    contacts.push_back({{q.x(), kHalfSize.y(), q.y()}, -Eigen::Vector3d::UnitY(), mu});
    contacts.push_back({{q.x(), -kHalfSize.y(), q.y()}, Eigen::Vector3d::UnitY(), mu});
  }
  return contacts;
}

// The corners of a square contact patch of half size h (m) centred at (x, z).
std::vector<Eigen::Vector2d> Patch(double x, double z, double h) {
  return {{x - h, z - h}, {x + h, z - h}, {x + h, z + h}, {x - h, z + h}};
}

// Tilts every normal by about 1 mrad, as simulated contacts are never exactly axis-aligned.
std::vector<Contact> Perturbed(std::vector<Contact> contacts) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-1e-3, 1e-3);
  for (Contact& contact : contacts) {
    contact.n = (contact.n + Eigen::Vector3d(noise(rng), noise(rng), noise(rng))).normalized();
  }
  return contacts;
}

// Twelve frictionless contacts, two per box face in a pinwheel so that normal forces alone
// also resist torques: form closure.
std::vector<Contact> FrictionlessPinwheel() {
  std::vector<Contact> contacts;
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3;
    const int a2 = (axis + 2) % 3;
    for (int side : {1, -1}) {
      for (int s : {1, -1}) {
        Contact contact;
        contact.p[axis] = side * kHalfSize[axis];
        contact.p[a1] = s * 0.5 * kHalfSize[a1];
        contact.p[a2] = s * side * 0.3 * kHalfSize[a2];
        contact.n[axis] = -side;
        contacts.push_back(contact);
      }
    }
  }
  return contacts;
}

double Epsilon(const std::vector<Contact>& contacts, int cone_edges = 8) {
  return FerrariCannyEpsilon(contacts, Eigen::Vector3d::Zero(), kRadius, {cone_edges});
}

// The header's model, written out independently of the implementation.
Eigen::Matrix<double, 6, Eigen::Dynamic> ModelWrenches(const std::vector<Contact>& contacts,
                                                       int cone_edges) {
  std::vector<Eigen::Matrix<double, 6, 1>> wrenches;
  for (const Contact& c : contacts) {
    const Eigen::Vector3d t1 = c.n.unitOrthogonal();
    const Eigen::Vector3d t2 = c.n.cross(t1);
    for (int j = 0; j < (c.mu > 0 ? cone_edges : 1); ++j) {
      const double angle = 2 * EIGEN_PI * j / cone_edges;
      const Eigen::Vector3d f = c.n + c.mu * (std::cos(angle) * t1 + std::sin(angle) * t2);
      Eigen::Matrix<double, 6, 1> w;
      w << f, c.p.cross(f) / kRadius;
      wrenches.push_back(w);
    }
  }
  Eigen::Matrix<double, 6, Eigen::Dynamic> out(6, wrenches.size());
  for (std::size_t i = 0; i < wrenches.size(); ++i) out.col(i) = wrenches[i];
  return out;
}

// Epsilon by brute force: every 6-point subset that spans a hyperplane with all points on one
// side is a facet plane. Only for a dozen points (924 subsets of 12).
double BruteForceEpsilon(const Eigen::Matrix<double, 6, Eigen::Dynamic>& points) {
  constexpr double kTolerance = 1e-12;
  const int n = static_cast<int>(points.cols());
  std::vector<bool> chosen(n, false);
  std::fill(chosen.begin(), chosen.begin() + 6, true);
  double nearest = std::numeric_limits<double>::infinity();
  do {
    std::vector<int> idx;
    for (int i = 0; i < n; ++i) {
      if (chosen[i]) idx.push_back(i);
    }
    Eigen::Matrix<double, 5, 6> edges;
    for (int j = 0; j < 5; ++j) edges.row(j) = (points.col(idx[j + 1]) - points.col(idx[0]));
    Eigen::FullPivLU<Eigen::Matrix<double, 5, 6>> lu(edges);
    lu.setThreshold(1e-10);
    if (lu.rank() < 5) continue;
    Eigen::Matrix<double, 6, 1> normal = lu.kernel().col(0).normalized();
    double offset = normal.dot(points.col(idx[0]));
    const Eigen::VectorXd side = (normal.transpose() * points).transpose().array() - offset;
    if (side.maxCoeff() > kTolerance && side.minCoeff() < -kTolerance) continue;
    if (side.maxCoeff() > kTolerance) offset = -offset;  // make the normal point outwards
    nearest = std::min(nearest, offset);
  } while (std::prev_permutation(chosen.begin(), chosen.end()));
  return nearest > kTolerance && std::isfinite(nearest) ? nearest : 0;
}

TEST(WrenchParamsTest, DefaultsValidate) {
  EXPECT_TRUE(WrenchParams{}.IsValid());
  EXPECT_NO_THROW(WrenchParams{}.ValidateOrThrow());
}

TEST(WrenchParamsTest, RejectsFewerThanThreeConeEdges) {
  EXPECT_THAT([] { WrenchParams{2}.ValidateOrThrow(); },
              ThrowsMessage<InputError>(HasSubstr("cone_edges (2) must be at least 3")));
  EXPECT_FALSE(WrenchParams{2}.IsValid());
  EXPECT_NO_THROW(WrenchParams{3}.ValidateOrThrow());
}

TEST(WrenchStatusTest, NamesEveryStatus) {
  EXPECT_EQ(ToString(WrenchStatus::kForceClosure), "force_closure");
  EXPECT_EQ(ToString(WrenchStatus::kNoContacts), "no_contacts");
  EXPECT_EQ(ToString(WrenchStatus::kDegenerate), "degenerate");
  EXPECT_EQ(ToString(WrenchStatus::kOriginOutside), "origin_outside");
}

TEST(EpsilonTest, EmptyContactSetIsZero) {
  const WrenchQuality q = EvaluateWrenchQuality({}, Eigen::Vector3d::Zero(), kRadius, {});
  EXPECT_EQ(q.epsilon, 0);
  EXPECT_EQ(q.status, WrenchStatus::kNoContacts);
  EXPECT_EQ(q.num_wrenches, 0);
}

TEST(EpsilonTest, TwoFrictionlessPointContactsAreZero) {
  const WrenchQuality q =
      EvaluateWrenchQuality(JawGrasp({{0, 0}}, 0), Eigen::Vector3d::Zero(), kRadius, {});
  EXPECT_EQ(q.epsilon, 0);
  EXPECT_EQ(q.status, WrenchStatus::kDegenerate);
  EXPECT_EQ(q.num_wrenches, 2);  // a frictionless cone is a single ray
}

// Two point contacts cannot resist torque about the line joining them: a flat hull.
TEST(EpsilonTest, TwoFrictionalPointContactsAreFlat) {
  const WrenchQuality q =
      EvaluateWrenchQuality(JawGrasp({{0.01, 0}}, 1.0), Eigen::Vector3d::Zero(), kRadius, {});
  EXPECT_EQ(q.epsilon, 0);
  EXPECT_EQ(q.status, WrenchStatus::kDegenerate);
  EXPECT_EQ(q.num_wrenches, 16);
  EXPECT_EQ(q.num_facets, 0);
}

TEST(EpsilonTest, GrowsWithFriction) {
  const std::vector<Eigen::Vector2d> xz = {{-0.01, 0}, {0.01, 0.002}};
  const double low = Epsilon(JawGrasp(xz, 0.2));
  const double mid = Epsilon(JawGrasp(xz, 0.5));
  const double high = Epsilon(JawGrasp(xz, 1.0));
  EXPECT_GT(low, 0);
  EXPECT_LT(low, mid);
  EXPECT_LT(mid, high);
}

TEST(EpsilonTest, CentredGraspBeatsOffCentre) {
  const double centred = Epsilon(JawGrasp(Patch(0, 0, 0.01), 0.5));
  const double off_centre = Epsilon(JawGrasp(Patch(0.035, 0, 0.01), 0.5));
  EXPECT_GT(off_centre, 0);
  EXPECT_GT(centred, off_centre);
}

TEST(EpsilonTest, InvariantToContactOrder) {
  std::vector<Contact> contacts = Perturbed(JawGrasp(Patch(0.01, 0.003, 0.01), 0.4));
  const double reference = Epsilon(contacts);
  ASSERT_GT(reference, 0);
  std::mt19937 rng(3);
  for (int i = 0; i < 3; ++i) {
    std::shuffle(contacts.begin(), contacts.end(), rng);
    EXPECT_NEAR(Epsilon(contacts), reference, 1e-12 * reference);
  }
}

// Lengths only enter as (p - c) / r: scaling and moving the object changes nothing.
TEST(EpsilonTest, InvariantToObjectScaleAndPlacement) {
  const std::vector<Contact> contacts = Perturbed(JawGrasp(Patch(0.01, 0, 0.01), 0.5));
  const double reference = Epsilon(contacts);
  ASSERT_GT(reference, 0);
  constexpr double kScale = 3.7;
  const Eigen::Vector3d offset(0.4, -1.2, 0.25);  // m
  std::vector<Contact> moved = contacts;
  for (Contact& contact : moved) contact.p = kScale * contact.p + offset;
  EXPECT_NEAR(FerrariCannyEpsilon(moved, offset, kScale * kRadius, {}), reference,
              1e-12 * reference);
}

// The hull can only grow with more wrenches: a contact superset, or a 16-edge cone whose
// edges include the 8-edge cone's.
TEST(EpsilonTest, NeverDecreasesWithMoreWrenches) {
  const std::vector<Contact> four = Perturbed(JawGrasp({{-0.01, 0}, {0.01, 0.002}}, 0.5));
  std::vector<Contact> six = four;
  for (const Contact& extra : Perturbed(JawGrasp({{0.0, -0.01}}, 0.5))) six.push_back(extra);
  EXPECT_GT(Epsilon(six), Epsilon(four));
  EXPECT_GE(Epsilon(four, 16), Epsilon(four, 8));
}

// The header's advice to callers: a patch's interior points change nothing.
TEST(EpsilonTest, InteriorPatchPointsAddNothing) {
  // Tilted so that no normal is axis-aligned, as in a simulation.
  const Eigen::Matrix3d R_WO =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const auto tilted = [&R_WO](std::vector<Contact> contacts) {
    for (Contact& contact : contacts) {
      contact.p = R_WO * contact.p;
      contact.n = R_WO * contact.n;
    }
    return contacts;
  };
  std::vector<Eigen::Vector2d> points = Patch(0.01, 0, 0.01);
  const double corners_only = Epsilon(tilted(JawGrasp(points, 0.5)));
  points.push_back({0.01, 0});
  points.push_back({0.015, 0.005});
  EXPECT_NEAR(Epsilon(tilted(JawGrasp(points, 0.5))), corners_only, 1e-12 * corners_only);
  EXPECT_GT(corners_only, 0);
}

TEST(EpsilonTest, MatchesBruteForceHull) {
  const std::vector<std::vector<Contact>> grasps = {
      FrictionlessPinwheel(),                                       // exactly coplanar wrenches
      Perturbed(FrictionlessPinwheel()),                            // generic
      Perturbed(JawGrasp({{-0.01, 0.005}, {0.012, -0.004}}, 0.6)),  // 4 contacts x 3 edges
  };
  for (const std::vector<Contact>& contacts : grasps) {
    const double expected = BruteForceEpsilon(ModelWrenches(contacts, 3));
    ASSERT_GT(expected, 0);
    EXPECT_NEAR(Epsilon(contacts, 3), expected, 1e-12 * expected);
  }
}

TEST(EpsilonTest, OriginOutsideIsZero) {
  // Only the +y face is pushed: no contact resists a force along -y.
  std::vector<Contact> one_side;
  for (const Contact& contact : Perturbed(JawGrasp(Patch(0, 0, 0.01), 0.5))) {
    if (contact.p.y() > 0) one_side.push_back(contact);
  }
  const WrenchQuality q = EvaluateWrenchQuality(one_side, Eigen::Vector3d::Zero(), kRadius, {});
  EXPECT_EQ(q.status, WrenchStatus::kOriginOutside);
  EXPECT_EQ(q.epsilon, 0);
  EXPECT_GT(q.num_facets, 0);
}

TEST(EpsilonTest, ReportsHullFigures) {
  const WrenchQuality q =
      EvaluateWrenchQuality(JawGrasp(Patch(0, 0, 0.01), 0.5), Eigen::Vector3d::Zero(), kRadius, {});
  EXPECT_EQ(q.status, WrenchStatus::kForceClosure);
  EXPECT_EQ(q.num_wrenches, 64);
  EXPECT_GT(q.num_facets, 0);
  EXPECT_EQ(q.epsilon, Epsilon(JawGrasp(Patch(0, 0, 0.01), 0.5)));
}

TEST(EpsilonTest, ConcurrentCallsAgree) {
  const std::vector<Contact> contacts = Perturbed(JawGrasp({{-0.01, 0}, {0.01, 0.002}}, 0.5));
  const double reference = Epsilon(contacts);
  std::vector<double> results(4);
  std::vector<std::thread> threads;
  for (double& result : results) {
    threads.emplace_back([&contacts, &result] {
      for (int i = 0; i < 5; ++i) result = Epsilon(contacts);
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (double result : results) EXPECT_EQ(result, reference);
}

// Closed forms. Notation: a wrench is w = [f; (p - c) x f / r]; the grasp wrench space is the
// hull H of the edge wrenches; epsilon = min over unit u of h(u), h(u) = max over w of u.w
// (the support function of H: its minimum over the sphere is the distance to the nearest
// facet). Two point contacts, one per jaw, always give 0 (torque about their line; see
// TwoFrictionalPointContactsAreFlat), so the closed forms below are for cube grasps.

// A cube of half side a, centre c, pressed frictionlessly at two points on each face: on
// the x faces at (+-a, 0, +-d), on the y faces at (+-d, +-a, 0), on the z faces at
// (0, +-d, +-a), each pushing inwards (relative to c).
std::vector<Contact> FrictionlessCubePairs(const Eigen::Vector3d& c, double a, double d) {
  std::vector<Contact> contacts;
  for (int axis = 0; axis < 3; ++axis) {
    const int lever = (axis + 2) % 3;  // the x lines are offset along z, y along x, z along y
    for (double side : {1.0, -1.0}) {
      for (double s : {1.0, -1.0}) {
        Contact contact;
        contact.p = c;
        contact.p[axis] += side * a;
        contact.p[lever] += s * d;
        contact.n = Eigen::Vector3d::Zero();
        contact.n[axis] = -side;
        contact.mu = 0;
        contacts.push_back(contact);
      }
    }
  }
  return contacts;
}

// With delta = d / r, the x-face wrenches are [+-e_x; +-delta e_y] (all four sign pairs):
// p x n = (+-a, 0, +-d) x (-+e_x) has only a y part, of size d. So they are the corners of
// the rectangle [-1, 1] x [-delta, delta] in the plane (f_x, tau_y), whose inradius is
// min(1, delta). Likewise the y faces in (f_y, tau_z) and the z faces in (f_z, tau_x). H
// is the free sum of three such rectangles in orthogonal planes, so h(u) = max_k h_k(u_k)
// over the parts u_k of u in each plane, h_k(u_k) >= min(1, delta) |u_k|, and
// sum |u_k|^2 = 1 gives max_k |u_k| >= 1 / sqrt(3), with equality when every u_k has that
// length along its rectangle's nearest edge normal: epsilon = min(1, d / r) / sqrt(3).
TEST(EpsilonClosedFormTest, FrictionlessCubeWithTwoContactsPerFace) {
  constexpr double kA = 0.04;  // m, half side
  const Eigen::Vector3d centre(0.2, -0.1, 0.3);
  const std::vector<Contact> contacts = FrictionlessCubePairs(centre, kA, 0.5 * kA);
  // The cube's own torque radius (centre to corner): delta = 1 / (2 sqrt(3)) and
  // epsilon = 1 / 6, torque-limited.
  const double r = std::sqrt(3.0) * kA;
  const WrenchQuality q = EvaluateWrenchQuality(contacts, centre, r, {});
  EXPECT_EQ(q.status, WrenchStatus::kForceClosure);
  EXPECT_EQ(q.num_wrenches, 12);  // one ray per frictionless contact, whatever cone_edges
  EXPECT_NEAR(q.epsilon, 1.0 / 6, 1e-6);
  // A torque radius shorter than the levers (r = d / 2, so delta = 2): force-limited, the
  // rectangles are 2 x 4 and epsilon = 1 / sqrt(3).
  EXPECT_NEAR(FerrariCannyEpsilon(contacts, centre, 0.25 * kA, {}), 1 / std::sqrt(3.0), 1e-6);
}

// A cube of half side a, centre c, pressed at its six face centres with friction mu.
std::vector<Contact> CubeFaceCentres(const Eigen::Vector3d& c, double a, double mu) {
  std::vector<Contact> contacts;
  for (int axis = 0; axis < 3; ++axis) {
    for (double side : {1.0, -1.0}) {
      const Eigen::Vector3d n = -side * Eigen::Vector3d::Unit(axis);
      contacts.push_back({c - a * n, n, mu});
    }
  }
  return contacts;
}

// Four cone edges: t1 = n.unitOrthogonal() and t2 = n x t1 are cube axes here, so a contact
// with inward normal s e_i (at c - s a e_i) has the edges f = s e_i + q mu e_j (q = +-1,
// j != i), and with alpha = a mu / r its wrenches are
//   w = [s e_i + q mu e_j; -s q eps_ijk alpha e_k]   (k the third axis).
// Upper bound: every torque is +-alpha along one axis and every u = [0; t] sees only it,
// so u = [0; (1, 1, 1) / sqrt(3)] gives h(u) = alpha / sqrt(3).
// Lower bound, for u = [f; t]: of the wrenches with torque along e_k, choosing s q to make
// the torque term alpha |t_k| and s for the sign of the rest gives, for the pairs (i, j)
// and (j, i), alpha |t_k| + |f_i -+ mu f_j| and alpha |t_k| + |f_j +- mu f_i|. That pair of
// numbers is (f_i, f_j) turned and scaled by sqrt(1 + mu^2), so with g_k = |(f_i, f_j)|,
// m = sqrt((1 + mu^2) / 2) and rho = alpha / sqrt(3): h(u) >= max_k (alpha |t_k| + m g_k).
// Were that below rho for every k, then g_k < rho / m and t_k^2 < (rho - m g_k)^2 / alpha^2;
// summing with |f|^2 = sum g_k^2 / 2 gives
//   1 < 1 + rho sum g_k (1 / (2 m) - m / alpha^2),
// false whenever alpha^2 <= 2 m^2 = 1 + mu^2. So epsilon = alpha / sqrt(3) there; with the
// cube's own torque radius r = sqrt(3) a that holds for every mu, and epsilon = mu / 3.
TEST(EpsilonClosedFormTest, CubePressedAtItsFaceCentresIsMuOverThree) {
  constexpr double kA = 0.03;  // m, half side
  const Eigen::Vector3d centre(0.1, -0.2, 0.05);
  const double r = std::sqrt(3.0) * kA;
  for (const double mu : {0.2, 0.5, 1.0}) {
    SCOPED_TRACE("mu " + std::to_string(mu));
    const WrenchQuality q = EvaluateWrenchQuality(CubeFaceCentres(centre, kA, mu), centre, r, {4});
    EXPECT_EQ(q.status, WrenchStatus::kForceClosure);
    EXPECT_EQ(q.num_wrenches, 24);
    EXPECT_NEAR(q.epsilon, mu / 3, 1e-6);
  }
  // A torque radius of a: alpha = mu, and alpha^2 <= 1 + mu^2 still holds...
  EXPECT_NEAR(FerrariCannyEpsilon(CubeFaceCentres(centre, kA, 0.5), centre, kA, {4}),
              0.5 / std::sqrt(3.0), 1e-6);
  // ... while without friction the face centres give no torque at all: a flat hull.
  EXPECT_EQ(EvaluateWrenchQuality(CubeFaceCentres(centre, kA, 0), centre, r, {4}).status,
            WrenchStatus::kDegenerate);
}

TEST(EpsilonDeathTest, NonUnitNormalIsAnInvariant) {
  std::vector<Contact> contacts = JawGrasp({{0, 0}}, 0.5);
  contacts[0].n *= 2;
  EXPECT_DEATH(Epsilon(contacts), "internal invariant failed");
}

TEST(EpsilonDeathTest, UnvalidatedConeEdgesAreAnInvariant) {
  EXPECT_DEATH(Epsilon(JawGrasp({{0, 0}}, 0.5), 2), "params.IsValid()");
}

}  // namespace
}  // namespace ge::metrics
