// Support maps: the only view of a convex set that GJK needs.
//   s_C(d) ∈ argmax_{x ∈ C} d·x
// GJK (src/distance/gjk.hpp) is written once against the SupportMap concept; the
// types below are zero-cost adapters (no virtual call, no allocation).
#pragma once

#include <concepts>
#include <span>

#include "kinsweep/core/types.hpp"
#include "kinsweep/simd/point_kernels.hpp"

namespace kinsweep {

/// A convex set C known through its support function s_C(d) ∈ argmax_{x∈C} d·x.
/// `support(d)` must be deterministic and may be called with any d ≠ 0 (not unit).
template <class S>
concept SupportMap = requires(const S& s, const Vec3& d) {
  { s.support(d) } -> std::convertible_to<Vec3>;
};

/// C = conv{p_0..p_{n-1}} of a non-empty point span: support = argmax_i d·p_i.
/// Scores are taken relative to p_0, d·(p_i − p_0), so that a large common offset
/// (points far from the frame origin) does not cost precision in the argmax. Ties go
/// to the lowest index. The returned point is an input point, bit for bit.
struct PointSetSupport {
  std::span<const Vec3> points;

  // In SIMD lanes (simd/point_kernels.hpp).
  int support_index(const Vec3& d) const { return simd::support_scan(points.data(), points.size(), d, nullptr); }
  const Vec3& support(const Vec3& d) const { return points[support_index(d)]; }
  /// support(d), and in the same pass extent = ‖max_i |p_i − p_0|‖₁ (componentwise
  /// max), which bounds ‖p_i − p_0‖₁ and so the rounding of every score.
  const Vec3& support(const Vec3& d, double& extent) const {
    return points[simd::support_scan(points.data(), points.size(), d, &extent)];
  }
};

/// A support map that also reports, in the same pass, how far its points lie from its
/// score origin (see PointSetSupport::support(d, extent)); GJK then bounds the rounding
/// of its lower bound without a second pass over the points.
template <class S>
concept SupportMapWithExtent = SupportMap<S> && requires(const S& s, const Vec3& d, double& e) {
  { s.support(d, e) } -> std::convertible_to<Vec3>;
};

/// The set X_A_B·C_B of a support map given in frame B, seen in frame A:
///   s_{X·C}(d_A) = X_A_B · s_C(R_A_Bᵀ d_A).
template <SupportMap S>
struct TransformedSupport {
  const S& shape_B;
  const Isometry& X_A_B;

  Vec3 support(const Vec3& d_A) const {
    const Vec3 d_B = X_A_B.linear().transpose() * d_A;
    return X_A_B * Vec3(shape_B.support(d_B));
  }
};

}  // namespace kinsweep
