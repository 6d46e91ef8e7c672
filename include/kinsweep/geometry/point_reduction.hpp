// Conservative reduction of an SSCH's point count (points multiply along chains
// through Circ2, CircN and the vehicle joints). Derivation: docs/point-reduction.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "kinsweep/core/types.hpp"

namespace kinsweep {

/// Reduces point sets to at most `cap` points. reduce() rewrites points[0..count) in
/// place and returns the new count; *radius_growth receives e >= 0 such that
///   conv(old points) ⊆ conv(new points) ⊕ B(e),
/// so V(r + e; new) ⊇ V(r; old). The kept points are the extreme points of the set
/// along `cap` fixed directions (reduction_directions); e is the largest distance of a
/// dropped point to the triangle of its three nearest kept points (an upper bound of its
/// distance to their hull). Deterministic; reduce() never allocates for count <=
/// max_count. One reducer per thread (it owns scratch).
class PointReducer {
 public:
  PointReducer(std::size_t cap, std::size_t max_count);
  std::size_t cap() const { return cap_; }
  std::size_t reduce(Vec3* points, std::size_t count, double* radius_growth);

 private:
  std::size_t cap_;
  std::vector<double> dx_, dy_, dz_, best_, kx_, ky_, kz_, d2_;  // directions, scores, kept points (SoA)
  std::vector<double> index_;
  std::vector<unsigned char> keep_;
};

/// PointReducer(directions.size(), count).reduce(...), for set-up code and tests (it
/// allocates its scratch). `flags` is unused and kept for compatibility.
std::size_t reduce_points(Vec3* points, std::size_t count, std::span<const Vec3> directions,
                          unsigned char* flags, double* radius_growth);

/// `count` near-uniform fixed unit directions (a Fibonacci sphere) for reduce_points.
std::vector<Vec3> reduction_directions(std::size_t count);

}  // namespace kinsweep
