// Conservative SSCH fitting: an SSCH of at most N points and a small radius that contains
// every vertex of a point set (a mesh's vertices), so it contains their convex hull.
// Method, guarantee and figures: docs/fitting.md.
#pragma once

#include <cstdint>
#include <span>

#include "kinsweep/core/types.hpp"
#include "kinsweep/geometry/ssch.hpp"

namespace kinsweep {

struct FitOptions {
  /// Largest number of points of the result, >= 1.
  int max_points = 12;

  enum class Method {
    /// The tightest. With descend_volume: the least volume found from shape families
    /// (sphere, capsule, rounded slab, rounded box, polygons and prisms in the hull's
    /// principal frame), from the greedy subset of hull vertices, and by compass
    /// search over the points. Without: the greedy subset (drop the point whose
    /// removal raises the required radius least until max_points remain), then local
    /// improvement of the radius.
    Greedy,
    /// Keep the extreme hull vertices along max_points fixed directions
    /// (reduction_directions), radius by the same exact check.
    Directions
  };
  Method method = Method::Greedy;

  /// Greedy only: minimise the SSCH's volume over points anywhere (docs/fitting.md,
  /// "Volume descent"); false keeps to hull vertices and minimises the radius.
  bool descend_volume = true;

  /// Passes of local improvement after the greedy stage (Greedy without
  /// descend_volume only): each kept point
  /// is moved along a few directions and a move is kept when the required radius drops.
  int improvement_passes = 3;

  /// Monte-Carlo samples for FitResult::ssch_volume_estimate (0: skip the estimate).
  int volume_samples = 20000;
  std::uint64_t seed = 1;
};

struct FitResult {
  /// conv(ssch.points) ⊕ B(ssch.radius) contains every input vertex, checked with an
  /// exact distance per vertex plus a margin (docs/fitting.md, "Guarantee").
  Ssch ssch;
  /// Volume of conv(vertices) (qhull; 0 for flat sets).
  double hull_volume = 0.0;
  /// vol(conv ssch.points ⊕ B_ssch.radius), exact by Steiner's formula (ssch_volume.hpp).
  double ssch_volume = 0.0;
  /// Monte-Carlo estimate of the SSCH's volume (0 when volume_samples = 0).
  double ssch_volume_estimate = 0.0;
  /// max over input vertices of d(v, conv(points)) − r_fit, where r_fit is the radius
  /// the fit found on the hull vertices; <= 0 when that radius already covered all.
  double max_excess_before_growth = 0.0;
  /// Greedy: distance evaluations of candidate removals plus improvement moves tried, or
  /// candidates measured by the volume descent; Directions: 1.
  int iterations = 0;
};

/// Fits an SSCH of at most options.max_points points around `vertices`.
/// Throws Error for an empty set, a non-finite coordinate (naming the vertex) or
/// max_points < 1.
FitResult fit_ssch(std::span<const Vec3> vertices, const FitOptions& options = {});

/// d(x, conv(points)), exact up to ~1e-12 relative: ssch_distance's GJK, falling back
/// to reference_point_hull_distance when GJK does not converge. Never smaller than the
/// distance from x to GJK's witness point, an explicit convex combination of points.
double point_hull_distance(std::span<const Vec3> points, const Vec3& x);

}  // namespace kinsweep
