// Braking intervals (Sec. III-B step 1) against simulated braking motions.
//
// Each simulated motion starts within the measurement uncertainty, keeps its velocity
// (or accelerates within the latency bound) until the brake acts, then decelerates at
// the assumed rate or harder until standstill; it is integrated in small steps and
// every position is checked against the interval. Tightness: motions started at the
// uncertainty bounds with exactly the assumed deceleration must reach both ends.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "kinsweep/core/error.hpp"
#include "kinsweep/joints/braking.hpp"

namespace kinsweep {
namespace {

// ----------------------------------------------------------------------------------
// 1-DOF simulation

enum class Brakes { Assumed, Stronger };
enum class LatencyAccel { None, Plus, Minus, Random };

struct Motion1 {
  double q0 = 0.0;  // true start position
  double u0 = 0.0;  // true start velocity
  Brakes brakes = Brakes::Assumed;
  LatencyAccel latency_accel = LatencyAccel::None;
};

// Integrates one motion with piecewise-constant acceleration, exact within each step
// (the stop inside a step is found exactly), and calls visit(position) at every step.
template <class Visit>
void simulate_joint(const Motion1& m, const JointBraking& b, std::mt19937_64& rng, Visit&& visit) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double a = b.deceleration / b.safety_factor;
  double p = m.q0, u = m.u0;
  visit(p);
  // Latency: |acceleration| <= latency_acceleration.
  const int n_lat = std::max(1, static_cast<int>(std::ceil(b.latency / 1e-3)));
  const double h_lat = b.latency / n_lat;
  for (int k = 0; k < n_lat && b.latency > 0.0; ++k) {
    double c = 0.0;
    switch (m.latency_accel) {
      case LatencyAccel::None: c = 0.0; break;
      case LatencyAccel::Plus: c = b.latency_acceleration; break;
      case LatencyAccel::Minus: c = -b.latency_acceleration; break;
      case LatencyAccel::Random: c = b.latency_acceleration * (2.0 * unit(rng) - 1.0); break;
    }
    p += u * h_lat + 0.5 * c * h_lat * h_lat;
    u += c * h_lat;
    visit(p);
  }
  // Braking: |u| decreases at rate d >= a until 0; no reversal.
  const double u_abs = std::abs(u);
  const double h = std::max(1e-6, u_abs / a / 200.0);  // about 200 steps to standstill
  while (u != 0.0) {
    const double d = m.brakes == Brakes::Assumed ? a : a * (1.0 + 3.0 * unit(rng));
    const double sign = u > 0.0 ? 1.0 : -1.0;
    if (std::abs(u) <= d * h) {
      const double tau = std::abs(u) / d;
      p += 0.5 * u * tau;
      u = 0.0;
    } else {
      p += u * h - 0.5 * sign * d * h * h;
      u -= sign * d * h;
    }
    visit(p);
  }
}

struct Stats1 {
  long positions = 0;
  double worst_margin = std::numeric_limits<double>::infinity();  // min distance inside
  double min_pos = std::numeric_limits<double>::infinity();
  double max_pos = -std::numeric_limits<double>::infinity();
};

// Samples `motions` motions over the uncertainty box (each coordinate on one of its
// bounds two times in three) and checks every position. Returns the statistics.
Stats1 check_joint_case(double q, double v, const JointBraking& b, int motions, std::uint64_t seed) {
  const Interval x = braking_interval(q, v, b);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> sym(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 2);
  Stats1 st;
  const double tol = 1e-12 * (1.0 + std::abs(x.lo) + std::abs(x.hi));
  auto visit = [&](const Motion1& m) {
    return [&st, &x, tol, m](double p) {
      ++st.positions;
      st.worst_margin = std::min(st.worst_margin, std::min(p - x.lo, x.hi - p));
      st.min_pos = std::min(st.min_pos, p);
      st.max_pos = std::max(st.max_pos, p);
      if (p < x.lo - tol || p > x.hi + tol) {
        ADD_FAILURE() << "position " << p << " outside [" << x.lo << ", " << x.hi << "], q0=" << m.q0
                      << " u0=" << m.u0;
      }
    };
  };
  // The two extremal motions: start at a corner of the uncertainty box, push with
  // the full latency acceleration, brake with exactly the assumed deceleration.
  for (double sgn : {-1.0, 1.0}) {
    Motion1 e;
    e.q0 = q + sgn * b.position_uncertainty;
    e.u0 = v + sgn * b.velocity_uncertainty;
    e.latency_accel = sgn > 0 ? LatencyAccel::Plus : LatencyAccel::Minus;
    simulate_joint(e, b, rng, visit(e));
  }
  for (int i = 0; i < motions; ++i) {
    Motion1 m;
    const int corner = pick(rng);  // 0: interior, 1: -bound, 2: +bound
    const double xi = corner == 0 ? sym(rng) : (corner == 1 ? -1.0 : 1.0);
    const int vcorner = pick(rng);
    const double eta = vcorner == 0 ? sym(rng) : (vcorner == 1 ? -1.0 : 1.0);
    m.q0 = q + xi * b.position_uncertainty;
    m.u0 = v + eta * b.velocity_uncertainty;
    m.brakes = (i / 4) % 2 == 0 ? Brakes::Assumed : Brakes::Stronger;
    m.latency_accel = static_cast<LatencyAccel>(i % 4);
    simulate_joint(m, b, rng, visit(m));
  }
  // Tight: the extremal motions reach both ends.
  const double tight_tol = 1e-9 * (1.0 + std::abs(x.lo) + std::abs(x.hi));
  EXPECT_NEAR(st.max_pos, x.hi, tight_tol) << "upper end not reached";
  EXPECT_NEAR(st.min_pos, x.lo, tight_tol) << "lower end not reached";
  return st;
}

struct JointCase {
  const char* name;
  double q, v;
  JointBraking b;
};

JointBraking make_braking(double latency, double decel, double sf, double dq, double dv, double lat_acc = 0.0) {
  JointBraking b;
  b.latency = latency;
  b.deceleration = decel;
  b.safety_factor = sf;
  b.position_uncertainty = dq;
  b.velocity_uncertainty = dv;
  b.latency_acceleration = lat_acc;
  return b;
}

TEST(BrakingInterval, ClosedForm) {
  // a = 4/2 = 2; D = v·L + v²/(2a) = 2·0.1 + 4/4 = 1.2.
  const Interval x = braking_interval(0.0, 2.0, make_braking(0.1, 4.0, 2.0, 0.0, 0.0));
  EXPECT_EQ(x.lo, 0.0);
  EXPECT_NEAR(x.hi, 1.2, 1e-14);
  EXPECT_GE(x.hi, 1.2);
  // Mirror.
  const Interval y = braking_interval(0.0, -2.0, make_braking(0.1, 4.0, 2.0, 0.0, 0.0));
  EXPECT_NEAR(y.lo, -1.2, 1e-14);
  EXPECT_EQ(y.hi, 0.0);
  // At rest and exact: a point, not widened.
  const Interval r = braking_interval(0.7, 0.0, make_braking(0.1, 4.0, 2.0, 0.0, 0.0));
  EXPECT_EQ(r.lo, 0.7);
  EXPECT_EQ(r.hi, 0.7);
  // Position uncertainty only.
  const Interval u = braking_interval(0.7, 0.0, make_braking(0.1, 4.0, 2.0, 0.01, 0.0));
  EXPECT_NEAR(u.lo, 0.69, 1e-14);
  EXPECT_NEAR(u.hi, 0.71, 1e-14);
  EXPECT_LE(u.lo, 0.69);
  EXPECT_GE(u.hi, 0.71);
  // Latency acceleration: U = 1, A = 2, L = 0.5: P = 0.5 + 0.25, V = 2, D = 0.75 + 4/2 = 2.75 (a = 1).
  const Interval w = braking_interval(0.0, 1.0, make_braking(0.5, 1.0, 1.0, 0.0, 0.0, 2.0));
  EXPECT_NEAR(w.hi, 2.75, 1e-14);
  // ... and the backward end: u starts at 1 and is pushed back by -A: P = 0.5 - 0.25 > 0,
  // V = 0: the motion never goes below the start.
  EXPECT_EQ(w.lo, 0.0);
  // Safety factor 2 (Sec. V) halves the deceleration: twice the braking distance.
  const Interval s1 = braking_interval(0.0, 1.0, make_braking(0.0, 2.0, 1.0, 0.0, 0.0));
  const Interval s2 = braking_interval(0.0, 1.0, make_braking(0.0, 2.0, 2.0, 0.0, 0.0));
  EXPECT_NEAR(s2.hi, 2.0 * s1.hi, 1e-14);
}

TEST(BrakingInterval, ContainsSimulatedMotions) {
  // Scene C style (no safety factor), Sec. V style (safety factor 2), straddling
  // velocity intervals, no latency, prismatic units, latency acceleration.
  const std::vector<JointCase> cases = {
      {"scene_c_revolute", 0.3, 1.2, make_braking(0.02, 6.0, 1.0, 0.002, 0.02)},
      {"safety_factor_2", -0.4, -0.8, make_braking(0.01, 8.0, 2.0, 0.001, 0.01)},
      {"straddling_velocity", 1.0, 0.01, make_braking(0.05, 3.0, 1.5, 0.003, 0.05)},
      {"at_rest_uncertain", 0.0, 0.0, make_braking(0.05, 3.0, 1.0, 0.003, 0.05)},
      {"no_latency", 2.0, 2.0, make_braking(0.0, 10.0, 1.0, 0.0, 0.1)},
      {"prismatic_m", 0.25, 0.5, make_braking(0.004, 2.0, 2.0, 1e-4, 0.005)},
      {"latency_acceleration", 0.0, 0.3, make_braking(0.08, 4.0, 1.0, 0.002, 0.02, 5.0)},
      {"latency_accel_reverses", 0.0, -0.1, make_braking(0.1, 4.0, 1.0, 0.0, 0.05, 3.0)},
  };
  long total = 0;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    SCOPED_TRACE(cases[c].name);
    const Stats1 st = check_joint_case(cases[c].q, cases[c].v, cases[c].b, 4000, 1000 + c);
    total += st.positions;
    std::printf("[braking] %-24s positions %8ld  worst margin %.3e\n", cases[c].name, st.positions,
                st.worst_margin);
  }
  EXPECT_GE(total, 100000);
}

