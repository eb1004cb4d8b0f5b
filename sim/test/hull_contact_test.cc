#include "hull_contact.h"

#include <BulletCollision/CollisionShapes/btConvexPolyhedron.h>
#include <BulletCollision/NarrowPhaseCollision/btPolyhedralContactClipping.h>
#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "gtest/gtest.h"

namespace ge::sim::internal {
namespace {

// Every contact reported, as given.
struct Contacts : btDiscreteCollisionDetectorInterface::Result {
  struct Contact {
    btVector3 normal, point;
    btScalar depth;
  };
  void setShapeIdentifiersA(int, int) override {}
  void setShapeIdentifiersB(int, int) override {}
  void addContactPoint(const btVector3& normal, const btVector3& point, btScalar depth) override {
    all.push_back({normal, point, depth});
  }
  std::vector<Contact> all;
};

// The number's bits: a signed zero or a NaN payload counts as a difference.
std::uint32_t Bits(btScalar x) {
  static_assert(sizeof(btScalar) == sizeof(std::uint32_t));
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof(bits));
  return bits;
}

bool SameBits(const btVector3& u, const btVector3& v) {
  return Bits(u.x()) == Bits(v.x()) && Bits(u.y()) == Bits(v.y()) && Bits(u.z()) == Bits(v.z());
}

std::unique_ptr<FeatureHull> Hull(const std::vector<btVector3>& points) {
  auto hull = std::make_unique<FeatureHull>();
  for (const btVector3& p : points) hull->addPoint(p, false);
  hull->setMargin(0);
  hull->recalcLocalAabb();
  hull->InitializeFeatures();
  return hull;
}

const EdgeArcs& Arcs(const btConvexHullShape& hull) {
  return *static_cast<const EdgeArcs*>(hull.getUserPointer());
}

// A jaw's piece (a box), a part's piece (a 48-sided prism, as a turned part's hulls are), a
// ball of 64 points (whose faces Bullet merges where they are within 2.6° of each other) and
// random blobs of 8-40 points, posed near each other: touching, overlapping and apart.
std::vector<std::unique_ptr<FeatureHull>> Shapes(std::mt19937* rng) {
  std::vector<std::unique_ptr<FeatureHull>> shapes;
  std::vector<btVector3> box;
  for (int i = 0; i < 8; ++i) {
    box.emplace_back(i & 1 ? 0.01f : -0.01f, i & 2 ? 0.0025f : -0.0025f, i & 4 ? 0.05f : -0.05f);
  }
  shapes.push_back(Hull(box));
  std::vector<btVector3> prism;
  for (int i = 0; i < 48; ++i) {
    const float angle = 2 * SIMD_PI * static_cast<float>(i) / 48;
    for (float z : {-0.02f, 0.02f}) {
      prism.emplace_back(0.0175f * std::cos(angle), 0.0175f * std::sin(angle), z);
    }
  }
  shapes.push_back(Hull(prism));
  std::normal_distribution<float> normal(0, 1);
  std::vector<btVector3> ball;
  for (int i = 0; i < 64; ++i) {
    ball.push_back(0.015f * btVector3(normal(*rng), normal(*rng), normal(*rng)).normalized());
  }
  shapes.push_back(Hull(ball));
  std::uniform_real_distribution<float> coordinate(-0.02f, 0.02f);
  std::uniform_int_distribution<int> count(8, 40);
  for (int s = 0; s < 6; ++s) {
    std::vector<btVector3> blob;
    for (int i = count(*rng); i > 0; --i) {
      blob.emplace_back(coordinate(*rng), coordinate(*rng), coordinate(*rng));
    }
    shapes.push_back(Hull(blob));
  }
  return shapes;
}

btTransform RandomPose(std::mt19937* rng, float reach) {
  std::normal_distribution<float> normal(0, 1);
  std::uniform_real_distribution<float> offset(-reach, reach);
  const btVector3 axis(normal(*rng), normal(*rng), normal(*rng));
  return btTransform(btQuaternion(axis.normalized(), offset(*rng) * 100),
                     btVector3(offset(*rng), offset(*rng), offset(*rng)));
}

// The whole point of the test above is to be Bullet's test, bit for bit, only faster; and so
// with the edge pairs that make no face of the Minkowski difference skipped.
TEST(HullContactTest, FindsBulletsAxisAndContactsToTheBit) {
  std::mt19937 rng(7);
  const auto shapes = Shapes(&rng);
  int overlapping = 0;
  int apart = 0;
  int edge_contacts = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const FeatureHull& hull_a = *shapes[trial % shapes.size()];
    const FeatureHull& hull_b = *shapes[(trial / shapes.size()) % shapes.size()];
    const btConvexPolyhedron& a = *hull_a.getConvexPolyhedron();
    const btConvexPolyhedron& b = *hull_b.getConvexPolyhedron();
    const btTransform X_WA = RandomPose(&rng, 0.02f);
    const btTransform X_WB = RandomPose(&rng, 0.02f);
    btVector3 bullet_sep(0, 0, 0);
    Contacts bullet;
    const bool bullet_found =
        btPolyhedralContactClipping::findSeparatingAxis(a, b, X_WA, X_WB, bullet_sep, bullet);
    (bullet_found ? overlapping : apart) += 1;
    edge_contacts += static_cast<int>(bullet.all.size());
    for (const bool prune : {false, true}) {
      btVector3 our_sep(0, 0, 0);
      Contacts ours;
      const bool found =
          prune ? FindSeparatingAxis(a, b, X_WA, X_WB, &our_sep, ours, &Arcs(hull_a), &Arcs(hull_b))
                : FindSeparatingAxis(a, b, X_WA, X_WB, &our_sep, ours);
      ASSERT_EQ(found, bullet_found) << "trial " << trial << " prune " << prune;
      if (found) {
        ASSERT_TRUE(SameBits(our_sep, bullet_sep)) << "trial " << trial << " prune " << prune;
      }
      ASSERT_EQ(ours.all.size(), bullet.all.size()) << "trial " << trial << " prune " << prune;
      for (size_t i = 0; i < ours.all.size(); ++i) {
        EXPECT_TRUE(SameBits(ours.all[i].normal, bullet.all[i].normal)) << "trial " << trial;
        EXPECT_TRUE(SameBits(ours.all[i].point, bullet.all[i].point)) << "trial " << trial;
        EXPECT_EQ(Bits(ours.all[i].depth), Bits(bullet.all[i].depth));
      }
    }
  }
  // Both answers and the edge-edge contact were exercised.
  EXPECT_GT(overlapping, 500);
  EXPECT_GT(apart, 500);
  EXPECT_GT(edge_contacts, 50);
}

