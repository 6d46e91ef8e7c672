// Braking and uncertainty intervals (Sec. III-B, step 1).
//
// 1-DOF joint, true start q' in q ± Δq and true velocity u in v ± Δv. Until the
// brake acts (time L) the acceleration is bounded by A (A = 0: constant velocity);
// afterwards |u| decreases at a rate of at least a = deceleration / safety_factor
// until standstill. With U the largest true velocity, every position ever reached is
// at most q' + D_hi, where
//   P = U·L + A·L²/2,  V = U + A·L,  D_hi = max(0, P + max(0, V)²/(2a)),
// because the displacement up to L is convex in time and bounded by U·t + A·t²/2, and
// the remaining braking distance is at most max(0, u(L))²/(2a). D_lo is the mirror
// image with the smallest velocity. The bound is attained (start at the position
// bound, velocity at its bound, acceleration A, then deceleration exactly a), so the
// interval is tight. Proof and units: docs/braking.md.
//
// Vehicle: circular braking, s = v·T and α = ω·T with T = L + t_b/2 and
// t_b = max(|v|/a_lin, |ω|/a_ang). s is nondecreasing in v, and in |ω| for v >= 0
// (nonincreasing for v <= 0); α likewise with the roles swapped. So the extremes over
// the uncertainty box are among the corners, with ω = 0 (v = 0) added when the
// interval straddles 0. With latency accelerations A_v, A_ω the box widens by A·L (the
// velocities the brake starts from), and the path during L strays from the arc of
// those velocities by at most A_v·L²/2 + V·A_ω·L³/3 in position and A_ω·L²/2 in
// heading. Proof: docs/braking.md.
#include "kinsweep/joints/braking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "kinsweep/core/error.hpp"

namespace kinsweep {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Outward widening per unit magnitude of the terms summed. Each result takes fewer
// than ten rounded operations, each off by at most kEps/2 relative to the magnitude
// of its operands, so 8·kEps bounds the accumulated rounding error.
constexpr double kRoundingMargin = 8.0 * kEps;

[[noreturn]] void fail(const char* function, const char* parameter, const char* rule, double value) {
  std::ostringstream os;
  os.precision(17);
  os << function << ": " << parameter << " must be " << rule << " (got " << value << ")";
  throw Error(os.str());
}

void require_finite(double x, const char* function, const char* parameter) {
  if (!std::isfinite(x)) fail(function, parameter, "finite", x);
}

void require_nonnegative(double x, const char* function, const char* parameter) {
  if (!std::isfinite(x) || x < 0.0) fail(function, parameter, "finite and >= 0", x);
}

void require_positive(double x, const char* function, const char* parameter) {
  if (!std::isfinite(x) || x <= 0.0) fail(function, parameter, "finite and > 0", x);
}

void require_safety_factor(double x, const char* function) {
  if (!std::isfinite(x) || x < 1.0) fail(function, "safety_factor", "finite and >= 1", x);
}

// Largest displacement in the direction of +u over the whole motion, for a true
// start velocity of at most u: max(0, P + max(0, V)²/(2a)) with P, V as above.
// With `slope`: also the derivative in u, and false at the kink where the reach leaves 0.
double max_displacement(double u, double latency, double latency_acceleration, double a, double* slope = nullptr,
                        bool* smooth = nullptr) {
  const double p = u * latency + 0.5 * latency_acceleration * latency * latency;
  const double v = u + latency_acceleration * latency;
  const double v_pos = std::max(0.0, v);
  const double inner = p + v_pos * v_pos / (2.0 * a);
  if (slope) {
    const double grows = latency + v_pos / a;  // the inner term's slope
    *slope = inner > 0.0 ? grows : 0.0;
    *smooth = inner != 0.0 || grows == 0.0;
  }
  return std::max(0.0, inner);
}

void require_valid(const VehicleBraking& braking, const char* fn) {
  require_nonnegative(braking.latency, fn, "latency");
  require_positive(braking.linear_deceleration, fn, "linear_deceleration");
  require_positive(braking.angular_deceleration, fn, "angular_deceleration");
  require_safety_factor(braking.safety_factor, fn);
  require_nonnegative(braking.linear_velocity_uncertainty, fn, "linear_velocity_uncertainty");
  require_nonnegative(braking.angular_velocity_uncertainty, fn, "angular_velocity_uncertainty");
  require_nonnegative(braking.latency_linear_acceleration, fn, "latency_linear_acceleration");
  require_nonnegative(braking.latency_angular_acceleration, fn, "latency_angular_acceleration");
  require_nonnegative(braking.slip_speed, fn, "slip_speed");
}

// The velocity uncertainties the brake starts from: the measurement's, and what the
// drive may add by the end of the latency.
double linear_spread(const VehicleBraking& b) {
  return b.linear_velocity_uncertainty + b.latency_linear_acceleration * b.latency;
}
double angular_spread(const VehicleBraking& b) {
  return b.angular_velocity_uncertainty + b.latency_angular_acceleration * b.latency;
}

// The latest time (v, ω) reach 0 after the measurement, over the box the brake may start
// from: t_b grows with |v| and |ω|, so its largest value is at the largest magnitudes.
double latest_standstill(double v, double omega, const VehicleBraking& b) {
  const double a_lin = b.linear_deceleration / b.safety_factor, a_ang = b.angular_deceleration / b.safety_factor;
  return b.latency + std::max((std::abs(v) + linear_spread(b)) / a_lin, (std::abs(omega) + angular_spread(b)) / a_ang);
}

}  // namespace

