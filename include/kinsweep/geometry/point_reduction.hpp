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
  /// reduce(..., fill = true) fills the cap's free slots when the growth exceeds this share
  /// of the kept points' largest extent.
  static constexpr double kFillShare = 0.02;
  /// ... and the set has at most this many times the cap: the fill scores every dropped
  /// point, so larger sets would cost more than the cycle should spend.
  static constexpr std::size_t kFillCount = 4;

  /// An upper bound of the distance from x to conv(kept), e.g. an exact point-to-hull
  /// query from a higher layer (tree/chain_sweep.hpp), which must not allocate. `state`
  /// is the reducer's scratch, reset per reduce(): a warm start carried between points.
  using HullBound = double (*)(void* state, const Vec3& x, std::span<const Vec3> kept);

  PointReducer(std::size_t cap, std::size_t max_count);
  /// With `tighten`: the `max_tighten` dropped points with the largest triangle bounds
  /// get the smaller of that bound and tighten()'s, and e is the largest of those and of
  /// the other points' triangle bounds: often many times smaller (the triangle of a
  /// point's three nearest kept points rarely holds its nearest hull point), still an
  /// upper bound either way.
  PointReducer(std::size_t cap, std::size_t max_count, HullBound tighten, int max_tighten);
  std::size_t cap() const { return cap_; }
  /// With `fill`, the cap's slots that the directions leave free keep the dropped points
  /// the kept hull bounds worst, when the growth exceeds kFillShare of the kept extent.
  /// That tightens sets of a few far clusters (a box swept through a vehicle's inverse
  /// motion) many times, but every kept point costs the joints after it: the sweep asks
  /// for it on lifted volumes only (docs/point-reduction.md).
  std::size_t reduce(Vec3* points, std::size_t count, double* radius_growth, bool fill = false);

  /// What reduce() has done since the reducer was built, counted as it runs (integer
  /// work, no allocation): for the flop count of `kinsweep bench`.
  struct Work {
    double scores = 0;     ///< point × direction scores of the extreme-point pass
    double shifts = 0;     ///< points moved relative to the first point for the scores
    double distances = 0;  ///< point × kept-point squared distances
    double triangles = 0;  ///< point-to-triangle (or segment) distances
    double roots = 0;      ///< square roots of a nearest squared distance
    double squares = 0;    ///< e² of the running bound, once per point tested against it
    double hull_queries = 0;  ///< tighten() calls (not in flops(): another layer's code)
    /// Under core/flop_count.hpp, a triangle distance counted at its interior-point path
    /// (81), the longest but for degenerate triangles: its branch depends on the data.
    double flops() const;
  };
  const Work& work() const { return work_; }

 private:
  Work work_;
  std::size_t cap_;
  HullBound tighten_ = nullptr;
  int max_tighten_ = 0;
  Vec3 tighten_state_ = Vec3::Zero();
  std::vector<double> dx_, dy_, dz_, best_, kx_, ky_, kz_;  // directions, scores, kept points (SoA)
  std::vector<double> index_;
  std::vector<unsigned char> keep_;
  std::vector<double> score_;  // per point: its triangle bound (filling the cap)
  std::vector<int> order_;
  double nearest_three(const Vec3& p, std::size_t n, std::size_t nearest[3]);
  double triangle_bound(const Vec3& p, const Vec3* kept, std::size_t n);
  double triangle_pass(const Vec3* points, std::size_t kept, std::size_t count);
  void score_dropped(const Vec3* points, std::size_t kept, std::size_t count);
};

/// PointReducer(directions.size(), count).reduce(...), for set-up code and tests (it
/// allocates its scratch). `flags` is unused and kept for compatibility.
std::size_t reduce_points(Vec3* points, std::size_t count, std::span<const Vec3> directions,
                          unsigned char* flags, double* radius_growth);

/// `count` near-uniform fixed unit directions (a Fibonacci sphere) for reduce_points.
std::vector<Vec3> reduction_directions(std::size_t count);

}  // namespace kinsweep
