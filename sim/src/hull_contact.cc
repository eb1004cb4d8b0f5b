#include "hull_contact.h"

#include <BulletCollision/CollisionDispatch/btActivatingCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btConvexConvexAlgorithm.h>
#include <BulletCollision/CollisionShapes/btConvexPolyhedron.h>
#include <BulletCollision/NarrowPhaseCollision/btPolyhedralContactClipping.h>

#include <algorithm>
#include <cfloat>
#include <map>
#include <tuple>
#include <utility>
#include <vector>

namespace ge::sim::internal {
namespace {

// The first i < n with d[i] == value, or n.
int FirstEqual(const btScalar* d, int n, btScalar value) {
  int i = 0;
  while (i < n && !(d[i] == value)) ++i;
  return i;
}

// A hull's vertices in the world, as three coordinate arrays, moved there on first use. The
// arrays are the thread's, reused from call to call.
class WorldVertices {
 public:
  WorldVertices(const btConvexPolyhedron& hull, const btTransform& X_W, std::vector<btScalar>* xyz)
      : hull_(hull), X_W_(X_W), xyz_(*xyz) {}

  // The least and the greatest projection of a vertex on `dir`, each with the first vertex
  // that has it: btConvexPolyhedron::project's answer, from the same products. Least and
  // greatest are exact in any order, so four lanes look for them; the first vertex that
  // has each value is then Bullet's (and its product Bullet's bits, were it a signed zero).
  void Project(const btVector3& dir, btScalar* lo, btScalar* hi, btVector3* at_lo,
               btVector3* at_hi) {
    const int n = hull_.m_vertices.size();
    if (!moved_) Move(n);
    const btScalar* x = xyz_.data();
    const btScalar* y = x + n;
    const btScalar* z = y + n;
    btScalar* d = xyz_.data() + 3 * n;
    for (int i = 0; i < n; ++i) d[i] = x[i] * dir.x() + y[i] * dir.y() + z[i] * dir.z();
    btScalar lane_lo[4] = {FLT_MAX, FLT_MAX, FLT_MAX, FLT_MAX};
    btScalar lane_hi[4] = {-FLT_MAX, -FLT_MAX, -FLT_MAX, -FLT_MAX};
    for (int i = 0; i < n; i += 4) {
      for (int k = 0; k < 4 && i + k < n; ++k) {
        lane_lo[k] = d[i + k] < lane_lo[k] ? d[i + k] : lane_lo[k];
        lane_hi[k] = d[i + k] > lane_hi[k] ? d[i + k] : lane_hi[k];
      }
    }
    btScalar least = lane_lo[0];
    btScalar greatest = lane_hi[0];
    for (int k = 1; k < 4; ++k) {
      least = lane_lo[k] < least ? lane_lo[k] : least;
      greatest = lane_hi[k] > greatest ? lane_hi[k] : greatest;
    }
    const int i_lo = FirstEqual(d, n, least);
    const int i_hi = FirstEqual(d, n, greatest);
    *lo = FLT_MAX;
    *hi = -FLT_MAX;
    if (i_lo < n) {
      *lo = d[i_lo];
      at_lo->setValue(x[i_lo], y[i_lo], z[i_lo]);
    }
    if (i_hi < n) {
      *hi = d[i_hi];
      at_hi->setValue(x[i_hi], y[i_hi], z[i_hi]);
    }
  }

 private:
  void Move(int n) {
    xyz_.resize(4 * static_cast<size_t>(n));  // x, y, z, and the products of Project
    for (int i = 0; i < n; ++i) {
      const btVector3 p = X_W_ * hull_.m_vertices[i];
      xyz_[i] = p.x();
      xyz_[n + i] = p.y();
      xyz_[2 * n + i] = p.z();
    }
    moved_ = true;
  }

