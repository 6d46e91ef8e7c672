// Baseline for the cloud section of `kinsweep bench`: body-to-cloud distances as FCL
// computes them against an OctoMap. Benchmark dependency only; the kinsweep library
// never links FCL.
#pragma once

#include <cstddef>
#include <memory>
#include <span>

#include "kinsweep/geometry/ssch.hpp"

namespace kinsweep::bench {

/// True when the baselines were built with FCL (its OctoMap support, FCL_HAVE_OCTOMAP)
/// and qhull.
bool fcl_octree_available();

/// The cloud as an octomap::OcTree of leaf size `resolution` (every point inserted as an
/// occupied leaf, lazily, then updateInnerOccupancy), wrapped in an fcl::OcTree; each
/// body an fcl::Convex of its hull points as FclSschDistance builds it. A query is
/// fcl::distance with a default DistanceRequest but gjk_solver_type = GST_LIBCCD (as
/// FclSschDistance), at identity transforms; the radii are subtracted afterwards:
/// max(0, d − r_body − point_radius). A point lies in its leaf's box, so this is a lower
/// bound of the distance to the point balls, low by up to the leaf diagonal.
class FclOctreeDistance {
 public:
  /// Throws std::runtime_error when FCL or OctoMap is unavailable.
  FclOctreeDistance(std::span<const Vec3> points, double resolution, double point_radius);
  ~FclOctreeDistance();
  FclOctreeDistance(FclOctreeDistance&&) noexcept;
  FclOctreeDistance& operator=(FclOctreeDistance&&) noexcept;

  /// The bodies queried by index (hulls built here, once). Throws when a hull fails.
  void set_bodies(std::span<const Ssch> bodies);
  /// Distance from bodies[body] to the cloud [m], as above.
  double query(std::size_t body);

  std::size_t leaves() const;  ///< occupied leaves
  double build_ms() const;     ///< octomap insertion + updateInnerOccupancy + fcl::OcTree

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kinsweep::bench
