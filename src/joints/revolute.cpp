// Revolute operations Circ1, Circ2, CircN. Derivations: docs/joints.md#revolute.
#include "kinsweep/joints/revolute.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <type_traits>

#include "kinsweep/core/error.hpp"
#include "kinsweep/simd/point_kernels.hpp"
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

}  // namespace

namespace detail {

// A value and its derivative with respect to the interval's width: the planners below
// run on it to give the slopes of their coefficients (differentiate()), and on double
// for the cycle.
struct Slope {
  double v = 0.0, d = 0.0;
};
inline Slope operator+(Slope x, Slope y) { return {x.v + y.v, x.d + y.d}; }
inline Slope operator-(Slope x, Slope y) { return {x.v - y.v, x.d - y.d}; }
inline Slope operator-(Slope x) { return {-x.v, -x.d}; }
inline Slope operator*(Slope x, Slope y) { return {x.v * y.v, x.d * y.v + x.v * y.d}; }
inline Slope operator*(double c, Slope x) { return {c * x.v, c * x.d}; }
inline Slope operator*(Slope x, double c) { return {x.v * c, x.d * c}; }
inline Slope operator/(Slope x, double c) { return {x.v / c, x.d / c}; }
inline Slope operator/(Slope x, Slope y) { return {x.v / y.v, (x.d * y.v - x.v * y.d) / (y.v * y.v)}; }
inline Slope cos(Slope x) { return {std::cos(x.v), -std::sin(x.v) * x.d}; }
inline Slope sin(Slope x) { return {std::sin(x.v), std::cos(x.v) * x.d}; }
inline double value(double x) { return x; }
inline double value(Slope x) { return x.v; }
inline double slope(double) { return 0.0; }
inline double slope(Slope x) { return x.d; }

// Every output point is c + A_i·e1 + B_i·e2 with coefficients that depend only on the
// interval, and the radius is factor·ρ. With c = (a·p)a, e1 = p − c and e2 = a × p, that
// point is the linear map M_i·p, M_i = A_i·I + (1 − A_i)·aaᵀ + B_i·[a]×, so an ArcPlan
// holds the M_i, computed once per sweep_batch() call.
struct ArcPlan {
  static constexpr int kMax = 256;
  enum class Kind { Point, Arc, Ball } kind = Kind::Point;
  int count = 0;
  double a[kMax], b[kMax];
  double da[kMax], db[kMax];  // their derivatives in the width (planned with slopes only)
  double dfactor = 0.0;       // factor's
  Mat3 m[kMax];             // M_i, or X.linear()·M_i when bound with a transform X
  Vec3 t = Vec3::Zero();    // X.translation()
  Mat3 R = Mat3::Identity();  // X.linear()
  bool X = false;             // bound with a transform
  double factor = 0.0;  // radius in units of ρ
  double flops = 0.0;   // of planning and binding (core/flop_count.hpp), beside the code

  // Coefficients of the point at angle θ scaled by `radial`, plus `tangential` times the
  // tangent there (both in units of ρ).
  // On Slope arguments also their derivatives da, db: ∂a/∂θ = −b, ∂b/∂θ = a.
  template <class Theta, class Radial, class Tangential>
  void add(Theta theta, Radial radial_s, Tangential tangential_s) {
    const double radial = value(radial_s), tangential = value(tangential_s);
    const double co = std::cos(value(theta)), si = std::sin(value(theta));
    a[count] = radial * co - tangential * si;
    b[count] = radial * si + tangential * co;
    if constexpr (!std::is_same_v<Theta, double> || !std::is_same_v<Radial, double> || !std::is_same_v<Tangential, double>) {
      da[count] = slope(radial_s) * co - slope(tangential_s) * si - slope(theta) * b[count];
      db[count] = slope(radial_s) * si + slope(tangential_s) * co + slope(theta) * a[count];
    } else {
      da[count] = db[count] = 0.0;  // the cycle's plan: no slopes
    }
    ++count;
    flops += 8;
  }

  // The maps for `axis`, followed by X_parent_joint when given.
  void bind(const Vec3& axis, const Isometry* X_parent_joint) {
    Mat3 cross;
    cross << 0.0, -axis.z(), axis.y(), axis.z(), 0.0, -axis.x(), -axis.y(), axis.x(), 0.0;
    const Mat3 outer = axis * axis.transpose();
    for (int i = 0; i < count; ++i) m[i] = a[i] * Mat3::Identity() + (1.0 - a[i]) * outer + b[i] * cross;
    flops += 9 + 46.0 * count;  // aaᵀ; per map three scaled matrices (28) and two sums (18)
    if (X_parent_joint) {
      X = true;
      R = X_parent_joint->linear();
      t = X_parent_joint->translation();
      for (int i = 0; i < count; ++i) m[i] = R * m[i];
      flops += 45.0 * count;  // a 3×3 product per map
    }
  }

