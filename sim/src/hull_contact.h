#pragma once

#include <btBulletCollisionCommon.h>

#include <memory>
#include <vector>

namespace ge::sim::internal {

// The Gauss map of a hull's edges: for each of its polyhedron's unique edge directions, the
// arcs of the edges that have it, each arc joining the normals of an edge's two faces. The
// cross product of an edge of A and one of B is a face normal of their Minkowski difference
// only where A's arc crosses B's turned inside out (Gregorius, "The separating axis test
// between convex polyhedra", GDC 2013); any other axis overlaps by more than some face
// normal does, so it cannot be the axis of least overlap. Each arc is widened by `slack`
// (rad) so that faces Bullet merged as nearly coplanar, and rounding, prune nothing that
// could still win; a direction whose edges lack two faces is never pruned.
class EdgeArcs {
 public:
  EdgeArcs(const btConvexPolyhedron& hull, btScalar slack);

  struct Arc {
    btVector3 mid;    // the unit normal halfway along the arc, in the hull's frame
    btScalar cos2{};  // cos² of half the widened arc's angle
  };
  // The arcs of unique edge i are arc(k) for k in [first(i), first(i + 1)); none when the
  // direction is never pruned (always(i)).
  int first(int i) const { return first_[i]; }
  const Arc& arc(int k) const { return arcs_[k]; }
  int size() const { return static_cast<int>(arcs_.size()); }
  bool always(int i) const { return always_[i]; }

 private:
  std::vector<Arc> arcs_;
  std::vector<int> first_;  // arcs_ of unique edge i: [first_[i], first_[i + 1])
  std::vector<bool> always_;
};

// A convex hull with polyhedral features and their EdgeArcs, which the contact algorithms
// below find through the shape's user pointer.
class FeatureHull : public btConvexHullShape {
 public:
  // Arcs widened by 0.1 rad (5.7°): twice the 2.6° within which Bullet merges faces.
  static constexpr btScalar kArcSlack = 0.1f;

  // Computes the features; call once the points and the margin are set.
  void InitializeFeatures();

 private:
  std::unique_ptr<EdgeArcs> arcs_;
};

// Bullet's separating-axis test between two convex polyhedra (the one
// btPolyhedralContactClipping::findSeparatingAxis does): the same candidate axes in the same
// order, the same skips and the same arithmetic, so the same answer and contacts to the bit.
// It moves each hull's vertices into the world once per call; Bullet moves them once per
// axis tested, which was 80 % of an episode with cutout jaws. Returns false when an axis
// separates the hulls; else sets *sep to the axis of least overlap (pointing from B to A) and
// reports an edge-edge contact to `out` when two edges make that axis.
// Given both hulls' EdgeArcs, it skips the edge pairs that make no face of the Minkowski
// difference: a pair of a rotor cap's hulls takes 2.3x less time. The answer is then Bullet's
// but where two axes a hair apart overlap the same to the last bit: in the reference scenes,
// 2 of the cutout jaw's 181 episodes on the belt's rotor cap moved (ε by 0.00003 and 0.008,
// verdicts the same), and the Dolt bin's first fill moved.
bool FindSeparatingAxis(const btConvexPolyhedron& a, const btConvexPolyhedron& b,
                        const btTransform& X_WA, const btTransform& X_WB, btVector3* sep,
                        btDiscreteCollisionDetectorInterface::Result& out,
                        const EdgeArcs* arcs_a = nullptr, const EdgeArcs* arcs_b = nullptr);

// Our contact algorithms, for one world whose dispatcher uses the separating-axis test
// (m_enableSatConvex):
// - two btConvexHullShapes with polyhedral features collide by the test above and Bullet's
//   own contact clipping, exactly as Bullet's convex algorithm does;
// - a hull against a static plane is Bullet's algorithm, except where the hull's bounding box
//   is farther from the plane than a contact reaches: Bullet finds nothing there, yet with
//   multipoint iterations it searches the hull's vertices four times every step (once, and
//   three more because the first found nothing); this finds nothing at once.
// Every other pair, and a hull pair without polyhedral features, keeps the configuration's
// algorithm. Make it from the world's configuration and Register it with its dispatcher; it
// must outlive the dispatcher.
class ContactAlgorithms {
 public:
  explicit ContactAlgorithms(btCollisionConfiguration* config);
  ~ContactAlgorithms();
  ContactAlgorithms(const ContactAlgorithms&) = delete;
  ContactAlgorithms& operator=(const ContactAlgorithms&) = delete;

  void Register(btCollisionDispatcher* dispatcher);

 private:
  class CreateFunc;
  struct Pair {
    int type0, type1;
    std::unique_ptr<CreateFunc> create;
  };
  std::vector<Pair> pairs_;
};

}  // namespace ge::sim::internal