TEST(BrakingInterval, RandomParameters) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  long total = 0;
  double worst = std::numeric_limits<double>::infinity();
  for (int c = 0; c < 60; ++c) {
    const double q = 4.0 * U(rng) - 2.0;
    const double v = 6.0 * U(rng) - 3.0;
    const JointBraking b = make_braking(0.1 * U(rng), 0.5 + 10.0 * U(rng), 1.0 + 2.0 * U(rng), 0.01 * U(rng),
                                        0.3 * U(rng), c % 3 == 0 ? 5.0 * U(rng) : 0.0);
    SCOPED_TRACE(c);
    const Stats1 st = check_joint_case(q, v, b, 600, 7000 + c);
    total += st.positions;
    worst = std::min(worst, st.worst_margin);
  }
  std::printf("[braking] random parameters: 60 cases, positions %ld, worst margin %.3e\n", total, worst);
  EXPECT_GE(total, 100000);
}

TEST(BrakingInterval, ClipsToLimits) {
  const JointBraking b = make_braking(0.02, 4.0, 1.0, 0.01, 0.1);
  const Interval free = braking_interval(1.0, 2.0, b);
  const Interval clipped = braking_interval(1.0, 2.0, b, Interval{-1.5, 1.5});
  EXPECT_EQ(clipped.lo, free.lo);
  EXPECT_EQ(clipped.hi, 1.5);
  const Interval both = braking_interval(0.0, 0.0, make_braking(0.0, 1.0, 1.0, 3.0, 0.0), Interval{-1.0, 2.0});
  EXPECT_EQ(both.lo, -1.0);
  EXPECT_EQ(both.hi, 2.0);
  // Wholly beyond the upper limit: joined to the limit, never inverted or dropped.
  const Interval beyond = braking_interval(2.0, 0.5, b, Interval{-1.5, 1.5});
  EXPECT_EQ(beyond.lo, 1.5);
  EXPECT_GT(beyond.hi, 2.0);
  const Interval below = braking_interval(-2.0, -0.5, b, Interval{-1.5, 1.5});
  EXPECT_LT(below.lo, -2.0);
  EXPECT_EQ(below.hi, -1.5);
  // Limits are a point.
  const Interval point = braking_interval(0.0, 1.0, b, Interval{0.0, 0.0});
  EXPECT_EQ(point.lo, 0.0);
  EXPECT_EQ(point.hi, 0.0);
}

