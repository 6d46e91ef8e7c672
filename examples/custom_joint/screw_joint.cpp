#include "screw_joint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "kinsweep/core/error.hpp"

namespace screw_example {
namespace {

// p⊥ = (x, y) rotated by θ about z.
inline void rotate_xy(double x, double y, double theta, double* rx, double* ry) {
  const double c = std::cos(theta), s = std::sin(theta);
  *rx = c * x - s * y;
  *ry = s * x + c * y;
}

}  // namespace

ScrewJoint::ScrewJoint(double pitch, int pieces) : pitch_(pitch), pieces_(pieces) {
  kinsweep::require(std::isfinite(pitch), "ScrewJoint: pitch must be finite");
  kinsweep::require(pieces >= 1, "ScrewJoint: pieces must be >= 1");
}

Vec3 ScrewJoint::transform(double alpha, const Vec3& p) const {
  double x, y;
  rotate_xy(p.x(), p.y(), alpha, &x, &y);
  return {x, y, p.z() + pitch_ * alpha};
}

std::optional<kinsweep::Isometry> ScrewJoint::transform_at(double alpha) const {
  kinsweep::Isometry X(Eigen::AngleAxisd(alpha, Vec3::UnitZ()));
  X.translation() = Vec3(0.0, 0.0, pitch_ * alpha);
  return X;
}

PointSweep ScrewJoint::apply_point(const JointMotion& motion, const Vec3& p, Vec3* out) const {
  const double a0 = motion.q.lo, a1 = motion.q.hi;
  const double rho = std::hypot(p.x(), p.y());
  const double delta = (a1 - a0) / pieces_;
  const double phi = 0.5 * delta;
  // sin/cos and the products below are each off by a few ulps of the coordinates;
  // the angles themselves by an ulp of |α|, which moves a point by ρ·ulp(|α|).
  const double a_max = std::max(std::abs(a0), std::abs(a1));
  const double rounding = 16.0 * std::numeric_limits<double>::epsilon() *
                          (p.norm() + (rho + std::abs(pitch_)) * (1.0 + a_max));

  if (phi > 0.5 * std::numbers::pi) {
    // Pieces wider than π: the Circ2 bound needs φ <= π/2. The horizontal part stays
    // in the disc of radius ρ, hence in the square [-ρ, ρ]².
    const double h0 = p.z() + pitch_ * a0, h1 = p.z() + pitch_ * a1;
    int n = 0;
    for (double h : {h0, h1})
      for (double sx : {-1.0, 1.0})
        for (double sy : {-1.0, 1.0}) out[n++] = Vec3(sx * rho, sy * rho, h);
    return {n, rounding};
  }

  // Circ2 on each piece: chord ends pushed outward by f·ρ, radius f·ρ.
  const double f = 0.5 * (1.0 - std::cos(phi));
  int n = 0;
  for (int k = 0; k < pieces_; ++k) {
    const double lo = a0 + k * delta;
    const double hi = (k + 1 == pieces_) ? a1 : a0 + (k + 1) * delta;
    double mx, my, lx, ly, hx, hy;
    rotate_xy(p.x(), p.y(), 0.5 * (lo + hi), &mx, &my);
    rotate_xy(p.x(), p.y(), lo, &lx, &ly);
    rotate_xy(p.x(), p.y(), hi, &hx, &hy);
    const double h_lo = p.z() + pitch_ * lo, h_hi = p.z() + pitch_ * hi;
    const double c0x = lx + f * mx, c0y = ly + f * my;  // c⁻
    const double c1x = hx + f * mx, c1y = hy + f * my;  // c⁺
    out[n++] = Vec3(c0x, c0y, h_lo);
    out[n++] = Vec3(c1x, c1y, h_lo);
    out[n++] = Vec3(c0x, c0y, h_hi);
    out[n++] = Vec3(c1x, c1y, h_hi);
  }
  return {n, f * rho + rounding};
}

// Along apply_point()'s branches, under kinsweep's convention (core/flop_count.hpp): ρ,
// δ and φ 4, the rounding allowance 12; wide pieces the two heights 4 and 2 per corner;
// else f 3, per piece its ends 4 (2 for the last), three rotations 26 (8 each and the mid
// angle), the heights 4 and c± 8, and the radius 2.
std::optional<double> ScrewJoint::point_flops(const JointMotion& motion, const Vec3&) const {
  const double phi = 0.5 * (motion.q.hi - motion.q.lo) / pieces_;
  if (phi > 0.5 * std::numbers::pi) return 4 + 12 + 4 + 8 * 2;
  return 4 + 12 + 3 + pieces_ * (4 + 26 + 4 + 8) - 2 + 2;
}

}  // namespace screw_example