  const btConvexPolyhedron& hull_;
  const btTransform& X_W_;
  std::vector<btScalar>& xyz_;
  bool moved_{false};
};

// The overlap of the two hulls along `axis` and its witness points, or false when the axis
// separates them.
bool Overlap(WorldVertices* a, WorldVertices* b, const btVector3& axis, btScalar* depth,
             btVector3* witness_a, btVector3* witness_b) {
  btScalar lo_a, hi_a, lo_b, hi_b;
  btVector3 at_lo_a, at_hi_a, at_lo_b, at_hi_b;
  a->Project(axis, &lo_a, &hi_a, &at_lo_a, &at_hi_a);
  b->Project(axis, &lo_b, &hi_b, &at_lo_b, &at_hi_b);
  if (hi_a < lo_b || hi_b < lo_a) return false;
  const btScalar d0 = hi_a - lo_b;
  const btScalar d1 = hi_b - lo_a;
  if (d0 < d1) {
    *depth = d0;
    *witness_a = at_hi_a;
    *witness_b = at_lo_b;
  } else {
    *depth = d1;
    *witness_a = at_lo_a;
    *witness_b = at_hi_b;
  }
  return true;
}

// R^T v, summed as Bullet sums it.
btVector3 ToLocal(const btMatrix3x3& R, const btVector3& v) {
  return {R[0].x() * v.x() + R[1].x() * v.y() + R[2].x() * v.z(),
          R[0].y() * v.x() + R[1].y() * v.y() + R[2].y() * v.z(),
          R[0].z() * v.x() + R[1].z() * v.y() + R[2].z() * v.z()};
}

// A hull's inner radius along a local axis: the support of its inscribed box, at least its
// inscribed sphere.
btScalar InnerRadius(const btConvexPolyhedron& hull, const btVector3& axis_local) {
  const btVector3& e = hull.m_extents;
  const btScalar r = (axis_local.x() < 0 ? -e.x() : e.x()) * axis_local.x() +
                     (axis_local.y() < 0 ? -e.y() : e.y()) * axis_local.y() +
                     (axis_local.z() < 0 ? -e.z() : e.z()) * axis_local.z();
  return r > hull.m_radius ? r : hull.m_radius;
}

// Bullet's cheap skip: an axis whose overlap of the hulls' inner shapes already exceeds the
// least overlap found cannot be the axis of least overlap.
bool MayBeatLeast(const btTransform& X_WA, const btTransform& X_WB, const btVector3& delta,
                  const btVector3& axis, const btConvexPolyhedron& a, const btConvexPolyhedron& b,
                  btScalar least) {
  const btScalar dp = delta.dot(axis);
  // The inscribed spheres first: each inner radius is at least its sphere's, rounding keeps
  // order, and dp >= 0 (the axis points from B to A), so when the spheres overlap by more
  // than `least`, Bullet's inner shapes do too, and the two rotations are not needed.
  if (b.m_radius + a.m_radius - dp > least) return false;
  const btScalar radii = InnerRadius(b, ToLocal(X_WB.getBasis(), axis)) +
                         InnerRadius(a, ToLocal(X_WA.getBasis(), axis));
  const btScalar d0 = radii + dp;
  const btScalar d1 = radii - dp;
  return !((d0 < d1 ? d0 : d1) > least);
}

bool NearlyZero(const btVector3& v) {
  return !(btFabs(v.x()) > 1e-6 || btFabs(v.y()) > 1e-6 || btFabs(v.z()) > 1e-6);
}

// Whether `axis`, the cross product of unique edge i of A and unique edge j of B, may be a face
// normal of the hulls' Minkowski difference: an arc of i holds ±axis and an arc of j holds
// ∓axis. `mids_*` are the arcs' mid normals in the world. The axis lies on both edges' great
// circles, so an arc holds it when it is within the arc's half angle of the arc's middle. The
// question is symmetric in A and B; the side with fewer arcs goes first, as it alone rules
// out most pairs.
bool MayMakeFace(const btVector3& axis, const EdgeArcs& arcs_a, int i, const btVector3* mids_a,
                 const EdgeArcs& arcs_b, int j, const btVector3* mids_b) {
  if (arcs_b.first(j + 1) - arcs_b.first(j) < arcs_a.first(i + 1) - arcs_a.first(i)) {
    return MayMakeFace(axis, arcs_b, j, mids_b, arcs_a, i, mids_a);
  }
  const btScalar length2 = axis.length2();
  bool plus = false;   // an arc of A holds the axis
  bool minus = false;  // an arc of A holds its opposite
  for (int k = arcs_a.first(i); k < arcs_a.first(i + 1) && !(plus && minus); ++k) {
    const btScalar t = axis.dot(mids_a[k]);
    if (t * t >= arcs_a.arc(k).cos2 * length2) (t > 0 ? plus : minus) = true;
  }
  if (!plus && !minus) return false;
  for (int k = arcs_b.first(j); k < arcs_b.first(j + 1); ++k) {
    const btScalar u = axis.dot(mids_b[k]);
    if (u * u >= arcs_b.arc(k).cos2 * length2 && (u < 0 ? plus : minus)) return true;
  }
  return false;
}

// The contact between the two edges' lines through the witness points, along their common
// normal turned to point from B to A (Bullet's edge-edge contact, with its clamps to 1e30).
void AddEdgeContact(const btVector3& witness_a, const btVector3& witness_b, const btVector3& edge_a,
                    const btVector3& edge_b, const btVector3& delta,
                    btDiscreteCollisionDetectorInterface::Result& out) {
  const btVector3 gap = witness_b - witness_a;
  const btScalar ab = btDot(edge_a, edge_b);
  const btScalar a_gap = btDot(edge_a, gap);
  const btScalar b_gap = btDot(edge_b, gap);
  const btScalar denom = 1.0f - ab * ab;
  const btScalar limit = 1e30f;
  auto clamp = [limit](btScalar t) { return t < -limit ? -limit : (t > limit ? limit : t); };
  btScalar t_a = denom == 0.0f ? 0.0f : clamp((a_gap - b_gap * ab) / denom);
  btScalar t_b = t_a * ab - b_gap;
  if (t_b < -limit || t_b > limit) {
    t_b = clamp(t_b);
    t_a = clamp(t_b * ab + a_gap);
  }
  const btVector3 on_a = edge_a * t_a;
  const btVector3 on_b = edge_b * t_b;
  btVector3 normal = gap - on_a + on_b;
  const btScalar length2 = normal.length2();
  if (!(length2 > SIMD_EPSILON)) return;
  const btScalar length = btSqrt(length2);
  normal *= 1.f / length;
  if (normal.dot(delta) < 0.f) normal *= -1.f;
  out.addContactPoint(normal, witness_b + on_b, -length);
}

// Bullet's hull-hull contact with m_enableSatConvex, on FindSeparatingAxis.
class HullHullAlgorithm : public btActivatingCollisionAlgorithm {
 public:
  HullHullAlgorithm(const btCollisionAlgorithmConstructionInfo& info,
                    const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1)
      : btActivatingCollisionAlgorithm(info, body0, body1), manifold_(info.m_manifold) {}
  ~HullHullAlgorithm() override {
    if (own_manifold_ && manifold_ != nullptr) m_dispatcher->releaseManifold(manifold_);
  }
  HullHullAlgorithm(const HullHullAlgorithm&) = delete;
  HullHullAlgorithm& operator=(const HullHullAlgorithm&) = delete;