// Two tumbling compounds of hulls dropped on a plane and onto each other, once with Bullet's
// algorithms and once with ours: the same motion to the bit.
class DropWorld {
 public:
  DropWorld(const std::vector<std::unique_ptr<FeatureHull>>& hulls, bool ours) {
    world_.getDispatchInfo().m_enableSatConvex = true;
    config_.setPlaneConvexMultipointIterations();
    if (ours) contacts_.Register(&dispatcher_);
    world_.setGravity(btVector3(0, 0, -9.81f));
    Add(&plane_, btTransform::getIdentity(), 0);
    for (int b = 0; b < 2; ++b) {
      auto compound = std::make_unique<btCompoundShape>();
      for (size_t i = 0; i < hulls.size(); ++i) {
        compound->addChildShape(
            btTransform(btQuaternion::getIdentity(), btVector3(0.03f * i, 0.01f * b, 0)),
            hulls[i].get());
      }
      Add(compound.get(),
          btTransform(btQuaternion(btVector3(1, 2, 3).normalized(), 0.4f + b),
                      btVector3(0.01f * b, 0, 0.05f + 0.06f * b)),
          1);
      compounds_.push_back(std::move(compound));
    }
  }
  ~DropWorld() {
    for (auto& body : bodies_) world_.removeRigidBody(body.get());
  }
  // Every body's pose after `steps` steps of 1/240 s.
  std::vector<btTransform> Run(int steps) {
    for (int i = 0; i < steps; ++i) world_.stepSimulation(1.0f / 240, 0);
    std::vector<btTransform> poses;
    for (auto& body : bodies_) poses.push_back(body->getWorldTransform());
    return poses;
  }

 private:
  void Add(btCollisionShape* shape, const btTransform& X, btScalar mass) {
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(mass, inertia);
    bodies_.push_back(std::make_unique<btRigidBody>(
        btRigidBody::btRigidBodyConstructionInfo(mass, nullptr, shape, inertia)));
    bodies_.back()->setWorldTransform(X);
    bodies_.back()->setActivationState(DISABLE_DEACTIVATION);
    world_.addRigidBody(bodies_.back().get());
  }

  btDefaultCollisionConfiguration config_;
  ContactAlgorithms contacts_{&config_};
  btCollisionDispatcher dispatcher_{&config_};
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_{&dispatcher_, &broadphase_, &solver_, &config_};
  btStaticPlaneShape plane_{btVector3(0, 0, 1), 0};
  std::vector<std::unique_ptr<btCompoundShape>> compounds_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
};

TEST(HullContactTest, BodiesMoveAsWithBulletsAlgorithmsToTheBit) {
  std::mt19937 rng(11);
  const auto hulls = Shapes(&rng);
  DropWorld bullet(hulls, false);
  DropWorld ours(hulls, true);
  for (int second = 0; second < 2; ++second) {
    const std::vector<btTransform> expected = bullet.Run(240);
    const std::vector<btTransform> got = ours.Run(240);
    for (size_t b = 0; b < got.size(); ++b) {
      EXPECT_TRUE(SameBits(got[b].getOrigin(), expected[b].getOrigin())) << "body " << b;
      for (int r = 0; r < 3; ++r) {
        EXPECT_TRUE(SameBits(got[b].getBasis()[r], expected[b].getBasis()[r])) << "body " << b;
      }
    }
    // The compounds came to rest on the plane (so contacts were made), not fell through.
    EXPECT_GT(got[1].getOrigin().z(), -0.01f);
    EXPECT_LT(got[2].getOrigin().z(), 0.2f);
  }
}

}  // namespace
}  // namespace ge::sim::internal
