// The loops over points that the cycle spends its time in, in SIMD lanes: the revolute
// and prismatic maps, GJK's support scan, the bounds of a swept volume and the point
// reduction's nearest-point search (docs/performance.md#simd).
//
// Points stay Vec3 arrays (x, y, z interleaved), the layout every other reader of a
// volume takes; each kernel deinterleaves a block of lanes into x, y and z vectors as it
// loads it. The instruction set is chosen at run time (Highway's dynamic dispatch:
// SSE4, AVX2, AVX-512 where the build and the CPU have them), with a scalar path that
// builds without Highway.
//
// Every kernel does the same multiplies and adds as its scalar path, in the same order
// and without contraction into FMA, and takes maxima and minima, which are exact. So
// every target gives bit-identical results, to the scalar path and to one another
// (tests/simd/point_kernels_test.cpp). No kernel allocates.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "kinsweep/core/types.hpp"

namespace kinsweep::simd {

/// GJK's support scan of p[0..n), n >= 1: the index of the point farthest along d, each
/// scored as d·(p_i − p_0) so that the scores' rounding is bounded by the spread of the
/// points, not their distance from the origin. p_0 scores exactly 0; of equal scores
/// the lowest index wins. With `extent` non-null, also writes ‖max_i |p_i − p_0|‖₁ (the
/// componentwise maximum), which bounds that rounding.
int support_scan(const Vec3* p, std::size_t n, const Vec3& d, double* extent);

/// The axis-aligned box of p[0..n), n >= 1: componentwise minimum and maximum.
void box(const Vec3* p, std::size_t n, Vec3& lo, Vec3& hi);

/// max_i |p_i − c|² over p[0..n); 0 for n = 0.
double max_squared_distance(const Vec3* p, std::size_t n, const Vec3& c);

/// A revolute operation's maps for one motion (joints/revolute.cpp): every output point
/// of an input p is M_i·p + t, i < count; a point on the axis, where the arc has no
/// direction, becomes the centre c = (a·p)a of its circle instead (mapped by R, t when
/// bound with a transform).
struct ArcMaps {
  const Mat3* m = nullptr;  ///< M_i, `count` of them
  int count = 0;
  Vec3 axis = Vec3::UnitZ();  ///< a, unit
  Vec3 t = Vec3::Zero();      ///< translation of the bound transform (0 when unbound)
  Mat3 R = Mat3::Identity();  ///< rotation of the bound transform
  bool bound = false;         ///< R, t apply to a centre
  bool axis_test = false;     ///< points with ρ² <= 1e-24·|c|² become their centre
  bool all_centres = false;   ///< every point becomes its centre (beyond capacity)
};

/// What arc_points() wrote: the point count, and the largest ρ² = |p − c|² of the inputs
/// that were mapped and of those that became centres (-1 where there were none).
struct ArcPoints {
  int count = 0;
  double mapped_rho2 = -1.0;
  double centre_rho2 = -1.0;
};

/// The points of every p of in[0..n) under `maps`, those of point k right after those of
/// point k − 1, at `out` (at most n·count points).
ArcPoints arc_points(const ArcMaps& maps, const Vec3* in, std::size_t n, Vec3* out);

/// Translated copies of every point under one linear map (the prismatic operations, their
/// ends with the fixed transform folded in): out[k·count + i] = M·in[k] + t[i], i < count.
void affine_points(const Mat3& M, const Vec3* t, int count, const Vec3* in, std::size_t n, Vec3* out);

/// The point reduction's nearest kept points (geometry/point_reduction.cpp): of the n
/// points (x[k], y[k], z[k]), the indices of the three nearest to p (fewer when n < 3;
/// ties keep the lower index), nearest first, in `nearest`; returns the squared distance
/// to the nearest (+inf for n = 0). The lanes compute the distances; a block none of whose
/// points is nearer than the third nearest so far is passed over without the scalar
/// selection, which would not change anything for it.
double nearest_three(const double* x, const double* y, const double* z, std::size_t n, const Vec3& p,
                     std::size_t nearest[3]);

/// The instruction sets the kernels can run on here, best first: those this build
/// carries that the CPU runs (Highway's names: "AVX2", "SSE4", ...), then "scalar".
std::vector<std::string> targets();

/// The instruction set the kernels run on now.
std::string target();

/// Pins the kernels to `name`, one of targets(); "" returns to the best. For tests and
/// benchmarks, between cycles: not while another thread runs a kernel. Returns false,
/// changing nothing, for a name not in targets().
bool set_target(const std::string& name);

}  // namespace kinsweep::simd