  void processCollision(const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1, const btDispatcherInfo&,
                        btManifoldResult* out) override {
    if (manifold_ == nullptr) {
      manifold_ =
          m_dispatcher->getNewManifold(body0->getCollisionObject(), body1->getCollisionObject());
      own_manifold_ = true;
    }
    out->setPersistentManifold(manifold_);
    const btConvexPolyhedron& a = *Polyhedron(body0);
    const btConvexPolyhedron& b = *Polyhedron(body1);
    const btScalar threshold =
        manifold_->getContactBreakingThreshold() + out->m_closestPointDistanceThreshold;
    const btScalar min_distance = -1e30f;
    btVector3 sep;
    if (FindSeparatingAxis(a, b, body0->getWorldTransform(), body1->getWorldTransform(), &sep, *out,
                           Arcs(body0), Arcs(body1))) {
      clip_in_.resize(0);
      btPolyhedralContactClipping::clipHullAgainstHull(
          sep, a, b, body0->getWorldTransform(), body1->getWorldTransform(),
          min_distance - threshold, threshold, clip_in_, clip_out_, *out);
    }
    if (own_manifold_) out->refreshContactPoints();
  }

  // Discrete worlds never ask.
  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return 1;
  }

  void getAllContactManifolds(btManifoldArray& manifolds) override {
    if (own_manifold_ && manifold_ != nullptr) manifolds.push_back(manifold_);
  }