// ----------------------------------------------------------------------------------
// Errors name the parameter.

void expect_error_naming(const std::function<void()>& f, const std::string& name) {
  try {
    f();
    ADD_FAILURE() << "no Error for " << name;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  } catch (...) {
    ADD_FAILURE() << "wrong exception type for " << name;
  }
}

TEST(BrakingInterval, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const JointBraking ok = make_braking(0.01, 2.0, 2.0, 0.001, 0.01);
  auto with = [&](auto set) {
    JointBraking b = ok;
    set(b);
    return b;
  };
  expect_error_naming([&] { braking_interval(nan, 0.0, ok); }, "position");
  expect_error_naming([&] { braking_interval(inf, 0.0, ok); }, "position");
  expect_error_naming([&] { braking_interval(0.0, nan, ok); }, "velocity");
  expect_error_naming([&] { braking_interval(0.0, -inf, ok); }, "velocity");
  expect_error_naming([&] { braking_interval(0, 0, with([](auto& b) { b.latency = -1e-3; })); }, "latency");
  expect_error_naming([&] { braking_interval(0, 0, with([&](auto& b) { b.latency = nan; })); }, "latency");
  expect_error_naming([&] { braking_interval(0, 0, with([](auto& b) { b.deceleration = 0.0; })); }, "deceleration");
  expect_error_naming([&] { braking_interval(0, 0, with([](auto& b) { b.deceleration = -2.0; })); }, "deceleration");
  expect_error_naming([&] { braking_interval(0, 0, with([&](auto& b) { b.deceleration = inf; })); }, "deceleration");
  expect_error_naming([&] { braking_interval(0, 0, with([](auto& b) { b.safety_factor = 0.5; })); }, "safety_factor");
  expect_error_naming([&] { braking_interval(0, 0, with([&](auto& b) { b.safety_factor = nan; })); }, "safety_factor");
  expect_error_naming([&] { braking_interval(0, 0, with([](auto& b) { b.position_uncertainty = -1.0; })); },
                      "position_uncertainty");
  expect_error_naming([&] { braking_interval(0, 0, with([](auto& b) { b.velocity_uncertainty = -1.0; })); },
                      "velocity_uncertainty");
  expect_error_naming([&] { braking_interval(0, 0, with([&](auto& b) { b.velocity_uncertainty = inf; })); },
                      "velocity_uncertainty");
  expect_error_naming([&] { braking_interval(0, 0, with([](auto& b) { b.latency_acceleration = -1.0; })); },
                      "latency_acceleration");
  expect_error_naming([&] { braking_interval(0, 0, ok, Interval{1.0, -1.0}); }, "limits");
  expect_error_naming([&] { braking_interval(0, 0, ok, Interval{nan, 1.0}); }, "limits");
  expect_error_naming([&] { braking_interval(0, 1e200, ok); }, "velocity");  // overflows
  // Boundary values are valid.
  EXPECT_NO_THROW(braking_interval(0, 0, make_braking(0.0, 1e-9, 1.0, 0.0, 0.0)));
}

