// Exact SSCH containment checks and motion-sampling helpers shared by the test suites.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "kinsweep/core/types.hpp"
#include "kinsweep/geometry/ssch.hpp"
#include "kinsweep/joints/pointwise_operation.hpp"

namespace kinsweep::testing {

/// Certified bracket lower <= d(x, conv(points)) <= upper. `upper` is the norm of an
/// explicit convex combination of the points minus x, `lower` a support-plane bound
/// (min_i (p_i − x)·u for the final direction u), so both hold up to the rounding of
/// one dot product. Computed by GJK with brute-force sub-simplex solves in long
/// double, repeated in __float128 when the bracket is wider than 1e-15 of the scale
/// (thin slivers); independent of kinsweep's distance code. points non-empty.
struct HullDistance {
  double lower = 0.0;
  double upper = 0.0;
};
HullDistance hull_distance(std::span<const Vec3> points, const Vec3& x);

/// d(x, conv(v.points)) − v.radius. <= 0 means x lies in V(r; points). Uses
/// hull_distance().upper (never smaller than the true distance, so a violation is never
/// missed); when its bracket is wider than 1e-12·(1 + |x| + max|p_i|) it uses
/// kinsweep::reference_point_hull_distance (Wolfe's algorithm) instead.
double ssch_excess(SschView v, const Vec3& x);

/// ssch_excess(v, x) whenever that is > −band. Otherwise it may return any value
/// <= −band (x is then within r − band of a point, so deep inside) and skip the
/// exact hull query: statistics over violations and near-boundary samples stay exact.
double ssch_excess_banded(SschView v, const Vec3& x, double band);

/// Containment statistics of samples x against SSCHs, in units of a per-sample scale
/// (a length typical of the motion, e.g. ‖p‖).
struct ContainmentStats {
  double tolerance = 1e-9;  ///< a sample violates when excess > tolerance·scale
  double band = 1e-3;       ///< a sample hits the boundary when margin <= band·scale
  std::int64_t samples = 0;
  std::int64_t violations = 0;
  std::int64_t hits = 0;
  double worst_margin = 1e300;  ///< min over samples of (r − d(x, hull)) / scale
  double worst_excess_abs = -1e300;  ///< max of d − r [m], unscaled

  /// Records one sample; `excess` = d(x, hull) − r (from ssch_excess*).
  void add(double excess, double scale);
  /// Checks x against v (uses ssch_excess_banded with this->band) and records it.
  void check(SschView v, const Vec3& x, double scale);
  void merge(const ContainmentStats& other);

  double hit_rate() const { return samples ? double(hits) / double(samples) : 0.0; }
  /// "<label>: N samples, V outside, hit rate H (margin <= band), worst margin M".
  std::string summary(const std::string& label) const;
};

/// One operation result, owned.
struct SweepResult {
  std::vector<Vec3> points;
  double radius = 0.0;
  SschView view() const { return {points, radius}; }
};

/// op.apply(m, p, ...), checking (gtest EXPECTs) the JointOperation contract: between 1
/// and max_points() points written (sentinels after them stay untouched), all finite,
/// radius finite and >= 0.
SweepResult apply_checked(const JointOperation& op, const JointMotion& m, const Vec3& p);

/// Wraps an operation and multiplies its radius by `factor`: with factor < 1 a
/// conservativeness test must fail, which shows it samples near the boundary.
class ScaledRadiusOperation final : public JointOperation {
 public:
  ScaledRadiusOperation(JointOperationPtr inner, double factor) : inner_(std::move(inner)), factor_(factor) {}
  JointKind motion_kind() const override { return inner_->motion_kind(); }
  std::string name() const override { return inner_->name() + "*" + std::to_string(factor_); }
  int max_points() const override { return inner_->max_points(); }
  // Through the inner operation's own batch, so the control exercises the path the
  // sweep calls.
  void sweep_batch(const JointMotion& m, const Isometry* X_parent_joint, std::span<SweepTask> tasks) const override {
    inner_->sweep_batch(m, X_parent_joint, tasks);
    for (SweepTask& t : tasks) t.result.radius *= factor_;
  }

 private:
  JointOperationPtr inner_;
  double factor_;
};

/// Wraps an operation and moves its points toward their centroid by `factor` (< 1): a
/// negative control for operations whose volume is mostly its hull (a segment, a fan).
class ShrunkHullOperation final : public PointwiseOperation {
 public:
  ShrunkHullOperation(JointOperationPtr inner, double factor) : inner_(std::move(inner)), factor_(factor) {}
  JointKind motion_kind() const override { return inner_->motion_kind(); }
  std::string name() const override { return inner_->name() + " hull*" + std::to_string(factor_); }
  int max_points() const override { return inner_->max_points(); }
  PointSweep apply_point(const JointMotion& m, const Vec3& p, Vec3* out) const override {
    const PointSweep s = inner_->apply(m, p, out);
    Vec3 centre = Vec3::Zero();
    for (int i = 0; i < s.count; ++i) centre += out[i] / s.count;
    for (int i = 0; i < s.count; ++i) out[i] = centre + factor_ * (out[i] - centre);
    return s;
  }

 private:
  JointOperationPtr inner_;
  double factor_;
};

/// Uniform random unit vector.
Vec3 random_direction(std::mt19937_64& rng);
/// Uniform random unit vector orthogonal to the unit vector n.
Vec3 random_direction_orthogonal(std::mt19937_64& rng, const Vec3& n);
/// Uniform (Haar) random rotation.
Mat3 random_rotation(std::mt19937_64& rng);
/// Rotation by `angle` [rad] about the unit `axis` (Rodrigues).
Mat3 axis_angle(const Vec3& axis, double angle);
/// Uniform double in [lo, hi].
double uniform_real(std::mt19937_64& rng, double lo, double hi);
/// 10^uniform(lo_exp, hi_exp): log-uniform magnitudes.
double log_uniform(std::mt19937_64& rng, double lo_exp, double hi_exp);

}  // namespace kinsweep::testing
