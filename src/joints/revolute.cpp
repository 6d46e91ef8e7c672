// Revolute operations Circ1, Circ2, CircN. Derivations: docs/joints.md#revolute.
#include "kinsweep/joints/revolute.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "kinsweep/core/error.hpp"
#include "checks.hpp"

namespace kinsweep {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

using detail::checked_unit_axis;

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

}  // namespace

namespace detail {

// Every output point is c + A_i·e1 + B_i·e2 with coefficients that depend only on the
// interval, and the radius is factor·ρ. An ArcPlan holds them, computed once per motion
// (apply_all) or per point (apply): one code path, so both give identical results.
struct ArcPlan {
  static constexpr int kMax = 256;
  enum class Kind { Point, Arc, Ball } kind = Kind::Point;
  int count = 0;
  double a[kMax], b[kMax];
  double factor = 0.0;  // radius in units of ρ

  // Coefficients of the point at angle θ scaled by `radial`, plus `tangential` times the
  // tangent there (both in units of ρ).
  void add(double theta, double radial, double tangential) {
    const double co = std::cos(theta), si = std::sin(theta);
    a[count] = radial * co - tangential * si;
    b[count] = radial * si + tangential * co;
    ++count;
  }

  PointSweep apply(const Vec3& axis, const Vec3& p, Vec3* out) const {
    const Circle circle(axis, p);
    // On the axis up to rounding, or beyond the capacity: the ball about c of radius ρ
    // holds the whole circle.
    if (kind == Kind::Ball || (kind == Kind::Arc && circle.rho <= 1e-12 * circle.c.norm())) {
      out[0] = circle.c;
      return {1, circle.rho};
    }
    for (int i = 0; i < count; ++i) out[i] = circle.c + a[i] * circle.e1 + b[i] * circle.e2;
    return {count, factor * circle.rho};
  }

  PointSweep apply_all(const Vec3& axis, std::span<const Vec3> in, Vec3* out) const {
    return apply_each(in, out, [&](const Vec3& p, Vec3* o) { return apply(axis, p, o); });
  }
};

}  // namespace detail

namespace {

using detail::ArcPlan;

// Shared planner: trivial cases, sub-arc split and capacity fallback. `arc(plan, θ0, ψ)`
// adds the SSCH points of the sub-arc [θ0, θ0 + 2ψ] (ψ <= π/2); `radius(ψ)` is its radius
// in units of ρ (the same for every sub-arc).
template <class ArcFn, class RadiusFn>
void plan_arc(int max_subarcs, const Interval& q, ArcFn arc, RadiusFn radius, ArcPlan& plan) {
  double lo = std::min(q.lo, q.hi);
  const double width = std::max(q.lo, q.hi) - lo;
  // Far from 0, lo + 2ψj would round to a multiple of ulp(lo) (16 rad at 1e17) and the
  // sub-arcs would miss part of the interval: start from lo reduced to [-π, π], which
  // sin and cos compute exactly (the rotation by lo is the same).
  if (std::abs(lo) > kTwoPi) lo = std::atan2(std::sin(lo), std::cos(lo));
  plan.count = 0;
  if (!(width > 0.0)) {
    plan.kind = ArcPlan::Kind::Point;
    plan.add(lo, 1.0, 0.0);
    plan.factor = 0.0;
    return;
  }
  const int k = revolute_subarcs(width);
  if (k > max_subarcs) {
    plan.kind = ArcPlan::Kind::Ball;
    return;
  }
  plan.kind = ArcPlan::Kind::Arc;
  const double psi = std::min(width, kTwoPi) / (2.0 * k);
  for (int j = 0; j < k; ++j) arc(plan, lo + 2.0 * psi * j, psi);
  plan.factor = radius(psi);
}

}  // namespace

int revolute_subarcs(double width) {
  // Widths in (π, 2π) give ceil(width/π) = 2; wider intervals are the full circle,
  // two half circles.
  return width > kPi ? 2 : 1;
}

// ---- Circ1 -------------------------------------------------------------------------

Circ1::Circ1(const Vec3& axis_joint, int max_subarcs)
    : axis_(checked_unit_axis(axis_joint, "circ1")), max_subarcs_(checked_subarcs(max_subarcs, "circ1")) {}