Interval braking_interval(double q, double v, const JointBraking& braking, const std::optional<Interval>& limits) {
  constexpr const char* fn = "braking_interval";
  require_finite(q, fn, "position");
  require_finite(v, fn, "velocity");
  require_nonnegative(braking.latency, fn, "latency");
  require_positive(braking.deceleration, fn, "deceleration");
  require_safety_factor(braking.safety_factor, fn);
  require_nonnegative(braking.position_uncertainty, fn, "position_uncertainty");
  require_nonnegative(braking.velocity_uncertainty, fn, "velocity_uncertainty");
  require_nonnegative(braking.latency_acceleration, fn, "latency_acceleration");
  if (limits) {
    require_finite(limits->lo, fn, "limits.lo");
    require_finite(limits->hi, fn, "limits.hi");
    if (limits->lo > limits->hi) fail(fn, "limits.lo", "<= limits.hi", limits->lo);
  }

  Interval x;
  if (!try_braking_interval(q, v, braking, limits, x)) fail(fn, "velocity", "small enough for a finite braking distance", v);
  return x;
}

bool try_braking_interval(double q, double v, const JointBraking& braking, const std::optional<Interval>& limits,
                          Interval& out) noexcept {
  const double a = braking.deceleration / braking.safety_factor;
  const double dq = braking.position_uncertainty;
  const double u_hi = v + braking.velocity_uncertainty;
  const double u_lo = v - braking.velocity_uncertainty;
  // Motion in the negative direction is the mirror image: negate the velocity.
  const double d_hi = max_displacement(u_hi, braking.latency, braking.latency_acceleration, a);
  const double d_lo = max_displacement(-u_lo, braking.latency, braking.latency_acceleration, a);
  if (!std::isfinite(d_hi) || !std::isfinite(d_lo)) return false;

  Interval x{q - dq - d_lo, q + dq + d_hi};
  // Nothing is rounded when there is nothing to add (joint at rest, exact state).
  if (dq + d_lo > 0.0) x.lo -= kRoundingMargin * (std::abs(q) + dq + d_lo);
  if (dq + d_hi > 0.0) x.hi += kRoundingMargin * (std::abs(q) + dq + d_hi);

  if (limits) {
    // The true coordinate stays within the limits, so clipping keeps every reachable
    // position. An interval wholly beyond a limit contradicts the limits; then it is
    // joined to that limit rather than discarded, trusting neither source alone.
    if (x.hi < limits->lo) {
      x.hi = limits->lo;
    } else if (x.lo > limits->hi) {
      x.lo = limits->hi;
    } else {
      x.lo = std::max(x.lo, limits->lo);
      x.hi = std::min(x.hi, limits->hi);
    }
  }
  out = x;
  return true;
}

