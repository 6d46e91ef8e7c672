// Revolute operations Circ1, Circ2, CircN. Derivations: docs/joints.md#revolute.
#include "kinsweep/joints/revolute.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "kinsweep/core/error.hpp"

namespace kinsweep {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

Vec3 checked_axis(const Vec3& axis, const char* op) {
  const double n = axis.norm();
  if (!axis.allFinite() || !(std::abs(n - 1.0) <= 1e-6)) {
    std::ostringstream msg;
    msg << op << ": axis must be a unit vector, got (" << axis.x() << ", " << axis.y() << ", "
        << axis.z() << ")";
    throw Error(msg.str());
  }
  return axis / n;
}

int checked_subarcs(int max_subarcs, const char* op) {
  if (max_subarcs < 1)
    throw Error(std::string(op) + ": max_subarcs must be >= 1, got " + std::to_string(max_subarcs));
  return max_subarcs;
}

// The circle p sweeps: centre c on the axis, e1 = p − c, e2 = a × e1 (|e1| = |e2| = ρ).
// The point at angle θ is c + cos θ·e1 + sin θ·e2.
struct Circle {
  Vec3 c, e1, e2;
  double rho;

  Circle(const Vec3& axis, const Vec3& p) {
    c = axis.dot(p) * axis;
    e1 = p - c;
    e2 = axis.cross(e1);
    rho = e1.norm();
  }
  // Offset from c of the point at angle θ, scaled by `radial`, plus `tangential` times
  // the tangent there (both in units of ρ).
  Vec3 at(double theta, double radial, double tangential) const {
    const double co = std::cos(theta), si = std::sin(theta);
    return c + (radial * co - tangential * si) * e1 + (radial * si + tangential * co) * e2;
  }
};

// Shared driver: trivial cases, sub-arc split and capacity fallback. `arc(circle, θ0,
// ψ, out)` writes the SSCH points of the sub-arc [θ0, θ0 + 2ψ] (ψ <= π/2) and returns
// their count; `radius(ψ)` is its radius in units of ρ (the same for every sub-arc).
template <class ArcFn, class RadiusFn>
PointSweep sweep_arc(const Vec3& axis, int max_subarcs, const Interval& q, const Vec3& p,
                     Vec3* out, ArcFn arc, RadiusFn radius) {
  const double lo = std::min(q.lo, q.hi);
  const double width = std::max(q.lo, q.hi) - lo;
  const Circle circle(axis, p);
  if (!(width > 0.0)) {
    out[0] = circle.at(lo, 1.0, 0.0);
    return {1, 0.0};
  }
  const int k = revolute_subarcs(width);
  // On the axis up to rounding, or beyond the capacity.
  if (circle.rho <= 1e-12 * circle.c.norm() || k > max_subarcs) {
    // The ball about c of radius ρ holds the whole circle.
    out[0] = circle.c;
    return {1, circle.rho};
  }
  const double psi = std::min(width, kTwoPi) / (2.0 * k);
  int count = 0;
  for (int j = 0; j < k; ++j) count += arc(circle, lo + 2.0 * psi * j, psi, out + count);
  return {count, radius(psi) * circle.rho};
}

}  // namespace

int revolute_subarcs(double width) {
  // Widths in (π, 2π) give ceil(width/π) = 2; wider intervals are the full circle,
  // two half circles.
  return width > kPi ? 2 : 1;
}

// ---- Circ1 -------------------------------------------------------------------------

Circ1::Circ1(const Vec3& axis_joint, int max_subarcs)
    : axis_(checked_axis(axis_joint, "circ1")), max_subarcs_(checked_subarcs(max_subarcs, "circ1")) {}

PointSweep Circ1::apply(const JointMotion& motion, const Vec3& p_child, Vec3* out) const {
  return sweep_arc(
      axis_, max_subarcs_, motion.q, p_child, out,
      [](const Circle& circle, double theta0, double psi, Vec3* o) {
        o[0] = circle.at(theta0 + psi, std::cos(psi), 0.0);  // chord midpoint
        return 1;
      },
      [](double psi) { return std::sin(psi); });
}

// ---- Circ2 -------------------------------------------------------------------------

Circ2::Circ2(const Vec3& axis_joint, int max_subarcs)
    : axis_(checked_axis(axis_joint, "circ2")), max_subarcs_(checked_subarcs(max_subarcs, "circ2")) {}

PointSweep Circ2::apply(const JointMotion& motion, const Vec3& p_child, Vec3* out) const {
  return sweep_arc(
      axis_, max_subarcs_, motion.q, p_child, out,
      [](const Circle& circle, double theta0, double psi, Vec3* o) {
        const double h = std::cos(0.5 * psi);
        const double t = std::sin(psi);
        o[0] = circle.at(theta0 + psi, h * h, -t);
        o[1] = circle.at(theta0 + psi, h * h, t);
        return 2;
      },
      [](double psi) {
        const double s = std::sin(0.5 * psi);
        return s * s;
      });
}

// ---- CircN -------------------------------------------------------------------------

CircN::CircN(const Vec3& axis_joint, int n, int max_subarcs)
    : axis_(checked_axis(axis_joint, "circn")), n_(n), max_subarcs_(checked_subarcs(max_subarcs, "circn")) {
  if (n < 2) throw Error("circn: n must be >= 2, got " + std::to_string(n));
}

std::string CircN::name() const { return "circn:" + std::to_string(n_); }

PointSweep CircN::apply(const JointMotion& motion, const Vec3& p_child, Vec3* out) const {
  const int n = n_;
  const double pieces = n - 1;
  return sweep_arc(
      axis_, max_subarcs_, motion.q, p_child, out,
      [n, pieces](const Circle& circle, double theta0, double psi, Vec3* o) {
        const double chi = psi / pieces;  // half-angle of one piece
        const double h = std::cos(0.5 * chi);
        const double t = std::sin(chi);
        // End vertices: outer ends of the Circ2 segments of the first and last piece.
        o[0] = circle.at(theta0 + chi, h * h, -t);
        o[n - 1] = circle.at(theta0 + 2.0 * psi - chi, h * h, t);
        // Interior vertices: where the Circ2 lines of neighbouring pieces meet. n >= 3
        // implies chi <= π/4, so cos chi >= 1/√2.
        const double radial = h * h / std::cos(chi);
        for (int i = 1; i + 1 < n; ++i) o[i] = circle.at(theta0 + 2.0 * chi * i, radial, 0.0);
        return n;
      },
      [pieces](double psi) {
        const double s = std::sin(0.5 * psi / pieces);
        return s * s;
      });
}

}  // namespace kinsweep
