// Orientation operations Rot3D1, Rot3D4. Derivations: docs/joints.md#orientation.
#include "kinsweep/joints/orientation.hpp"

#include <cmath>
#include <numbers>

#include "kinsweep/core/flop_count.hpp"

namespace kinsweep {
namespace {
constexpr double kHalfPi = 0.5 * std::numbers::pi;
}  // namespace

PointSweep Rot3D1::apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const {
  const double beta = std::abs(motion.angle_error);
  const Vec3 p_star = motion.rotation * p_child;
  const double n = p_child.norm();
  if (beta == 0.0 || n == 0.0) {
    out[0] = p_star;
    return {1, 0.0};
  }
  if (beta >= kHalfPi) {
    out[0] = Vec3::Zero();
    return {1, n};
  }
  out[0] = std::cos(beta) * p_star;
  return {1, n * std::sin(beta)};
}

// p* = R·p 15 and ‖p‖ 6; inside the cap cos β·p* 4 and ‖p‖·sin β 2.
std::optional<double> Rot3D1::point_flops(const JointMotion& motion, const Vec3& p_child) const {
  const double beta = std::abs(motion.angle_error);
  const double base = flop_cost::kMatVec + flop_cost::kNorm;
  if (beta == 0.0 || p_child.norm() == 0.0 || beta >= kHalfPi) return base;
  return base + 4 + 2;
}

double Rot3D4::ball_switch_angle() {
  // Worst support-function excess over the cap's hull, in units of ‖p‖: the square
  // (f3 = 1) along a diagonal exceeds the cap by √2 − 1 + f1, the origin ball along
  // −p* by 1 + cos β; they are equal at cos β = (2√2 − 3)/3.
  return std::acos((2.0 * std::numbers::sqrt2 - 3.0) / 3.0);
}

PointSweep Rot3D4::apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const {
  static const double switch_angle = ball_switch_angle();
  const double beta = std::abs(motion.angle_error);
  const Vec3 p_star = motion.rotation * p_child;
  const double n = p_star.norm();
  if (beta == 0.0 || n == 0.0) {
    out[0] = p_star;
    return {1, 0.0};
  }
  if (beta >= switch_angle) {
    out[0] = Vec3::Zero();
    return {1, p_child.norm()};
  }
  // Footnote 3: cross with the coordinate axis least aligned with p*, so |e1| >= √(2/3)·n.
  int k = 0;
  const Vec3 a = p_star.cwiseAbs();
  if (a.y() < a.x()) k = 1;
  if (a.z() < a(k)) k = 2;
  Vec3 e1 = p_star.cross(Vec3::Unit(k));
  e1 *= n / e1.norm();
  const Vec3 e2 = p_star.cross(e1) / n;

  const double s = std::sin(0.5 * beta);
  const double f1 = s * s;  // (1 − cos β)/2 without cancellation
  const double f2 = 1.0 - f1;
  const double f3 = beta <= kHalfPi ? std::sin(beta) : 1.0;
  const Vec3 centre = f2 * p_star;
  out[0] = centre + f3 * (e1 + e2);
  out[1] = centre + f3 * (e1 - e2);
  out[2] = centre - f3 * (e1 + e2);
  out[3] = centre - f3 * (e1 - e2);
  return {4, f1 * p_child.norm()};
}

// p* 15 and ‖p*‖ 6; the ball's ‖p‖ 6; else e1 (cross 9, norm 6, scale 4), e2 (cross 9,
// quotient 3), f1, f2, f3 5 (4 for β > π/2), the centre 3, four corners 9 each and the
// radius 7.
std::optional<double> Rot3D4::point_flops(const JointMotion& motion, const Vec3& p_child) const {
  const double beta = std::abs(motion.angle_error);
  const double base = flop_cost::kMatVec + flop_cost::kNorm;
  if (beta == 0.0 || (motion.rotation * p_child).norm() == 0.0) return base;
  if (beta >= ball_switch_angle()) return base + flop_cost::kNorm;
  const double f3 = beta <= kHalfPi ? 1 : 0;
  return base + (flop_cost::kCross + flop_cost::kNorm + 4) + (flop_cost::kCross + 3) + (4 + f3) + 3 + 4 * 9 +
         (flop_cost::kNorm + 1);
}

}  // namespace kinsweep
