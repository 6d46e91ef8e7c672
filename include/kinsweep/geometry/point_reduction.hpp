// Conservative reduction of an SSCH's point count (points multiply along chains
// through Circ2, CircN and the vehicle joints). Derivation: docs/point-reduction.md.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "kinsweep/core/types.hpp"

namespace kinsweep {

/// Reduces points[0..count) in place to at most directions.size() points and returns
/// the new count; *radius_growth receives e >= 0 such that
///   conv(old points) ⊆ conv(new points) ⊕ B(e),
/// so V(r + e; new) ⊇ V(r; old). The kept points are the extreme points of the set
/// along the given unit directions; e is the largest distance of a dropped point to
/// its nearest kept point (an upper bound of its distance to their hull).
/// Deterministic, never allocates. `flags` is scratch of at least `count` bytes.
std::size_t reduce_points(Vec3* points, std::size_t count, std::span<const Vec3> directions,
                          unsigned char* flags, double* radius_growth);

/// `count` near-uniform fixed unit directions (a Fibonacci sphere) for reduce_points.
std::vector<Vec3> reduction_directions(std::size_t count);

}  // namespace kinsweep
