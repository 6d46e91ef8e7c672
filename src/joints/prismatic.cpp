// Prismatic operations Trans1, Trans2 (eq. (12), (13)).
#include "kinsweep/joints/prismatic.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "kinsweep/core/error.hpp"
#include "checks.hpp"

namespace kinsweep {
namespace {

using detail::checked_unit_axis;

}  // namespace

Trans1::Trans1(const Vec3& axis_joint) : axis_(checked_unit_axis(axis_joint, "trans1")) {}

PointSweep Trans1::apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const {
  out[0] = p_child + motion.q.mid() * axis_;
  return {1, 0.5 * std::abs(motion.q.width())};
}

// The midpoint 2, its product and sum 6; the radius 2.
std::optional<double> Trans1::point_flops(const JointMotion&, const Vec3&) const { return 10; }

Trans2::Trans2(const Vec3& axis_joint) : axis_(checked_unit_axis(axis_joint, "trans2")) {}

PointSweep Trans2::apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const {
  out[0] = p_child + motion.q.lo * axis_;
  if (motion.q.hi == motion.q.lo) return {1, 0.0};
  out[1] = p_child + motion.q.hi * axis_;
  return {2, 0.0};
}

// A product and a sum, 6, per end written.
std::optional<double> Trans2::point_flops(const JointMotion& motion, const Vec3&) const {
  return motion.q.hi == motion.q.lo ? 6 : 12;
}

}  // namespace kinsweep