// ----------------------------------------------------------------------------------
// Vehicle: circular braking

// X_veh(s, α) of eq. (20), applied to the reference point: its position.
void x_veh_position(double s, double alpha, double* x, double* y) {
  const double h = 0.5 * alpha;
  const double sinc = std::abs(h) < 1e-12 ? 1.0 : std::sin(h) / h;
  *x = s * sinc * std::cos(h);
  *y = s * sinc * std::sin(h);
}

// Is (s, α) = λ·(s', α') for some λ in [0, 1] and (s', α') in box (widened by tol)?
// Equivalently some μ = 1/λ >= 1 puts μ·(s, α) in the box.
bool on_scaled_box(double s, double alpha, const VehicleBrakingIntervals& box, double tol) {
  double mu_lo = 1.0, mu_hi = std::numeric_limits<double>::infinity();
  auto constrain = [&](double val, const Interval& iv) {
    const double lo = iv.lo - tol, hi = iv.hi + tol;
    if (std::abs(val) <= 1e-300) {
      if (lo > 0.0 || hi < 0.0) mu_hi = -1.0;
      return;
    }
    double m0 = lo / val, m1 = hi / val;
    if (m0 > m1) std::swap(m0, m1);
    mu_lo = std::max(mu_lo, m0);
    mu_hi = std::min(mu_hi, m1);
  };
  if (s == 0.0 && alpha == 0.0) return true;  // λ = 0
  constrain(s, box.s);
  constrain(alpha, box.alpha);
  return mu_lo <= mu_hi;
}