  // On the axis up to rounding, or beyond the capacity: the ball about c of radius ρ
  // holds the whole circle.
  bool ball(const Vec3& c, double rho2) const {
    return kind == Kind::Ball || (kind == Kind::Arc && rho2 <= 1e-24 * c.squaredNorm());
  }

  // The flops of apply_all() on `in`, branch by branch as arc_points() takes them:
  // c and ρ² 16, the axis test 6 (arcs), a map M_i·p + t 18 per point written or
  // the ball's centre (18 when bound with X); per batch a square root and product per
  // kind of radius.
  double apply_flops(const Vec3& axis, std::span<const Vec3> in) const {
    double f = 0.0;
    bool arcs = false, balls = false;
    for (const Vec3& p : in) {
      const Vec3 c = axis.dot(p) * axis;
      const double rho2 = (p - c).squaredNorm();
      f += 16 + (kind == Kind::Arc ? 6 : 0);
      if (ball(c, rho2)) {
        balls = true;
        f += X ? 18 : 0;
      } else {
        arcs = true;
        f += 18.0 * count;
      }
    }
    return f + (arcs ? 2 : 0) + (balls ? 1 : 0);
  }

  // The kernel's view of these maps for `axis` (simd/point_kernels.hpp: M_i·p + t, or the
  // centre c for the ball and for points on the axis), made once per sweep_batch() call.
  simd::ArcMaps kernel_maps(const Vec3& axis) const {
    simd::ArcMaps maps;
    maps.m = m;
    maps.count = count;
    maps.axis = axis;
    maps.t = t;
    maps.R = R;
    maps.bound = X;
    maps.axis_test = kind == Kind::Arc;
    maps.all_centres = kind == Kind::Ball;
    return maps;
  }

  // The points of every p of `in`, and the largest radius, with one square root per
  // batch: sqrt and the product with factor >= 0 are monotone, so the largest radius is
  // the one of the point with the largest ρ².
  PointSweep apply_all(const simd::ArcMaps& maps, std::span<const Vec3> in, Vec3* out) const {
    const simd::ArcPoints r = simd::arc_points(maps, in.data(), in.size(), out);
    double radius = 0.0;
    if (r.mapped_rho2 >= 0.0) radius = std::max(radius, factor * std::sqrt(r.mapped_rho2));
    if (r.centre_rho2 >= 0.0) radius = std::max(radius, std::sqrt(r.centre_rho2));
    return {r.count, radius};
  }
};

}  // namespace detail

