#include "baselines/bullet_distance.hpp"

#include <algorithm>
#include <stdexcept>

#ifdef KINSWEEP_HAVE_BULLET
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#endif

namespace kinsweep::bench {

#ifdef KINSWEEP_HAVE_BULLET

static_assert(sizeof(btScalar) == sizeof(double), "the baseline needs Bullet's double-precision build");

bool bullet_available() { return true; }

struct BulletSschDistance::Impl {
  btConvexHullShape a, b;
  btVoronoiSimplexSolver simplex;
  btGjkEpaPenetrationDepthSolver epa;
};

namespace {
void fill(btConvexHullShape& shape, SschView s) {
  for (const Vec3& p : s.points) shape.addPoint(btVector3(p.x(), p.y(), p.z()), false);
  shape.recalcLocalAabb();
  shape.setMargin(s.radius);
}
}  // namespace

BulletSschDistance::BulletSschDistance(SschView a, SschView b) : impl_(std::make_unique<Impl>()) {
  fill(impl_->a, a);
  fill(impl_->b, b);
}

double BulletSschDistance::query() {
  btGjkPairDetector detector(&impl_->a, &impl_->b, &impl_->simplex, &impl_->epa);
  btGjkPairDetector::ClosestPointInput input;
  input.m_transformA.setIdentity();
  input.m_transformB.setIdentity();
  btPointCollector out;
  detector.getClosestPoints(input, out, nullptr);
  return std::max(0.0, static_cast<double>(out.m_distance));
}

#else

bool bullet_available() { return false; }

struct BulletSschDistance::Impl {};

BulletSschDistance::BulletSschDistance(SschView, SschView) {
  throw std::runtime_error("kinsweep was built without Bullet (libbullet-dev, bullet-float64)");
}

double BulletSschDistance::query() { return 0.0; }

#endif

BulletSschDistance::~BulletSschDistance() = default;
BulletSschDistance::BulletSschDistance(BulletSschDistance&&) noexcept = default;
BulletSschDistance& BulletSschDistance::operator=(BulletSschDistance&&) noexcept = default;

}  // namespace kinsweep::bench