struct PoseState {
  double x = 0, y = 0, th = 0;
};

// Unicycle dynamics x' = v cos θ, y' = v sin θ, θ' = ω, with (v, ω) linear in time
// within the step: one RK4 step.
PoseState rk4(const PoseState& p, double v0, double w0, double v1, double w1, double h) {
  auto f = [](const PoseState& s, double v, double w) { return PoseState{v * std::cos(s.th), v * std::sin(s.th), w}; };
  auto add = [](const PoseState& s, const PoseState& d, double k) {
    return PoseState{s.x + k * d.x, s.y + k * d.y, s.th + k * d.th};
  };
  const double vm = 0.5 * (v0 + v1), wm = 0.5 * (w0 + w1);
  const PoseState k1 = f(p, v0, w0);
  const PoseState k2 = f(add(p, k1, 0.5 * h), vm, wm);
  const PoseState k3 = f(add(p, k2, 0.5 * h), vm, wm);
  const PoseState k4 = f(add(p, k3, h), v1, w1);
  return PoseState{p.x + h / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x), p.y + h / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y),
                   p.th + h / 6 * (k1.th + 2 * k2.th + 2 * k3.th + k4.th)};
}

struct VehicleStats {
  long poses = 0;
  double worst_pose_error = 0.0;  // |integrated pose - X_veh(s(t), α(t))|
  double s_min = std::numeric_limits<double>::infinity(), s_max = -std::numeric_limits<double>::infinity();
  double a_min = std::numeric_limits<double>::infinity(), a_max = -std::numeric_limits<double>::infinity();
  double worst_margin = std::numeric_limits<double>::infinity();  // assumed-braking standstill inside box
};

// Simulates one circular braking from true (v, ω): constant through the latency, then
// v(t) = v·φ(t), ω(t) = ω·φ(t) with φ falling from 1 to 0 at rate >= 1/t_b.
void simulate_vehicle(double v, double w, const VehicleBraking& b, bool stronger, std::mt19937_64& rng,
                      const VehicleBrakingIntervals& box, VehicleStats& st) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double a_lin = b.linear_deceleration / b.safety_factor;
  const double a_ang = b.angular_deceleration / b.safety_factor;
  const double t_b = std::max(std::abs(v) / a_lin, std::abs(w) / a_ang);
  PoseState pose;
  double s = 0.0, alpha = 0.0;
  auto visit = [&] {
    ++st.poses;
    double x, y;
    x_veh_position(s, alpha, &x, &y);
    st.worst_pose_error =
        std::max({st.worst_pose_error, std::hypot(pose.x - x, pose.y - y), std::abs(pose.th - alpha)});
    EXPECT_TRUE(on_scaled_box(s, alpha, box, 1e-12)) << "s=" << s << " alpha=" << alpha;
  };
  visit();
  const int n_lat = std::max(1, static_cast<int>(std::ceil(b.latency / 2e-3)));
  const double h_lat = b.latency / n_lat;
  for (int k = 0; k < n_lat && b.latency > 0.0; ++k) {
    pose = rk4(pose, v, w, v, w, h_lat);
    s += v * h_lat;
    alpha += w * h_lat;
    visit();
  }
  if (t_b > 0.0) {
    const double h = t_b / 200.0;
    double phi = 1.0;
    while (phi > 0.0) {
      const double rate = (stronger ? 1.0 + 3.0 * unit(rng) : 1.0) / t_b;
      double step = h;
      double phi1 = phi - rate * h;
      if (phi1 <= 0.0) {
        step = phi / rate;
        phi1 = 0.0;
      }
      pose = rk4(pose, v * phi, w * phi, v * phi1, w * phi1, step);
      s += 0.5 * v * (phi + phi1) * step;  // exact for φ linear in the step
      alpha += 0.5 * w * (phi + phi1) * step;
      phi = phi1;
      visit();
    }
  }
  // Harder braking stops earlier on the same ray, λ < 1: only the assumed braking
  // must end inside the box itself.
  if (stronger) return;
  st.s_min = std::min(st.s_min, s);
  st.s_max = std::max(st.s_max, s);
  st.a_min = std::min(st.a_min, alpha);
  st.a_max = std::max(st.a_max, alpha);
  st.worst_margin = std::min({st.worst_margin, s - box.s.lo, box.s.hi - s, alpha - box.alpha.lo, box.alpha.hi - alpha});
}

