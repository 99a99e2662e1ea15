// The one contact point between the probe's sphere tip and the analytic skin.
//
// Bullet's sphere-triangle test flips its normal once the sphere centre passes
// a triangle's plane, so a 15 mm tip pressed 20 mm into a soft phantom would be
// pushed the wrong way; it would also make one point per touched triangle.
// Against the analytic skin the contact is exact at any depth: the foot of the
// sphere centre on the skin, the skin normal there, depth = distance − radius.

#include "sim/detail/phantom_collision.hpp"

#include <BulletCollision/CollisionDispatch/btActivatingCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionCreateFunc.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>

#include <algorithm>

namespace hrcscan::sim::detail {
namespace {

btVector3 bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
Vec3 eig(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }

bool is_skin(const btCollisionObjectWrapper* w) {
  return w->getCollisionShape()->getShapeType() == CUSTOM_CONCAVE_SHAPE_TYPE;
}

// The tip is a sphere, or a compound whose first child is the sphere (the
// probe link's collider: the sphere sits off the link's centre of mass).
// Bullet's compound algorithm would call this algorithm for the child with
// the child's world transform, the child always first; for a compound tip the
// same is done here directly (the same manifold order, transform product and
// contact point), without the compound's per-step child bookkeeping.
class SpherePhantomAlgorithm final : public btActivatingCollisionAlgorithm {
 public:
  SpherePhantomAlgorithm(const btCollisionAlgorithmConstructionInfo& ci, const btCollisionObjectWrapper* w0,
                         const btCollisionObjectWrapper* w1)
      : btActivatingCollisionAlgorithm(ci, w0, w1) {
    const bool compound_tip = !is_skin(w0) ? w0->getCollisionShape()->getShapeType() == COMPOUND_SHAPE_PROXYTYPE
                                           : w1->getCollisionShape()->getShapeType() == COMPOUND_SHAPE_PROXYTYPE;
    if (compound_tip && is_skin(w0))
      manifold_ = m_dispatcher->getNewManifold(w1->getCollisionObject(), w0->getCollisionObject());
    else
      manifold_ = m_dispatcher->getNewManifold(w0->getCollisionObject(), w1->getCollisionObject());
  }
  ~SpherePhantomAlgorithm() override {
    if (manifold_) m_dispatcher->releaseManifold(manifold_);
  }

  void processCollision(const btCollisionObjectWrapper* w0, const btCollisionObjectWrapper* w1, const btDispatcherInfo&,
                        btManifoldResult* result) override {
    const btCollisionObjectWrapper* tip_w = is_skin(w0) ? w1 : w0;
    const btCollisionObjectWrapper* skin_w = is_skin(w0) ? w0 : w1;
    const btSphereShape* sphere = nullptr;
    btVector3 centre;
    bool sphere_first = true;  // as the compound algorithm calls its child
    if (tip_w->getCollisionShape()->getShapeType() == COMPOUND_SHAPE_PROXYTYPE) {
      const auto* compound = static_cast<const btCompoundShape*>(tip_w->getCollisionShape());
      sphere = static_cast<const btSphereShape*>(compound->getChildShape(0));
      centre = tip_w->getWorldTransform() * compound->getChildTransform(0).getOrigin();
    } else {
      sphere = static_cast<const btSphereShape*>(tip_w->getCollisionShape());
      centre = tip_w->getWorldTransform().getOrigin();
      sphere_first = tip_w == w0;
    }
    const auto* shape = static_cast<const PhantomShape*>(skin_w->getCollisionShape());
    const Phantom& phantom = shape->phantom();

    result->setPersistentManifold(manifold_);
    // Keep the previous point's impulses to warm-start the solver, then
    // replace it: there is never more than one point.
    btScalar impulse = 0, lateral1 = 0, lateral2 = 0;
    if (manifold_->getNumContacts() > 0) {
      const btManifoldPoint& old = manifold_->getContactPoint(0);
      impulse = old.m_appliedImpulse;
      lateral1 = old.m_appliedImpulseLateral1;
      lateral2 = old.m_appliedImpulseLateral2;
    }
    manifold_->clearManifold();

    // The skin's collision object sits at the RB origin; the phantom holds its own pose.
    const Vec3 c_RB = eig(centre);
    const double r = sphere->getRadius();
    const SurfaceProjection pr = phantom.project_PH(phantom.to_PH(c_RB));
    const double depth = pr.signed_distance_m - r;  // < 0: penetrating
    if (depth >= 0.0) return;
    const Vec3 n_RB = phantom.R_RB_PH() * pr.normal_PH;
    const Vec3 foot_RB = phantom.to_RB(pr.foot_PH);
    if (sphere_first) {
      // B is the skin: the normal on B points out of the skin; the point is on the skin.
      result->addContactPoint(bt(n_RB), bt(foot_RB), depth);
    } else {
      // B is the sphere: the normal on B points into the skin; the point is the sphere's deepest.
      result->addContactPoint(bt(-n_RB), bt(c_RB - r * n_RB), depth);
    }
    if (manifold_->getNumContacts() == 0) return;
    btManifoldPoint& pt = manifold_->getContactPoint(0);
    pt.m_appliedImpulse = impulse;
    pt.m_appliedImpulseLateral1 = lateral1;
    pt.m_appliedImpulseLateral2 = lateral2;
    pt.m_combinedFriction = phantom.friction_mu();
    pt.m_combinedRestitution = 0;
    pt.m_combinedRollingFriction = 0;
    pt.m_combinedSpinningFriction = 0;
    pt.m_combinedContactStiffness1 = phantom.contact_stiffness_PH(pr.foot_PH.x(), pr.foot_PH.y(), -depth, r);
    pt.m_combinedContactDamping1 = phantom.damping_ns_per_m();
    pt.m_contactPointFlags |= BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING;
  }

  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return 1;
  }