bool braking_interval_derivative(double q, double v, const JointBraking& braking, const std::optional<Interval>& limits,
                                 BrakingIntervalDerivative& out) noexcept {
  // try_braking_interval() term by term: x.hi = q + dq + d_hi(v + Δv) widened by
  // kRoundingMargin·(|q| + dq + d_hi), x.lo the mirror image, then the limits.
  const double a = braking.deceleration / braking.safety_factor;
  const double dq = braking.position_uncertainty;
  const double u_hi = v + braking.velocity_uncertainty, u_lo = v - braking.velocity_uncertainty;
  double s_hi = 0.0, s_lo = 0.0;
  bool smooth_hi = true, smooth_lo = true;
  const double d_hi = max_displacement(u_hi, braking.latency, braking.latency_acceleration, a, &s_hi, &smooth_hi);
  const double d_lo = max_displacement(-u_lo, braking.latency, braking.latency_acceleration, a, &s_lo, &smooth_lo);
  bool smooth = smooth_hi && smooth_lo;
  const double sign_q = q > 0.0 ? 1.0 : q < 0.0 ? -1.0 : 0.0;
  const double m_hi = dq + d_hi > 0.0 ? kRoundingMargin : 0.0, m_lo = dq + d_lo > 0.0 ? kRoundingMargin : 0.0;
  out.hi_q = 1.0 + m_hi * sign_q;
  out.hi_v = (1.0 + m_hi) * s_hi;
  out.lo_q = 1.0 - m_lo * sign_q;
  out.lo_v = (1.0 + m_lo) * s_lo;  // d_lo grows as −u_lo does
  Interval x;
  if (!try_braking_interval(q, v, braking, std::nullopt, x)) return false;
  if (limits) {
    const auto held = [&](double& d_q, double& d_v) { d_q = 0.0, d_v = 0.0; };
    if (x.hi < limits->lo) {
      held(out.hi_q, out.hi_v);
    } else if (x.lo > limits->hi) {
      held(out.lo_q, out.lo_v);
    } else {
      if (x.lo < limits->lo) held(out.lo_q, out.lo_v);
      if (x.hi > limits->hi) held(out.hi_q, out.hi_v);
      if (x.lo == limits->lo || x.hi == limits->hi) smooth = false;
    }
    if (x.hi == limits->lo || x.lo == limits->hi) smooth = false;
  }
  return smooth;
}

VehicleBrakingIntervals vehicle_braking_intervals(double v, double omega, const VehicleBraking& braking) {
  constexpr const char* fn = "vehicle_braking_intervals";
  require_finite(v, fn, "linear_velocity");
  require_finite(omega, fn, "angular_velocity");
  require_valid(braking, fn);

  VehicleBrakingIntervals out;
  if (!try_vehicle_braking_intervals(v, omega, braking, out)) {
    if (!std::isfinite(out.s.lo) || !std::isfinite(out.s.hi))
      fail(fn, "linear_velocity", "small enough for a finite braking distance", v);
    fail(fn, "angular_velocity", "small enough for a finite braking angle", omega);
  }
  return out;
}