VehicleBraking make_vehicle(double latency, double lin, double ang, double sf, double dv, double dw) {
  VehicleBraking b;
  b.latency = latency;
  b.linear_deceleration = lin;
  b.angular_deceleration = ang;
  b.safety_factor = sf;
  b.linear_velocity_uncertainty = dv;
  b.angular_velocity_uncertainty = dw;
  return b;
}

struct VehicleCase {
  const char* name;
  double v, w;
  VehicleBraking b;
};

const std::vector<VehicleCase>& vehicle_cases() {
  static const std::vector<VehicleCase> cases = {
      {"forward_left", 0.8, 0.5, make_vehicle(0.05, 1.0, 2.0, 1.0, 0.05, 0.05)},
      {"backward_right_sf2", -0.6, -0.9, make_vehicle(0.03, 1.5, 1.0, 2.0, 0.02, 0.1)},
      {"straight_straddles_w", 1.2, 0.0, make_vehicle(0.04, 2.0, 3.0, 2.0, 0.05, 0.08)},
      {"spin_on_spot", 0.0, 1.5, make_vehicle(0.04, 2.0, 3.0, 1.0, 0.1, 0.05)},
      {"both_straddle", 0.02, -0.03, make_vehicle(0.1, 1.0, 1.0, 1.0, 0.1, 0.1)},
      {"angular_dominates", 0.3, 2.5, make_vehicle(0.02, 3.0, 1.0, 1.0, 0.02, 0.2)},
      {"no_latency", 1.0, -0.4, make_vehicle(0.0, 1.0, 1.0, 2.0, 0.1, 0.1)},
      // ω = 0 (v = 0) inside the interval shortens the braking: the extreme needs it.
      {"turn_straddles_w", 0.3, 0.0, make_vehicle(0.02, 3.0, 1.0, 1.0, 0.0, 1.0)},
      {"spin_straddles_v", 0.0, 0.2, make_vehicle(0.02, 0.5, 2.0, 1.0, 0.5, 0.05)},
  };
  return cases;
}

TEST(VehicleBraking, CircularBrakingIsOnScaledBox) {
  long total = 0;
  for (std::size_t c = 0; c < vehicle_cases().size(); ++c) {
    const VehicleCase& vc = vehicle_cases()[c];
    SCOPED_TRACE(vc.name);
    const VehicleBrakingIntervals box = vehicle_braking_intervals(vc.v, vc.w, vc.b);
    std::mt19937_64 rng(500 + c);
    std::uniform_real_distribution<double> sym(-1.0, 1.0);
    VehicleStats st;
    // Corners and midpoints of the uncertainty box (incl. 0 when straddled), assumed
    // braking: these reach the ends of the intervals.
    for (double ev : {-1.0, 0.0, 1.0}) {
      for (double ew : {-1.0, 0.0, 1.0}) {
        simulate_vehicle(vc.v + ev * vc.b.linear_velocity_uncertainty, vc.w + ew * vc.b.angular_velocity_uncertainty,
                         vc.b, false, rng, box, st);
      }
    }
    const double lo_v = vc.v - vc.b.linear_velocity_uncertainty, hi_v = vc.v + vc.b.linear_velocity_uncertainty;
    const double lo_w = vc.w - vc.b.angular_velocity_uncertainty, hi_w = vc.w + vc.b.angular_velocity_uncertainty;
    if (lo_v < 0 && hi_v > 0)
      for (double ew : {-1.0, 1.0}) simulate_vehicle(0.0, vc.w + ew * vc.b.angular_velocity_uncertainty, vc.b, false, rng, box, st);
    if (lo_w < 0 && hi_w > 0)
      for (double ev : {-1.0, 1.0}) simulate_vehicle(vc.v + ev * vc.b.linear_velocity_uncertainty, 0.0, vc.b, false, rng, box, st);
    // Random true velocities, assumed and stronger brakes.
    for (int i = 0; i < 300; ++i) {
      simulate_vehicle(vc.v + sym(rng) * vc.b.linear_velocity_uncertainty, vc.w + sym(rng) * vc.b.angular_velocity_uncertainty,
                       vc.b, i % 2 == 1, rng, box, st);
    }
    total += st.poses;
    // Tight: the simulated standstill poses reach every end of both intervals.
    const double tol = 1e-9;
    EXPECT_NEAR(st.s_min, box.s.lo, tol);
    EXPECT_NEAR(st.s_max, box.s.hi, tol);
    EXPECT_NEAR(st.a_min, box.alpha.lo, tol);
    EXPECT_NEAR(st.a_max, box.alpha.hi, tol);
    EXPECT_GE(st.worst_margin, -1e-12);
    // The integrated pose follows eq. (20) along the whole braking.
    EXPECT_LT(st.worst_pose_error, 1e-9);
    std::printf("[vehicle] %-20s poses %6ld  s [% .5f, % .5f]  alpha [% .5f, % .5f]  margin %.1e  pose err %.1e\n",
                vc.name, st.poses, box.s.lo, box.s.hi, box.alpha.lo, box.alpha.hi, st.worst_margin,
                st.worst_pose_error);
  }
  EXPECT_GE(total, 100000);
}

