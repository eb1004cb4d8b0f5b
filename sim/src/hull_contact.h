#pragma once

#include <btBulletCollisionCommon.h>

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

// Collides two btConvexHullShapes with polyhedral features by the test above and Bullet's own
// contact clipping, exactly as Bullet's convex algorithm does with m_enableSatConvex; other
// pairs get `fallback`'s algorithm. Register it with the dispatcher for hull-hull pairs.
class HullContactCreateFunc : public btCollisionAlgorithmCreateFunc {
 public:
  explicit HullContactCreateFunc(btCollisionAlgorithmCreateFunc* fallback) : fallback_(fallback) {}
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& info,
                                                 const btCollisionObjectWrapper* body0,
                                                 const btCollisionObjectWrapper* body1) override;

 private:
  btCollisionAlgorithmCreateFunc* fallback_;
};

// A hull against a static plane: Bullet's own algorithm (`fallback`'s), except where the
// hull's bounding box is farther from the plane than a contact reaches. There Bullet finds
// nothing, yet with multipoint iterations it runs four support searches over the hull's
// vertices every step (one, and three more because the one found nothing); this finds
// nothing at once. Register it for both orders of the pair, each with its fallback.
class HullPlaneCreateFunc : public btCollisionAlgorithmCreateFunc {
 public:
  explicit HullPlaneCreateFunc(btCollisionAlgorithmCreateFunc* fallback) : fallback_(fallback) {}
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& info,
                                                 const btCollisionObjectWrapper* body0,
                                                 const btCollisionObjectWrapper* body1) override;

 private:
  btCollisionAlgorithmCreateFunc* fallback_;
};

}  // namespace ge::sim::internal