  void getAllContactManifolds(btManifoldArray& manifolds) override {
    if (manifold_) manifolds.push_back(manifold_);
  }

  struct CreateFunc : public btCollisionAlgorithmCreateFunc {
    btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                   const btCollisionObjectWrapper* w0,
                                                   const btCollisionObjectWrapper* w1) override {
      void* mem = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(SpherePhantomAlgorithm));
      return new (mem) SpherePhantomAlgorithm(ci, w0, w1);
    }
  };

 private:
  btPersistentManifold* manifold_ = nullptr;
};

}  // namespace

PhantomShape::PhantomShape(const Phantom& phantom) : phantom_(phantom) { m_shapeType = CUSTOM_CONCAVE_SHAPE_TYPE; }

void PhantomShape::getAabb(const btTransform& t, btVector3& aabb_min, btVector3& aabb_max) const {
  if (cached_ && t == cached_t_) {
    aabb_min = cached_min_;
    aabb_max = cached_max_;
    return;
  }
  // The skin's box in PH, a 0.15 m slab below it (deep presses stay in contact),
  // then the eight corners carried into the world.
  Vec3 lo = phantom_.bounds_min_PH(), hi = phantom_.bounds_max_PH();
  lo.z() -= 0.15;
  hi.z() += 0.005;
  Vec3 wmin = Vec3::Constant(1e30), wmax = Vec3::Constant(-1e30);
  for (int i = 0; i < 8; ++i) {
    const Vec3 corner((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
    const Vec3 w = eig(t * bt(phantom_.to_RB(corner)));
    wmin = wmin.cwiseMin(w);
    wmax = wmax.cwiseMax(w);
  }
  aabb_min = bt(wmin);
  aabb_max = bt(wmax);
  cached_ = true;
  cached_t_ = t;
  cached_min_ = aabb_min;
  cached_max_ = aabb_max;
}

void register_phantom_collision(btCollisionDispatcher& dispatcher) {
  // The dispatcher keeps the pointer: one create function for the whole program.
  static SpherePhantomAlgorithm::CreateFunc create;
  dispatcher.registerCollisionCreateFunc(SPHERE_SHAPE_PROXYTYPE, CUSTOM_CONCAVE_SHAPE_TYPE, &create);
  dispatcher.registerCollisionCreateFunc(CUSTOM_CONCAVE_SHAPE_TYPE, SPHERE_SHAPE_PROXYTYPE, &create);
  dispatcher.registerCollisionCreateFunc(COMPOUND_SHAPE_PROXYTYPE, CUSTOM_CONCAVE_SHAPE_TYPE, &create);
  dispatcher.registerCollisionCreateFunc(CUSTOM_CONCAVE_SHAPE_TYPE, COMPOUND_SHAPE_PROXYTYPE, &create);
}

}  // namespace hrcscan::sim::detail