// The standstill map F(v, ω) = (v, ω)·(L + t_b/2) on a dense grid of the uncertainty
// box stays inside the intervals, and its extremes approach their ends: a direct
// check of the corner argument, including the interior of the box.
TEST(VehicleBraking, GridOfUncertaintyBox) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  long samples = 0;
  for (int c = 0; c < 40; ++c) {
    const double v = 4.0 * U(rng) - 2.0, w = 3.0 * U(rng) - 1.5;
    const VehicleBraking b =
        make_vehicle(0.1 * U(rng), 0.3 + 2.0 * U(rng), 0.3 + 3.0 * U(rng), 1.0 + U(rng), 0.5 * U(rng), 0.8 * U(rng));
    const VehicleBrakingIntervals box = vehicle_braking_intervals(v, w, b);
    const double a_lin = b.linear_deceleration / b.safety_factor, a_ang = b.angular_deceleration / b.safety_factor;
    double s0 = 1e300, s1 = -1e300, al0 = 1e300, al1 = -1e300;
    const int n = 100;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        const double vt = v + b.linear_velocity_uncertainty * (2.0 * i / n - 1.0);
        const double wt = w + b.angular_velocity_uncertainty * (2.0 * j / n - 1.0);
        const double t = b.latency + 0.5 * std::max(std::abs(vt) / a_lin, std::abs(wt) / a_ang);
        const double s = vt * t, al = wt * t;
        ++samples;
        ASSERT_TRUE(box.s.contains(s)) << c << ": s=" << s;
        ASSERT_TRUE(box.alpha.contains(al)) << c << ": alpha=" << al;
        s0 = std::min(s0, s), s1 = std::max(s1, s), al0 = std::min(al0, al), al1 = std::max(al1, al);
      }
    }
    // The grid holds the corners but ω = 0 (v = 0) only within one grid step δ; near
    // there s moves by at most |v|/(2 a_ang)·δω and α by |ω|/(2 a_lin)·δv.
    const double v_max = std::abs(v) + b.linear_velocity_uncertainty;
    const double w_max = std::abs(w) + b.angular_velocity_uncertainty;
    const double gs = v_max / (2.0 * a_ang) * (2.0 * b.angular_velocity_uncertainty / n);
    const double ga = w_max / (2.0 * a_lin) * (2.0 * b.linear_velocity_uncertainty / n);
    EXPECT_NEAR(s0, box.s.lo, 1e-12 + gs);
    EXPECT_NEAR(s1, box.s.hi, 1e-12 + gs);
    EXPECT_NEAR(al0, box.alpha.lo, 1e-12 + ga);
    EXPECT_NEAR(al1, box.alpha.hi, 1e-12 + ga);
  }
  std::printf("[vehicle] grid: 40 cases, %ld samples of F(v, omega)\n", samples);
  EXPECT_GE(samples, 100000);
}