  // A FeatureHull's arcs, else null.
  static const EdgeArcs* Arcs(const btCollisionObjectWrapper* body) {
    return static_cast<const EdgeArcs*>(body->getCollisionShape()->getUserPointer());
  }

  static const btConvexPolyhedron* Polyhedron(const btCollisionObjectWrapper* body) {
    return static_cast<const btPolyhedralConvexShape*>(body->getCollisionShape())
        ->getConvexPolyhedron();
  }

 private:
  btPersistentManifold* manifold_;
  bool own_manifold_{false};
  btVertexArray clip_in_;
  btVertexArray clip_out_;
};

// A hull against a plane by Bullet's algorithm `inner`, which it owns, unless the hull's box is
// out of the contacts' reach.
class HullPlaneAlgorithm : public btCollisionAlgorithm {
 public:
  HullPlaneAlgorithm(const btCollisionAlgorithmConstructionInfo& info, btCollisionAlgorithm* inner)
      : btCollisionAlgorithm(info), inner_(inner) {
    btManifoldArray manifolds;
    inner_->getAllContactManifolds(manifolds);
    if (manifolds.size() == 1) manifold_ = manifolds[0];
  }
  ~HullPlaneAlgorithm() override {
    inner_->~btCollisionAlgorithm();
    m_dispatcher->freeCollisionAlgorithm(inner_);
  }
  HullPlaneAlgorithm(const HullPlaneAlgorithm&) = delete;
  HullPlaneAlgorithm& operator=(const HullPlaneAlgorithm&) = delete;

  void processCollision(const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1, const btDispatcherInfo& info,
                        btManifoldResult* out) override {
    if (manifold_ == nullptr || !OutOfReach(body0, body1, *out)) {
      inner_->processCollision(body0, body1, info, out);
      return;
    }
    // What Bullet's algorithm does when every one of its searches finds nothing.
    out->setPersistentManifold(manifold_);
    if (manifold_->getNumContacts() > 0) out->refreshContactPoints();
  }

  btScalar calculateTimeOfImpact(btCollisionObject* body0, btCollisionObject* body1,
                                 const btDispatcherInfo& info, btManifoldResult* out) override {
    return inner_->calculateTimeOfImpact(body0, body1, info, out);
  }

  void getAllContactManifolds(btManifoldArray& manifolds) override {
    inner_->getAllContactManifolds(manifolds);
  }

 private:
  // Whether the hull's bounding box (which holds the hull and its margin) lies beyond the
  // reach of a contact above the plane, with 0.1 mm to spare for rounding. Every point Bullet
  // tries is the hull's, so it would then find none.
  bool OutOfReach(const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1,
                  const btManifoldResult& out) const {
    const bool hull_first =
        body0->getCollisionShape()->getShapeType() == CONVEX_HULL_SHAPE_PROXYTYPE;
    const btCollisionObjectWrapper* hull = hull_first ? body0 : body1;
    const btCollisionObjectWrapper* plane = hull_first ? body1 : body0;
    const auto* shape = static_cast<const btStaticPlaneShape*>(plane->getCollisionShape());
    const btTransform& X_WP = plane->getWorldTransform();
    const btVector3 n_W = X_WP.getBasis() * shape->getPlaneNormal();
    const btScalar offset_W = shape->getPlaneConstant() + n_W.dot(X_WP.getOrigin());
    btVector3 lo, hi;
    hull->getCollisionShape()->getAabb(hull->getWorldTransform(), lo, hi);
    btScalar nearest = -offset_W;
    for (int i = 0; i < 3; ++i) nearest += n_W[i] * (n_W[i] > 0 ? lo[i] : hi[i]);
    const btScalar reach =
        manifold_->getContactBreakingThreshold() + out.m_closestPointDistanceThreshold;
    return nearest > reach + 1e-4f;
  }

