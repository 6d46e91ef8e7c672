// Prismatic operations Trans1, Trans2 (eq. (12), (13)).
#include "kinsweep/joints/prismatic.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "kinsweep/core/error.hpp"
#include "kinsweep/core/flop_count.hpp"
#include "kinsweep/simd/point_kernels.hpp"
#include "checks.hpp"

namespace kinsweep {
namespace {

using detail::checked_unit_axis;

}  // namespace

namespace {

// The outputs p + d_i·a of every point, mapped by X when given: M = R and the
// translations R·(d_i·a) + t, or M = I and d_i·a.
void sweep_ends(const Vec3& axis, const double* d, int count, double radius, const Isometry* X,
                std::span<SweepTask> tasks) {
  Vec3 t[2];
  for (int i = 0; i < count; ++i) t[i] = X ? Vec3(X->linear() * (d[i] * axis) + X->translation()) : Vec3(d[i] * axis);
  const Mat3 M = X ? Mat3(X->linear()) : Mat3::Identity();
  for (SweepTask& task : tasks) {
    simd::affine_points(M, t, count, task.in.data(), task.in.size(), task.out);
    task.result = {static_cast<int>(task.in.size()) * count, radius};
  }
}

// Planning: per end its product d·a (3), and with X its map and sum (18); per point and
// end one map M·p + t (18, core/flop_count.hpp's transform).
double ends_flops(int count, const Isometry* X, std::size_t points) {
  return count * (3.0 + (X ? flop_cost::kTransform : 0.0)) + flop_cost::kTransform * count * static_cast<double>(points);
}

// The outputs of every point p at the ends d_i (sweep_ends()), each moving by R·a per
// unit of its end: `d_lo[i]`, `d_hi[i]` are ∂d_i/∂q.lo and ∂d_i/∂q.hi; every radius is
// `radius`, with ∂/∂q.lo = −∂/∂q.hi = −radius_d_hi.
void differentiate_ends(const Vec3& axis, const double* d, const double* d_lo, const double* d_hi, int count,
                        double radius, double radius_d_hi, const Isometry* X, std::span<const Vec3> in,
                        SweepDerivativeSink& sink) {
  const Mat3 R = X ? Mat3(X->linear()) : Mat3::Identity();
  const Vec3 t = X ? Vec3(X->translation()) : Vec3::Zero();
  const Vec3 R_a = R * axis;
  for (std::size_t k = 0; k < in.size(); ++k) {
    for (int i = 0; i < count; ++i) sink.point(k, R * in[k] + (R * (d[i] * axis) + t), R, d_lo[i] * R_a, d_hi[i] * R_a);
    sink.radius(k, radius, Vec3::Zero(), -radius_d_hi, radius_d_hi, true);
  }
}

}  // namespace

SweepDerivative Trans1::differentiate(const JointMotion& motion, const Isometry* X_parent_joint,
                                      std::span<const Vec3> in, SweepDerivativeSink& sink) const {
  // One point at the midpoint; the radius |hi − lo|/2 has a kink at zero width.
  const double mid = motion.q.mid(), half = 0.5, w = motion.q.width();
  differentiate_ends(axis_, &mid, &half, &half, 1, 0.5 * std::abs(w), w >= 0.0 ? 0.5 : -0.5, X_parent_joint, in, sink);
  return w == 0.0 ? SweepDerivative::Kink : SweepDerivative::Defined;
}

SweepDerivative Trans2::differentiate(const JointMotion& motion, const Isometry* X_parent_joint,
                                      std::span<const Vec3> in, SweepDerivativeSink& sink) const {
  const double ends[2] = {motion.q.lo, motion.q.hi}, d_lo[2] = {1.0, 0.0}, d_hi[2] = {0.0, 1.0};
  const bool point = motion.q.hi == motion.q.lo;  // one point, which splits in two as the width grows
  differentiate_ends(axis_, ends, d_lo, d_hi, point ? 1 : 2, 0.0, 0.0, X_parent_joint, in, sink);
  return point ? SweepDerivative::Kink : SweepDerivative::Defined;
}

Trans1::Trans1(const Vec3& axis_joint) : axis_(checked_unit_axis(axis_joint, "trans1")) {}

// One point at the midpoint, radius half the width.
void Trans1::sweep_batch(const JointMotion& motion, const Isometry* X_parent_joint, std::span<SweepTask> tasks) const {
  const double mid = motion.q.mid();
  sweep_ends(axis_, &mid, 1, 0.5 * std::abs(motion.q.width()), X_parent_joint, tasks);
}

// The midpoint 2 and the radius 2, then the ends' cost.
std::optional<double> Trans1::flops(const JointMotion&, const Isometry* X_parent_joint, std::span<const Vec3> in) const {
  return 4.0 + ends_flops(1, X_parent_joint, in.size());
}

Trans2::Trans2(const Vec3& axis_joint) : axis_(checked_unit_axis(axis_joint, "trans2")) {}

// The exact segment between the ends, one point for a zero-width interval.
void Trans2::sweep_batch(const JointMotion& motion, const Isometry* X_parent_joint, std::span<SweepTask> tasks) const {
  const double ends[2] = {motion.q.lo, motion.q.hi};
  sweep_ends(axis_, ends, motion.q.hi == motion.q.lo ? 1 : 2, 0.0, X_parent_joint, tasks);
}

std::optional<double> Trans2::flops(const JointMotion& motion, const Isometry* X_parent_joint,
                                    std::span<const Vec3> in) const {
  return ends_flops(motion.q.hi == motion.q.lo ? 1 : 2, X_parent_joint, in.size());
}

}  // namespace kinsweep
