#pragma once

#include <btBulletCollisionCommon.h>

#include <memory>
#include <vector>

namespace ge::sim::internal {

// Bullet's separating-axis test between two convex polyhedra (the one
// btPolyhedralContactClipping::findSeparatingAxis does): the same candidate axes in the same
// order, the same skips and the same arithmetic, so the same answer and contacts to the bit.
// It moves each hull's vertices into the world once per call; Bullet moves them once per
// axis tested, which was 80 % of an episode with cutout jaws. Returns false when an axis
// separates the hulls; else sets *sep to the axis of least overlap (pointing from B to A) and
// reports an edge-edge contact to `out` when two edges make that axis.
bool FindSeparatingAxis(const btConvexPolyhedron& a, const btConvexPolyhedron& b,
                        const btTransform& X_WA, const btTransform& X_WB, btVector3* sep,
                        btDiscreteCollisionDetectorInterface::Result& out);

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