  btCollisionAlgorithm* inner_;
  btPersistentManifold* manifold_{nullptr};  // the inner algorithm's own, if it has one
};

// The dispatcher's pool hands out blocks the size of Bullet's largest algorithm.
static_assert(sizeof(HullHullAlgorithm) <= sizeof(btConvexConvexAlgorithm));
static_assert(sizeof(HullPlaneAlgorithm) <= sizeof(btConvexConvexAlgorithm));

}  // namespace

EdgeArcs::EdgeArcs(const btConvexPolyhedron& hull, btScalar slack) {
  // The faces on each edge, by its vertex pair.
  std::map<std::pair<int, int>, std::vector<int>> faces_on;
  for (int f = 0; f < hull.m_faces.size(); ++f) {
    const btAlignedObjectArray<int>& v = hull.m_faces[f].m_indices;
    for (int k = 0; k < v.size(); ++k) {
      const int v0 = v[k];
      const int v1 = v[(k + 1) % v.size()];
      faces_on[std::minmax(v0, v1)].push_back(f);
    }
  }
  const int n = hull.m_uniqueEdges.size();
  std::vector<std::vector<Arc>> arcs(n);
  std::vector<bool> always(n, false);
  for (const auto& [edge, faces] : faces_on) {
    const btVector3 dir = (hull.m_vertices[edge.second] - hull.m_vertices[edge.first]).normalized();
    // Bullet filed the edge under the first direction it matched; the arc goes with every
    // direction it matches.
    bool filed = false;
    for (int i = 0; i < n; ++i) {
      if (!NearlyZero(hull.m_uniqueEdges[i] - dir) && !NearlyZero(hull.m_uniqueEdges[i] + dir)) {
        continue;
      }
      filed = true;
      if (faces.size() != 2) {
        always[i] = true;
        continue;
      }
      const btScalar* p0 = hull.m_faces[faces[0]].m_plane;
      const btScalar* p1 = hull.m_faces[faces[1]].m_plane;
      const btVector3 n0(p0[0], p0[1], p0[2]);
      const btVector3 n1(p1[0], p1[1], p1[2]);
      const btVector3 mid = n0 + n1;
      const btScalar half = btScalar(0.5) * n0.angle(n1);
      if (!(mid.length2() > SIMD_EPSILON) || half + slack >= SIMD_HALF_PI) {
        always[i] = true;
        continue;
      }
      const btScalar c = btCos(half + slack);
      arcs[i].push_back({mid.normalized(), c * c});
    }
    if (!filed) always.assign(n, true);  // an edge Bullet's directions miss: prune nothing
  }
  // Directions within 0.02 rad of each other (a turned part's axial edges, say) pool their
  // arcs: an edge pair outside its own arcs can otherwise win by a rounding error over its
  // near twin inside them. 0.02 rad is the least that made the test's answers Bullet's on
  // 20 000 overlapping pairs of a rotor cap's hulls.
  constexpr btScalar kParallel = 0.02f;
  first_.push_back(0);
  for (int i = 0; i < n; ++i) {
    bool pruned = true;
    for (int k = 0; k < n && pruned; ++k) {
      if (hull.m_uniqueEdges[i].cross(hull.m_uniqueEdges[k]).length2() >= kParallel * kParallel) {
        continue;
      }
      pruned = !always[k] && !arcs[k].empty();
      if (pruned) arcs_.insert(arcs_.end(), arcs[k].begin(), arcs[k].end());
    }
    always_.push_back(!pruned);
    if (!pruned) arcs_.resize(first_.back());
    first_.push_back(static_cast<int>(arcs_.size()));
  }
}