TEST(VehicleBraking, ClosedForm) {
  // a_lin = 1, a_ang = 2 (sf 1); v = 2, ω = 1: t_b = max(2, 0.5) = 2, T = 0.1 + 1.
  const VehicleBrakingIntervals r = vehicle_braking_intervals(2.0, 1.0, make_vehicle(0.1, 1.0, 2.0, 1.0, 0.0, 0.0));
  EXPECT_NEAR(r.s.lo, 2.2, 1e-14);
  EXPECT_NEAR(r.s.hi, 2.2, 1e-14);
  EXPECT_NEAR(r.alpha.lo, 1.1, 1e-14);
  EXPECT_NEAR(r.alpha.hi, 1.1, 1e-14);
  EXPECT_LE(r.s.lo, 2.2);
  EXPECT_GE(r.s.hi, 2.2);
  // Turning on the spot: s = 0 exactly.
  const VehicleBrakingIntervals spin = vehicle_braking_intervals(0.0, 1.0, make_vehicle(0.0, 1.0, 1.0, 2.0, 0.0, 0.0));
  EXPECT_EQ(spin.s.lo, 0.0);
  EXPECT_EQ(spin.s.hi, 0.0);
  EXPECT_NEAR(spin.alpha.hi, 1.0, 1e-14);  // ω·t_b/2 with t_b = 1/(1/2) = 2
  // At rest, exact: the zero box.
  const VehicleBrakingIntervals rest = vehicle_braking_intervals(0.0, 0.0, make_vehicle(0.1, 1.0, 1.0, 2.0, 0.0, 0.0));
  EXPECT_EQ(rest.s.lo, 0.0);
  EXPECT_EQ(rest.s.hi, 0.0);
  EXPECT_EQ(rest.alpha.lo, 0.0);
  EXPECT_EQ(rest.alpha.hi, 0.0);
  // Straddling ω: the s maximum needs the largest |ω| (it lengthens the braking), and
  // the s minimum needs ω = 0 when v < 0... here v > 0: s.lo uses the smallest |ω|, 0.
  const VehicleBraking b = make_vehicle(0.0, 1.0, 1.0, 1.0, 0.0, 3.0);
  const VehicleBrakingIntervals st = vehicle_braking_intervals(1.0, 0.0, b);
  EXPECT_NEAR(st.s.lo, 0.5, 1e-14);  // ω = 0: t_b = 1
  EXPECT_NEAR(st.s.hi, 1.5, 1e-14);  // |ω| = 3: t_b = 3
  EXPECT_NEAR(st.alpha.lo, -4.5, 1e-13);
  EXPECT_NEAR(st.alpha.hi, 4.5, 1e-13);
}

TEST(VehicleBraking, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const VehicleBraking ok = make_vehicle(0.05, 1.0, 1.0, 2.0, 0.01, 0.01);
  auto with = [&](auto set) {
    VehicleBraking b = ok;
    set(b);
    return b;
  };
  expect_error_naming([&] { vehicle_braking_intervals(nan, 0.0, ok); }, "linear_velocity");
  expect_error_naming([&] { vehicle_braking_intervals(0.0, inf, ok); }, "angular_velocity");
  expect_error_naming([&] { vehicle_braking_intervals(0, 0, with([](auto& b) { b.latency = -1.0; })); }, "latency");
  expect_error_naming([&] { vehicle_braking_intervals(0, 0, with([](auto& b) { b.linear_deceleration = 0.0; })); },
                      "linear_deceleration");
  expect_error_naming([&] { vehicle_braking_intervals(0, 0, with([&](auto& b) { b.angular_deceleration = nan; })); },
                      "angular_deceleration");
  expect_error_naming([&] { vehicle_braking_intervals(0, 0, with([](auto& b) { b.safety_factor = 0.9; })); },
                      "safety_factor");
  expect_error_naming(
      [&] { vehicle_braking_intervals(0, 0, with([](auto& b) { b.linear_velocity_uncertainty = -0.1; })); },
      "linear_velocity_uncertainty");
  expect_error_naming(
      [&] { vehicle_braking_intervals(0, 0, with([&](auto& b) { b.angular_velocity_uncertainty = inf; })); },
      "angular_velocity_uncertainty");
}

}  // namespace
}  // namespace kinsweep