bool try_vehicle_braking_intervals(double v, double omega, const VehicleBraking& braking,
                                   VehicleBrakingIntervals& out) noexcept {
  const double a_lin = braking.linear_deceleration / braking.safety_factor;
  const double a_ang = braking.angular_deceleration / braking.safety_factor;

  // Candidate velocities at the brake's start: the ends of each uncertainty interval,
  // and 0 inside it.
  const double dv = linear_spread(braking), dw = angular_spread(braking);
  double vs[3] = {v - dv, v + dv, 0.0};
  double ws[3] = {omega - dw, omega + dw, 0.0};
  const int nv = (vs[0] < 0.0 && vs[1] > 0.0) ? 3 : 2;
  const int nw = (ws[0] < 0.0 && ws[1] > 0.0) ? 3 : 2;

  constexpr double inf = std::numeric_limits<double>::infinity();
  out = VehicleBrakingIntervals{{inf, -inf}, {inf, -inf}};
  for (int i = 0; i < nv; ++i) {
    for (int j = 0; j < nw; ++j) {
      const double t_b = std::max(std::abs(vs[i]) / a_lin, std::abs(ws[j]) / a_ang);
      const double t = braking.latency + 0.5 * t_b;
      const double s = vs[i] * t;
      const double alpha = ws[j] * t;
      out.s.lo = std::min(out.s.lo, s);
      out.s.hi = std::max(out.s.hi, s);
      out.alpha.lo = std::min(out.alpha.lo, alpha);
      out.alpha.hi = std::max(out.alpha.hi, alpha);
    }
  }
  if (!std::isfinite(out.s.lo) || !std::isfinite(out.s.hi) || !std::isfinite(out.alpha.lo) || !std::isfinite(out.alpha.hi))
    return false;

  // s and α are products of a few rounded terms: widen each end by its own magnitude.
  out.s.lo -= kRoundingMargin * std::abs(out.s.lo);
  out.s.hi += kRoundingMargin * std::abs(out.s.hi);
  out.alpha.lo -= kRoundingMargin * std::abs(out.alpha.lo);
  out.alpha.hi += kRoundingMargin * std::abs(out.alpha.hi);

  // The reference motion holds the brake's start velocities (v_L, ω_L) through the
  // latency: an arc of the box. The true path differs only during the latency, where
  // |v − v_L| <= A_v·(L − t) and |ω − ω_L| <= A_ω·(L − t); integrated, the heading
  // differs by at most A_ω·L²/2 and the position by A_v·L²/2 + V·A_ω·L³/3. A point at
  // ρ from the axis then differs by that plus the heading error times its distance from
  // the vehicle, at most ρ + max|s| + the position error (docs/braking.md).
  //
  // Slip slides the base without turning it: a translation of at most slip_speed times
  // the time until (v, ω) reach 0, added to every point's deviation, forward or lifted.
  const double L = braking.latency;
  const double a_v = braking.latency_linear_acceleration, a_w = braking.latency_angular_acceleration;
  if (a_v > 0.0 || a_w > 0.0 || braking.slip_speed > 0.0) {
    const double v_max = std::abs(v) + dv;
    const double pos = 0.5 * a_v * L * L + v_max * a_w * L * L * L / 3.0;
    const double heading = 0.5 * a_w * L * L;
    const double s_max = std::max(std::abs(out.s.lo), std::abs(out.s.hi));
    const double slide = braking.slip_speed * latest_standstill(v, omega, braking);
    out.deviation.heading = heading * (1.0 + kRoundingMargin);
    out.deviation.path = (pos + heading * (s_max + pos) + slide) * (1.0 + kRoundingMargin);
    if (!std::isfinite(out.deviation.path) || !std::isfinite(out.deviation.heading)) return false;
  }
  return true;
}

double stop_time(double v, const JointBraking& braking) {
  constexpr const char* fn = "stop_time";
  require_finite(v, fn, "velocity");
  require_nonnegative(braking.latency, fn, "latency");
  require_positive(braking.deceleration, fn, "deceleration");
  require_safety_factor(braking.safety_factor, fn);
  require_nonnegative(braking.velocity_uncertainty, fn, "velocity_uncertainty");
  require_nonnegative(braking.latency_acceleration, fn, "latency_acceleration");
  const double a = braking.deceleration / braking.safety_factor;
  // |u(L)| <= |u(0)| + A·L <= |v| + Δv + A·L; from there |u| falls at a rate of at least a.
  const double speed = std::abs(v) + braking.velocity_uncertainty + braking.latency_acceleration * braking.latency;
  const double t = braking.latency + speed / a;
  if (!std::isfinite(t)) fail(fn, "velocity", "small enough for a finite stop time", v);
  return t + kRoundingMargin * t;
}

double vehicle_stop_time(double v, double omega, const VehicleBraking& braking) {
  constexpr const char* fn = "vehicle_stop_time";
  require_finite(v, fn, "linear_velocity");
  require_finite(omega, fn, "angular_velocity");
  require_valid(braking, fn);
  const double t = latest_standstill(v, omega, braking);
  if (!std::isfinite(t)) fail(fn, "linear_velocity", "small enough for a finite stop time", v);
  return t + kRoundingMargin * t;
}

}  // namespace kinsweep