void FeatureHull::InitializeFeatures() {
  initializePolyhedralFeatures();
  arcs_ = std::make_unique<EdgeArcs>(*getConvexPolyhedron(), kArcSlack);
  setUserPointer(arcs_.get());
}

bool FindSeparatingAxis(const btConvexPolyhedron& a, const btConvexPolyhedron& b,
                        const btTransform& X_WA, const btTransform& X_WB, btVector3* sep,
                        btDiscreteCollisionDetectorInterface::Result& out, const EdgeArcs* arcs_a,
                        const EdgeArcs* arcs_b) {
  thread_local std::vector<btScalar> xyz_a, xyz_b;
  thread_local btAlignedObjectArray<btVector3> edges_b;
  thread_local std::vector<btVector3> mids_a, mids_b;
  const bool prune = arcs_a != nullptr && arcs_b != nullptr;
  if (prune) {
    for (const auto& [arcs, X_W, mids] :
         {std::tuple(arcs_a, &X_WA, &mids_a), std::tuple(arcs_b, &X_WB, &mids_b)}) {
      mids->resize(arcs->size());
      for (int k = 0; k < arcs->size(); ++k) (*mids)[k] = X_W->getBasis() * arcs->arc(k).mid;
    }
  }
  WorldVertices world_a(a, X_WA, &xyz_a);
  WorldVertices world_b(b, X_WB, &xyz_b);
  const btVector3 delta = X_WA * a.m_localCenter - X_WB * b.m_localCenter;
  btScalar least = FLT_MAX;
  // An axis turned to point from B to A; false when it separates the hulls.
  auto test = [&](btVector3 axis, btScalar* depth, btVector3* witness_a, btVector3* witness_b,
                  bool* candidate) {
    if (delta.dot(axis) < 0) axis *= -1.f;
    *candidate = MayBeatLeast(X_WA, X_WB, delta, axis, a, b, least);
    if (!*candidate) return true;
    if (!Overlap(&world_a, &world_b, axis, depth, witness_a, witness_b)) return false;
    *candidate = *depth < least;
    if (*candidate) {
      least = *depth;
      *sep = axis;
    }
    return true;
  };
  btScalar depth;
  btVector3 witness_a, witness_b;
  bool better;
  for (const auto& [hull, X_W] : {std::pair(&a, &X_WA), std::pair(&b, &X_WB)}) {
    for (int i = 0; i < hull->m_faces.size(); ++i) {
      const btScalar* plane = hull->m_faces[i].m_plane;
      const btVector3 normal = X_W->getBasis() * btVector3(plane[0], plane[1], plane[2]);
      if (!test(normal, &depth, &witness_a, &witness_b, &better)) return false;
    }
  }
  edges_b.resize(b.m_uniqueEdges.size());
  for (int j = 0; j < b.m_uniqueEdges.size(); ++j)
    edges_b[j] = X_WB.getBasis() * b.m_uniqueEdges[j];
  bool edge_contact = false;
  btVector3 edge_a, edge_b, edge_witness_a, edge_witness_b;
  for (int i = 0; i < a.m_uniqueEdges.size(); ++i) {
    const btVector3 e_a = X_WA.getBasis() * a.m_uniqueEdges[i];
    for (int j = 0; j < edges_b.size(); ++j) {
      btVector3 cross = e_a.cross(edges_b[j]);
      if (NearlyZero(cross)) continue;
      if (prune && !arcs_a->always(i) && !arcs_b->always(j) &&
          !MayMakeFace(cross, *arcs_a, i, mids_a.data(), *arcs_b, j, mids_b.data())) {
        continue;
      }
      cross = cross.normalize();
      if (!test(cross, &depth, &witness_a, &witness_b, &better)) return false;
      if (!better) continue;
      edge_contact = true;
      edge_a = e_a;
      edge_b = edges_b[j];
      edge_witness_a = witness_a;
      edge_witness_b = witness_b;
    }
  }
  if (edge_contact) AddEdgeContact(edge_witness_a, edge_witness_b, edge_a, edge_b, delta, out);
  if (delta.dot(*sep) < 0.0f) *sep = -*sep;
  return true;
}