void Circ1::plan(const Interval& q, ArcPlan& plan) const {
  plan_arc(
      max_subarcs_, q,
      [](ArcPlan& pl, double theta0, double psi) { pl.add(theta0 + psi, std::cos(psi), 0.0); },  // chord midpoint
      [](double psi) { return std::sin(psi); }, plan);
}

// ---- Circ2 -------------------------------------------------------------------------

Circ2::Circ2(const Vec3& axis_joint, int max_subarcs)
    : axis_(checked_unit_axis(axis_joint, "circ2")),
      max_subarcs_(checked_subarcs(max_subarcs, "circ2")),
      one_point_(std::make_shared<Circ1>(axis_, 1)) {}

void Circ2::plan(const Interval& q, ArcPlan& plan) const {
  plan_arc(
      max_subarcs_, q,
      [](ArcPlan& pl, double theta0, double psi) {
        const double h = std::cos(0.5 * psi);
        const double t = std::sin(psi);
        pl.add(theta0 + psi, h * h, -t);
        pl.add(theta0 + psi, h * h, t);
      },
      [](double psi) {
        const double s = std::sin(0.5 * psi);
        return s * s;
      },
      plan);
}

// ---- CircN -------------------------------------------------------------------------

CircN::CircN(const Vec3& axis_joint, int n, int max_subarcs)
    : axis_(checked_unit_axis(axis_joint, "circn")),
      n_(n),
      max_subarcs_(checked_subarcs(max_subarcs, "circn")),
      one_point_(std::make_shared<Circ1>(axis_, 1)) {
  if (n < 2 || n > 64) throw Error("circn: n must be in [2, 64], got " + std::to_string(n));
}

std::string CircN::name() const { return "circn:" + std::to_string(n_); }

void CircN::plan(const Interval& q, ArcPlan& plan) const {
  const int n = n_;
  const double pieces = n - 1;
  plan_arc(
      max_subarcs_, q,
      [n, pieces](ArcPlan& pl, double theta0, double psi) {
        const double chi = psi / pieces;  // half-angle of one piece
        const double h = std::cos(0.5 * chi);
        const double t = std::sin(chi);
        // End vertices: outer ends of the Circ2 segments of the first and last piece.
        // Interior vertices: where the Circ2 lines of neighbouring pieces meet. n >= 3
        // implies chi <= π/4, so cos chi >= 1/√2.
        const double radial = h * h / std::cos(chi);
        pl.add(theta0 + chi, h * h, -t);
        for (int i = 1; i + 1 < n; ++i) pl.add(theta0 + 2.0 * chi * i, radial, 0.0);
        pl.add(theta0 + 2.0 * psi - chi, h * h, t);
      },
      [pieces](double psi) {
        const double s = std::sin(0.5 * psi / pieces);
        return s * s;
      },
      plan);
}

// ---- apply / apply_all of the three revolute operations ----------------------------

#define KINSWEEP_REVOLUTE_ENTRY_POINTS(Op)                                                        \
  PointSweep Op::apply(const JointMotion& motion, const Vec3& p_child, Vec3* out) const {          \
    ArcPlan plan;                                                                                  \
    this->plan(motion.q, plan);                                                                    \
    return plan.apply(axis_, p_child, out);                                                        \
  }                                                                                                \
  PointSweep Op::apply_all(const JointMotion& motion, std::span<const Vec3> in, Vec3* out) const { \
    ArcPlan plan;                                                                                  \
    this->plan(motion.q, plan);                                                                    \
    return plan.apply_all(axis_, in, out);                                                         \
  }                                                                                                \
  void Op::apply_batch(const JointMotion& motion, std::span<SweepTask> tasks) const {              \
    ArcPlan plan;                                                                                  \
    this->plan(motion.q, plan);                                                                    \
    for (SweepTask& t : tasks) t.result = plan.apply_all(axis_, t.in, t.out);                      \
  }

KINSWEEP_REVOLUTE_ENTRY_POINTS(Circ1)
KINSWEEP_REVOLUTE_ENTRY_POINTS(Circ2)
KINSWEEP_REVOLUTE_ENTRY_POINTS(CircN)
#undef KINSWEEP_REVOLUTE_ENTRY_POINTS

}  // namespace kinsweep