namespace {

using detail::ArcPlan;
using detail::Slope;

// Shared planner: trivial cases, sub-arc split and capacity fallback. `arc(plan, θ0, ψ)`
// adds the SSCH points of the sub-arc [θ0, θ0 + 2ψ] (ψ <= π/2); `radius(ψ)` is its radius
// in units of ρ (the same for every sub-arc). Both take double, or Slope when `slopes`:
// then the plan also holds the coefficients' derivatives in the width.
// `radius_flops`: what `radius` costs.
template <class ArcFn, class RadiusFn>
void plan_arc(int max_subarcs, const Interval& q, ArcFn arc, RadiusFn radius, double radius_flops, ArcPlan& plan,
              bool slopes = false) {
  double lo = std::min(q.lo, q.hi);
  const double width = std::max(q.lo, q.hi) - lo;
  plan.flops = 1;
  // Far from 0, lo + 2ψj would round to a multiple of ulp(lo) (16 rad at 1e17) and the
  // sub-arcs would miss part of the interval: start from lo reduced to [-π, π], which
  // sin and cos compute exactly (the rotation by lo is the same).
  if (std::abs(lo) > kTwoPi) lo = std::atan2(std::sin(lo), std::cos(lo)), plan.flops += 3;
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
  if (slopes) {
    // ψ grows with the width up to the full circle; θ0 = lo + 2ψj with it.
    const double dpsi = width < kTwoPi ? 1.0 / (2.0 * k) : 0.0;
    for (int j = 0; j < k; ++j) arc(plan, Slope{lo + 2.0 * psi * j, 2.0 * dpsi * j}, Slope{psi, dpsi});
    const Slope f = radius(Slope{psi, dpsi});
    plan.factor = f.v;
    plan.dfactor = f.d;
  } else {
    for (int j = 0; j < k; ++j) arc(plan, lo + 2.0 * psi * j, psi);
    plan.factor = radius(psi);
  }
  plan.flops += 2 + 3.0 * k + radius_flops;  // ψ; θ0 per sub-arc
}

// plan_arc, then the maps of the points for `axis` (and X_parent_joint when given).
template <class ArcFn, class RadiusFn>
void plan_arc(const Vec3& axis, const Isometry* X_parent_joint, int max_subarcs, const Interval& q, ArcFn arc,
              RadiusFn radius, double radius_flops, ArcPlan& plan, bool slopes) {
  plan_arc(max_subarcs, q, arc, radius, radius_flops, plan, slopes);
  plan.bind(axis, X_parent_joint);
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

void Circ1::plan(const Interval& q, ArcPlan& plan, const Isometry* X_parent_joint, bool slopes) const {
  plan_arc(
      axis_, X_parent_joint, max_subarcs_, q,
      [](ArcPlan& pl, auto theta0, auto psi) {
        using std::cos;
        pl.add(theta0 + psi, cos(psi), 0.0);  // chord midpoint
        pl.flops += 2;
      },
      [](auto psi) {
        using std::sin;
        return sin(psi);
      },
      1, plan, slopes);
}

// ---- Circ2 -------------------------------------------------------------------------

Circ2::Circ2(const Vec3& axis_joint, int max_subarcs)
    : axis_(checked_unit_axis(axis_joint, "circ2")),
      max_subarcs_(checked_subarcs(max_subarcs, "circ2")),
      one_point_(std::make_shared<Circ1>(axis_, 1)) {}

void Circ2::plan(const Interval& q, ArcPlan& plan, const Isometry* X_parent_joint, bool slopes) const {
  plan_arc(
      axis_, X_parent_joint, max_subarcs_, q,
      [](ArcPlan& pl, auto theta0, auto psi) {
        using std::cos, std::sin;
        const auto h = cos(0.5 * psi);
        const auto t = sin(psi);
        pl.add(theta0 + psi, h * h, -t);
        pl.add(theta0 + psi, h * h, t);
        pl.flops += 7;
      },
      [](auto psi) {
        using std::sin;
        const auto s = sin(0.5 * psi);
        return s * s;
      },
      3, plan, slopes);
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

void CircN::plan(const Interval& q, ArcPlan& plan, const Isometry* X_parent_joint, bool slopes) const {
  const int n = n_;
  const double pieces = n - 1;
  plan_arc(
      axis_, X_parent_joint, max_subarcs_, q,
      [n, pieces](ArcPlan& pl, auto theta0, auto psi) {
        using std::cos, std::sin;
        const auto chi = psi / pieces;  // half-angle of one piece
        const auto h = cos(0.5 * chi);
        const auto t = sin(chi);
        // End vertices: outer ends of the Circ2 segments of the first and last piece.
        // Interior vertices: where the Circ2 lines of neighbouring pieces meet. n >= 3
        // implies chi <= π/4, so cos chi >= 1/√2.
        const auto radial = h * h / cos(chi);
        pl.add(theta0 + chi, h * h, -t);
        for (int i = 1; i + 1 < n; ++i) pl.add(theta0 + 2.0 * chi * i, radial, 0.0);
        pl.add(theta0 + 2.0 * psi - chi, h * h, t);
        pl.flops += 13 + 3.0 * (n - 2);  // χ, h, t, radial 7; the angles and h² 6; 3 per interior vertex
      },
      [pieces](auto psi) {
        using std::sin;
        const auto s = sin(0.5 * psi / pieces);
        return s * s;
      },
      4, plan, slopes);
}

// ---- the sweep of the three revolute operations -----------------------------------

namespace {

// One plan per call, folded with X_parent_joint (`plan_into(plan)`); every task then maps
// its points.
template <class PlanInto>
void sweep_planned(PlanInto plan_into, const Vec3& axis, std::span<SweepTask> tasks) {
  ArcPlan plan;
  plan_into(plan);
  const simd::ArcMaps maps = plan.kernel_maps(axis);
  for (SweepTask& t : tasks) t.result = plan.apply_all(maps, t.in, t.out);
}

template <class PlanInto>
double planned_flops(PlanInto plan_into, const Vec3& axis, std::span<const Vec3> in) {
  ArcPlan plan;
  plan_into(plan);
  return plan.flops + plan.apply_flops(axis, in);
}

// The points of every p of `in` under `plan` (planned with slopes, bound with X when
// given), as arc_points() writes them, and their derivatives: a point R·(c + A·e1 + B·e2)
// + t moves by R·(−B·e1 + A·e2) per radian of lo at a fixed width and by R·(A'·e1 +
// B'·e2) per radian of width; the radius factor·ρ by factor'·ρ, and by factor·e1/ρ per
// unit of p.
SweepDerivative differentiate_planned(const ArcPlan& plan, const Interval& q, const Vec3& axis,
                                      std::span<const Vec3> in, SweepDerivativeSink& sink) {
  const Mat3 outer = axis * axis.transpose(), centre_map = plan.R * outer;
  const bool swapped = q.lo > q.hi;  // planned from [hi, lo]: the ends' roles swap
  const double d_radius_width = swapped ? -plan.dfactor : plan.dfactor;
  for (std::size_t k = 0; k < in.size(); ++k) {
    const Vec3& p = in[k];
    const Vec3 c = axis.dot(p) * axis;
    const Vec3 e1 = p - c, e2 = axis.cross(p);
    const double rho2 = e1.squaredNorm(), rho = std::sqrt(rho2);
    const Vec3 d_rho = rho > 0.0 ? Vec3(e1 / rho) : Vec3::Zero();
    if (plan.ball(c, rho2)) {
      // The centre, with radius ρ: the interval does not enter.
      sink.point(k, plan.R * c + plan.t, centre_map, Vec3::Zero(), Vec3::Zero());
      sink.radius(k, rho, d_rho, 0.0, 0.0, rho > 0.0);
      continue;
    }
    const Vec3 R_e1 = plan.R * e1, R_e2 = plan.R * e2;
    for (int i = 0; i < plan.count; ++i) {
      const Vec3 d_width = plan.da[i] * R_e1 + plan.db[i] * R_e2;
      const Vec3 d_lo = -plan.b[i] * R_e1 + plan.a[i] * R_e2 - d_width;
      sink.point(k, plan.m[i] * p + plan.t, plan.m[i], swapped ? d_width : d_lo, swapped ? d_lo : d_width);
    }
    sink.radius(k, plan.factor * rho, plan.factor * d_rho, -d_radius_width * rho, d_radius_width * rho, rho > 0.0);
  }
  // A zero width grows into an arc on one side only; at π and 2π the sub-arcs change.
  const double width = std::abs(q.hi - q.lo);
  if (plan.kind == ArcPlan::Kind::Point || width == kPi || width == kTwoPi) return SweepDerivative::Kink;
  return SweepDerivative::Defined;
}

template <class PlanInto>
SweepDerivative differentiate_all(PlanInto plan_into, const Interval& q, const Vec3& axis, std::span<const Vec3> in,
                                  SweepDerivativeSink& sink) {
  ArcPlan plan;
  plan_into(plan);
  return differentiate_planned(plan, q, axis, in, sink);
}

}  // namespace

SweepDerivative Circ1::differentiate(const JointMotion& motion, const Isometry* X_parent_joint, std::span<const Vec3> in,
                                     SweepDerivativeSink& sink) const {
  return differentiate_all([&](ArcPlan& pl) { plan(motion.q, pl, X_parent_joint, true); }, motion.q, axis_, in, sink);
}
SweepDerivative Circ2::differentiate(const JointMotion& motion, const Isometry* X_parent_joint, std::span<const Vec3> in,
                                     SweepDerivativeSink& sink) const {
  return differentiate_all([&](ArcPlan& pl) { plan(motion.q, pl, X_parent_joint, true); }, motion.q, axis_, in, sink);
}
SweepDerivative CircN::differentiate(const JointMotion& motion, const Isometry* X_parent_joint, std::span<const Vec3> in,
                                     SweepDerivativeSink& sink) const {
  return differentiate_all([&](ArcPlan& pl) { plan(motion.q, pl, X_parent_joint, true); }, motion.q, axis_, in, sink);
}

void Circ1::sweep_batch(const JointMotion& motion, const Isometry* X_parent_joint, std::span<SweepTask> tasks) const {
  sweep_planned([&](ArcPlan& p) { plan(motion.q, p, X_parent_joint); }, axis_, tasks);
}
std::optional<double> Circ1::flops(const JointMotion& motion, const Isometry* X_parent_joint,
                                   std::span<const Vec3> in) const {
  return planned_flops([&](ArcPlan& p) { plan(motion.q, p, X_parent_joint); }, axis_, in);
}

void Circ2::sweep_batch(const JointMotion& motion, const Isometry* X_parent_joint, std::span<SweepTask> tasks) const {
  sweep_planned([&](ArcPlan& p) { plan(motion.q, p, X_parent_joint); }, axis_, tasks);
}
std::optional<double> Circ2::flops(const JointMotion& motion, const Isometry* X_parent_joint,
                                   std::span<const Vec3> in) const {
  return planned_flops([&](ArcPlan& p) { plan(motion.q, p, X_parent_joint); }, axis_, in);
}

void CircN::sweep_batch(const JointMotion& motion, const Isometry* X_parent_joint, std::span<SweepTask> tasks) const {
  sweep_planned([&](ArcPlan& p) { plan(motion.q, p, X_parent_joint); }, axis_, tasks);
}
std::optional<double> CircN::flops(const JointMotion& motion, const Isometry* X_parent_joint,
                                   std::span<const Vec3> in) const {
  return planned_flops([&](ArcPlan& p) { plan(motion.q, p, X_parent_joint); }, axis_, in);
}

}  // namespace kinsweep
