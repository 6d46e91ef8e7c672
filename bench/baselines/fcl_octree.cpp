#include "baselines/fcl_octree.hpp"

#include <stdexcept>

#if defined(KINSWEEP_HAVE_FCL) && defined(KINSWEEP_HAVE_FCL_OCTREE)
#include <algorithm>
#include <chrono>
#include <vector>

#include <fcl/config.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <octomap/OcTree.h>

#include "baselines/fcl_convex.hpp"
#endif

namespace kinsweep::bench {

#if defined(KINSWEEP_HAVE_FCL) && defined(KINSWEEP_HAVE_FCL_OCTREE) && FCL_HAVE_OCTOMAP

bool fcl_octree_available() { return true; }

struct FclOctreeDistance::Impl {
  std::shared_ptr<octomap::OcTree> map;
  std::unique_ptr<fcl::CollisionObjectd> tree;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> bodies;
  std::vector<double> radii;
  double point_radius = 0.0;
  std::size_t leaves = 0;
  double build_ms = 0.0;
  fcl::DistanceRequestd request;
};

FclOctreeDistance::FclOctreeDistance(std::span<const Vec3> points, double resolution, double point_radius)
    : impl_(std::make_unique<Impl>()) {
  const auto t0 = std::chrono::steady_clock::now();
  impl_->map = std::make_shared<octomap::OcTree>(resolution);
  // Lazy insertion, inner nodes once at the end: OctoMap's fastest way to fill a map.
  for (const Vec3& p : points)
    impl_->map->updateNode(octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())),
                           true, true);
  impl_->map->updateInnerOccupancy();
  auto geometry = std::make_shared<fcl::OcTreed>(std::shared_ptr<const octomap::OcTree>(impl_->map));
  impl_->tree = std::make_unique<fcl::CollisionObjectd>(geometry, fcl::Transform3d::Identity());
  const auto t1 = std::chrono::steady_clock::now();
  impl_->build_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  for (auto it = impl_->map->begin_leafs(); it != impl_->map->end_leafs(); ++it)
    if (impl_->map->isNodeOccupied(*it)) ++impl_->leaves;
  impl_->point_radius = point_radius;
  impl_->request.gjk_solver_type = fcl::GST_LIBCCD;
}

void FclOctreeDistance::set_bodies(std::span<const Ssch> bodies) {
  impl_->bodies.clear();
  impl_->radii.clear();
  for (const Ssch& b : bodies) {
    impl_->bodies.push_back(std::make_unique<fcl::CollisionObjectd>(fcl_hull_convex(b.points), fcl::Transform3d::Identity()));
    impl_->radii.push_back(b.radius);
  }
}

double FclOctreeDistance::query(std::size_t body) {
  fcl::DistanceResultd result;
  fcl::distance(impl_->bodies[body].get(), impl_->tree.get(), impl_->request, result);
  return std::max(0.0, result.min_distance - impl_->radii[body] - impl_->point_radius);
}

std::size_t FclOctreeDistance::leaves() const { return impl_->leaves; }
double FclOctreeDistance::build_ms() const { return impl_->build_ms; }

#else

bool fcl_octree_available() { return false; }

struct FclOctreeDistance::Impl {};

FclOctreeDistance::FclOctreeDistance(std::span<const Vec3>, double, double) {
  throw std::runtime_error("kinsweep was built without FCL's OctoMap support (libfcl-dev, liboctomap-dev) or qhull");
}
void FclOctreeDistance::set_bodies(std::span<const Ssch>) {}
double FclOctreeDistance::query(std::size_t) { return 0.0; }
std::size_t FclOctreeDistance::leaves() const { return 0; }
double FclOctreeDistance::build_ms() const { return 0.0; }

#endif

FclOctreeDistance::~FclOctreeDistance() = default;
FclOctreeDistance::FclOctreeDistance(FclOctreeDistance&&) noexcept = default;
FclOctreeDistance& FclOctreeDistance::operator=(FclOctreeDistance&&) noexcept = default;

}  // namespace kinsweep::bench