namespace {

btCollisionAlgorithm* MakeHullHull(btCollisionAlgorithmConstructionInfo& info,
                                   const btCollisionObjectWrapper* body0,
                                   const btCollisionObjectWrapper* body1,
                                   btCollisionAlgorithmCreateFunc* fallback) {
  const bool hulls = body0->getCollisionShape()->getShapeType() == CONVEX_HULL_SHAPE_PROXYTYPE &&
                     body1->getCollisionShape()->getShapeType() == CONVEX_HULL_SHAPE_PROXYTYPE &&
                     HullHullAlgorithm::Polyhedron(body0) != nullptr &&
                     HullHullAlgorithm::Polyhedron(body1) != nullptr;
  if (!hulls) return fallback->CreateCollisionAlgorithm(info, body0, body1);
  void* memory = info.m_dispatcher1->allocateCollisionAlgorithm(sizeof(HullHullAlgorithm));
  return new (memory) HullHullAlgorithm(info, body0, body1);
}

btCollisionAlgorithm* MakeHullPlane(btCollisionAlgorithmConstructionInfo& info,
                                    const btCollisionObjectWrapper* body0,
                                    const btCollisionObjectWrapper* body1,
                                    btCollisionAlgorithmCreateFunc* fallback) {
  btCollisionAlgorithm* inner = fallback->CreateCollisionAlgorithm(info, body0, body1);
  void* memory = info.m_dispatcher1->allocateCollisionAlgorithm(sizeof(HullPlaneAlgorithm));
  return new (memory) HullPlaneAlgorithm(info, inner);
}

}  // namespace

// Makes one of our algorithms for a pair of shape types, with the configuration's own for
// that pair to fall back on.
class ContactAlgorithms::CreateFunc : public btCollisionAlgorithmCreateFunc {
 public:
  using Make = btCollisionAlgorithm* (*)(btCollisionAlgorithmConstructionInfo&,
                                         const btCollisionObjectWrapper*,
                                         const btCollisionObjectWrapper*,
                                         btCollisionAlgorithmCreateFunc*);
  CreateFunc(Make make, btCollisionAlgorithmCreateFunc* fallback)
      : make_(make), fallback_(fallback) {}
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& info,
                                                 const btCollisionObjectWrapper* body0,
                                                 const btCollisionObjectWrapper* body1) override {
    return make_(info, body0, body1, fallback_);
  }

 private:
  Make make_;
  btCollisionAlgorithmCreateFunc* fallback_;
};

ContactAlgorithms::ContactAlgorithms(btCollisionConfiguration* config) {
  const auto add = [&](int type0, int type1, CreateFunc::Make make) {
    pairs_.push_back({type0, type1,
                      std::make_unique<CreateFunc>(
                          make, config->getCollisionAlgorithmCreateFunc(type0, type1))});
  };
  add(CONVEX_HULL_SHAPE_PROXYTYPE, CONVEX_HULL_SHAPE_PROXYTYPE, MakeHullHull);
  add(CONVEX_HULL_SHAPE_PROXYTYPE, STATIC_PLANE_PROXYTYPE, MakeHullPlane);
  add(STATIC_PLANE_PROXYTYPE, CONVEX_HULL_SHAPE_PROXYTYPE, MakeHullPlane);
}

ContactAlgorithms::~ContactAlgorithms() = default;

void ContactAlgorithms::Register(btCollisionDispatcher* dispatcher) {
  for (const Pair& p : pairs_) {
    dispatcher->registerCollisionCreateFunc(p.type0, p.type1, p.create.get());
  }
}

}  // namespace ge::sim::internal
