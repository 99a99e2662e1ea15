#pragma once
// Internal (includes Bullet; never included by a public header): the phantom's
// analytic skin as a Bullet collision shape, and the sphere-vs-skin collision
// algorithm that makes exactly one contact point per step, with the contact
// stiffness, damping and friction of the skin at that point.

#include <btBulletCollisionCommon.h>

#include "sim/phantom.hpp"

namespace hrcscan::sim::detail {

/// A static concave shape standing for the analytic skin; its AABB bounds the
/// skin (and a slab below it, for deep presses); the box of the last transform
/// asked for is kept (the skin is static: Bullet asks every step). Triangle
/// queries report nothing.
class PhantomShape final : public btConcaveShape {
 public:
  explicit PhantomShape(const Phantom& phantom);
  void getAabb(const btTransform& t, btVector3& aabbMin, btVector3& aabbMax) const override;
  void processAllTriangles(btTriangleCallback*, const btVector3&, const btVector3&) const override {}
  void setLocalScaling(const btVector3& scaling) override { scaling_ = scaling; }
  const btVector3& getLocalScaling() const override { return scaling_; }
  void calculateLocalInertia(btScalar, btVector3& inertia) const override { inertia.setZero(); }
  const char* getName() const override { return "HrcscanPhantom"; }
  const Phantom& phantom() const { return phantom_; }

 private:
  const Phantom& phantom_;
  btVector3 scaling_{1, 1, 1};
  mutable bool cached_ = false;
  mutable btTransform cached_t_;
  mutable btVector3 cached_min_, cached_max_;
};

/// Sphere vs PhantomShape: registers itself for both argument orders.
void register_phantom_collision(btCollisionDispatcher& dispatcher);

}  // namespace hrcscan::sim::detail
