// A vehicle whose drive changes (v, ω) during the latency (VehicleBraking's latency
// accelerations): simulated true motions (velocities anywhere in the measured ones'
// uncertainty, then any acceleration profile within the bounds until the brake acts,
// then circular braking from wherever that left them, at the assumed or a stronger
// brake) stay inside every vehicle operation's volume of the monitor's motion, by the
// exact point-to-hull distance, and so do the lifted (inverse) motions of points of
// the parent frame. Without the deviation terms, or without the widened
// box, the same motions are caught outside: the samples reach the volume's boundary.
// A base that also slides off its arcs (VehicleBraking::slip_speed) is covered the same way.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "kinsweep/joints/braking.hpp"
#include "kinsweep/joints/vehicle.hpp"
#include "support/containment.hpp"
#include "support/operations.hpp"
#include "kinsweep/core/error.hpp"
#include "support/scale.hpp"

namespace kinsweep {
namespace {

using testing::ContainmentStats;
using testing::uniform_real;

struct Pose {
  double x = 0, y = 0, theta = 0;
};

// Drives the pose by an exact arc: speed v and yaw rate w for dt, travelling in direction
// phi of the vehicle frame.
void drive(Pose& g, double v, double w, double dt, double phi) {
  const double s = v * dt, a = w * dt, half = 0.5 * a;
  const double chord = std::abs(half) < 1e-8 ? s * (1 - half * half / 6) : s * std::sin(half) / half;
  g.x += chord * std::cos(g.theta + phi + half);
  g.y += chord * std::sin(g.theta + phi + half);
  g.theta += a;
}

Vec3 place(const Pose& g, const Vec3& p) {
  const double c = std::cos(g.theta), s = std::sin(g.theta);
  return {c * p.x() - s * p.y() + g.x, s * p.x() + c * p.y() + g.y, p.z()};
}

struct Case {
  double v, w;
  VehicleBraking b;
};

Case draw_case(std::mt19937_64& rng, int i) {
  Case c;
  c.v = uniform_real(rng, -1.5, 1.5);
  c.w = uniform_real(rng, -1.5, 1.5);
  if (i % 5 == 1) c.w = 0.0;  // straight
  if (i % 5 == 2) c.v = 0.0;  // on the spot
  c.b.latency = i % 7 == 3 ? 0.0 : uniform_real(rng, 0.02, 0.3);
  c.b.linear_deceleration = uniform_real(rng, 0.5, 3.0);
  c.b.angular_deceleration = uniform_real(rng, 0.5, 3.0);
  c.b.safety_factor = i % 2 ? 2.0 : 1.0;
  c.b.linear_velocity_uncertainty = i % 3 == 0 ? 0.0 : uniform_real(rng, 0.0, 0.1);
  c.b.angular_velocity_uncertainty = i % 3 == 0 ? 0.0 : uniform_real(rng, 0.0, 0.1);
  c.b.latency_linear_acceleration = i % 4 == 2 ? 0.0 : uniform_real(rng, 0.5, 4.0);
  c.b.latency_angular_acceleration = i % 4 == 3 ? 0.0 : uniform_real(rng, 0.5, 4.0);
  return c;
}

// Where the vehicle takes p, and (lifted) where a point y of the parent frame lies in the
// vehicle's frame.
Vec3 place_inverse(const Pose& g, const Vec3& y) {
  const double c = std::cos(g.theta), s = std::sin(g.theta), dx = y.x() - g.x, dy = y.y() - g.y;
  return {c * dx + s * dy, -s * dx + c * dy, y.z()};
}
Vec3 sample(const Pose& g, const Vec3& p, bool lifted) { return lifted ? place_inverse(g, p) : place(g, p); }

// One true motion of the point p (lifted: of the parent frame's point p, seen from the
// vehicle): positions at random times, the end of the latency and standstill among them.
// With slip, the base slides without turning: at a constant rate of up to slip_speed
// (most draws at it) in a random direction of the parent frame, from the measurement
// until (v, ω) reach 0, which is the farthest a slide within the bound gets by then.
std::vector<Vec3> true_motion(std::mt19937_64& rng, const Case& c, double phi, const Vec3& p, int k, bool lifted) {
  const VehicleBraking& b = c.b;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double slide_x = 0.0, slide_y = 0.0;  // the slide's velocity [m/s]
  if (b.slip_speed > 0.0) {
    const double rate = b.slip_speed * (k % 3 == 2 ? std::abs(unit(rng)) : 1.0), psi = M_PI * unit(rng);
    slide_x = rate * std::cos(psi), slide_y = rate * std::sin(psi);
  }
  auto slid = [&](Pose g, double t) {
    g.x += slide_x * t, g.y += slide_y * t;
    return g;
  };
  // The measurement's error: at the bounds for most draws, inside for the rest.
  auto err = [&](double bound) { return bound * (k % 3 == 2 ? unit(rng) : (unit(rng) < 0 ? -1.0 : 1.0)); };
  double v = c.v + err(b.linear_velocity_uncertainty), w = c.w + err(b.angular_velocity_uncertainty);
  std::vector<Vec3> out;
  Pose g;
  // Latency: piecewise-constant accelerations, at the bounds (bang-bang) or inside them.
  const int pieces = 1 + static_cast<int>(rng() % 4), steps = 200;
  const double dt = b.latency / (pieces * steps);
  for (int piece = 0; piece < pieces; ++piece) {
    const double av = b.latency_linear_acceleration * (k % 2 ? unit(rng) : (unit(rng) < 0 ? -1.0 : 1.0));
    const double aw = b.latency_angular_acceleration * (k % 2 ? unit(rng) : (unit(rng) < 0 ? -1.0 : 1.0));
    for (int i = 0; i < steps; ++i) {
      // Exact in v, the midpoint rule in the curvature: off by O(dt³), far below the
      // deviations the test is about.
      drive(g, v + 0.5 * av * dt, w + 0.5 * aw * dt, dt, phi);
      v += av * dt, w += aw * dt;
      if (rng() % 64 == 0) out.push_back(sample(slid(g, (piece * steps + i + 1) * dt), p, lifted));
    }
  }
  out.push_back(sample(slid(g, b.latency), p, lifted));
  // Circular braking from (v, w): the arc (v, w)·t_b/2, at the assumed brake or a
  // stronger one (a shorter part of it), sampled along it and at its end.
  const double a_lin = b.linear_deceleration / b.safety_factor, a_ang = b.angular_deceleration / b.safety_factor;
  const double t_b = std::max(std::abs(v) / a_lin, std::abs(w) / a_ang) * (k % 5 == 4 ? uniform_real(rng, 0.3, 1) : 1.0);
  const Pose start = g;
  for (const double f : {uniform_real(rng, 0, 1), uniform_real(rng, 0, 1), 1.0}) {
    Pose h = start;
    drive(h, v, w, f * 0.5 * t_b, phi);
    // The arc's share f of τ = t_b/2 is reached t_b·(1 − √(1 − f)) after the brake acts.
    out.push_back(sample(slid(h, b.latency + t_b * (1.0 - std::sqrt(1.0 - f))), p, lifted));
  }
  return out;
}

Vec3 draw_point(std::mt19937_64& rng, int i) {
  switch (i % 4) {
    case 0: return Vec3(0, 0, uniform_real(rng, -1, 1));  // on the vehicle's z axis
    case 1: return Vec3(uniform_real(rng, -1e-9, 1e-9), uniform_real(rng, -1e-9, 1e-9), 0.3);  // near it
    case 2: return Vec3(uniform_real(rng, -3, 3), uniform_real(rng, -3, 3), uniform_real(rng, -1, 1));
    default: return Vec3(uniform_real(rng, -0.5, 0.5), uniform_real(rng, -0.5, 0.5), 0.0);
  }
}

enum class Drop { Nothing, Deviation, Widening, Slip };

// slip_max > 0: every case's base slides at up to a slip_speed drawn in [0, slip_max]
// (a third of them with no latency acceleration, where the slide is all the deviation).
ContainmentStats latency_monte_carlo(const testing::LabelledOperation& oc, std::uint64_t seed, Drop drop, int cases,
                                     bool lifted = false, double slip_max = 0.0, double* slack_share = nullptr) {
  const JointOperationPtr& op = oc.op;
  std::mt19937_64 rng(seed), slip_rng(seed + 77);
  ContainmentStats total;
  double slack_used = 0.0;
  for (int i = 0; i < cases; ++i) {
    Case c = draw_case(rng, i);
    if (slip_max > 0.0) {
      c.b.slip_speed = uniform_real(slip_rng, 0.0, slip_max);
      if (i % 3 == 0) c.b.latency_linear_acceleration = c.b.latency_angular_acceleration = 0.0;
    }
    VehicleBraking declared = c.b;
    if (drop == Drop::Slip) declared.slip_speed = 0.0;
    VehicleBrakingIntervals vb = vehicle_braking_intervals(c.v, c.w, declared);
    if (drop == Drop::Deviation) vb.deviation = {};
    if (drop == Drop::Widening) {
      VehicleBraking held = c.b;
      held.latency_linear_acceleration = held.latency_angular_acceleration = 0.0;
      const VehicleBrakingIntervals narrow = vehicle_braking_intervals(c.v, c.w, held);
      vb.s = narrow.s, vb.alpha = narrow.alpha;
    }
    JointMotion m;
    m.s = vb.s;
    m.alpha = vb.alpha;
    m.deviation = vb.deviation;
    const double phi = op->sweeps_travel_direction() ? uniform_real(rng, -M_PI, M_PI) : 0.0;
    m.phi = {phi, phi};
    if (lifted && !op->invert(m)) return total;  // Vehicle_x lifts nothing (vehicle.hpp)
    for (int j = 0; j < 8; ++j) {
      const Vec3 p = draw_point(rng, j);
      const testing::SweepResult vol = testing::apply_checked(*op, m, p);
      const double scale = std::max({p.norm(), std::abs(m.s.lo), std::abs(m.s.hi), 1e-3});
      const double slack = m.deviation.at(p);
      for (int k = 0; k < 10; ++k)
        for (const Vec3& x : true_motion(rng, c, phi, p, k, lifted)) {
          ContainmentStats one;
          one.check(vol.view(), x, scale);
          total.merge(one);
          // How much of the slack the sample needs: margin below it = beyond the arcs.
          if (slack > 0.0 && drop == Drop::Nothing)
            slack_used = std::max(slack_used, 1.0 - (-testing::ssch_excess(vol.view(), x)) / slack);
        }
    }
  }
  std::printf("%s\n", total.summary(std::string(oc.label) + (lifted ? " lifted" : "") + (slip_max > 0 ? " slipping" : "")).c_str());
  if (drop == Drop::Nothing) std::printf("  largest share of the latency slack a sample needs: %.3f\n", slack_used);
  if (slack_share) *slack_share = slack_used;
  return total;
}

TEST(VehicleLatencyAcceleration, TrueMotionsLieInsideEveryOperationsVolume) {
  const int cases = testing::scaled(400, 60);
  for (std::size_t i = 0; i < testing::vehicle_operations().size(); ++i) {
    SCOPED_TRACE(testing::vehicle_operations()[i].label);
    const ContainmentStats st = latency_monte_carlo(testing::vehicle_operations()[i], 900 + i, Drop::Nothing, cases);
    EXPECT_EQ(st.violations, 0);
    EXPECT_GE(st.samples, 100000 * cases / 400);
    // Cases without latency acceleration or latency are on the boundary (the arcs' ends).
    EXPECT_GT(st.hit_rate(), 0.02);
    // Lifted (a body of the parent frame carried into the vehicle's, the inverse motion).
    JointMotion probe;
    if (!testing::vehicle_operations()[i].op->invert(probe)) continue;
    const ContainmentStats lifted = latency_monte_carlo(testing::vehicle_operations()[i], 950 + i, Drop::Nothing, cases / 2, true);
    EXPECT_EQ(lifted.violations, 0);
    EXPECT_GT(lifted.hit_rate(), 0.02);
  }
}

TEST(VehicleLatencyAcceleration, DroppingTheDeviationOrTheWideningIsCaught) {
  const int cases = testing::scaled(200, 60);
  for (std::size_t i = 0; i < testing::vehicle_operations().size(); ++i) {
    SCOPED_TRACE(testing::vehicle_operations()[i].label);
    // Vehicle_x's A ⊕ D is loose enough to hold these motions without the deviation
    // term (not a proof that it always does: the term stays); the arc operations are not.
    const std::int64_t without_deviation =
        latency_monte_carlo(testing::vehicle_operations()[i], 900 + i, Drop::Deviation, cases).violations;
    if (std::string(testing::vehicle_operations()[i].label).find("vehicle_x") == std::string::npos) EXPECT_GT(without_deviation, 0);
    EXPECT_GT(latency_monte_carlo(testing::vehicle_operations()[i], 900 + i, Drop::Widening, cases).violations, 0);
  }
}

TEST(VehicleSlip, SlidingBaseStaysInsideEveryOperationsVolume) {
  const int cases = testing::scaled(400, 60);
  for (std::size_t i = 0; i < testing::vehicle_operations().size(); ++i) {
    SCOPED_TRACE(testing::vehicle_operations()[i].label);
    // A slide in a random direction reaches the boundary only where it points outwards, so
    // few samples are near it; but some need all of the deviation's slack.
    double share = 0.0;
    const ContainmentStats st =
        latency_monte_carlo(testing::vehicle_operations()[i], 1900 + i, Drop::Nothing, cases, false, 0.3, &share);
    EXPECT_EQ(st.violations, 0);
    EXPECT_GE(st.samples, 100000 * cases / 400);
    EXPECT_GT(st.hit_rate(), 0.005);
    EXPECT_GT(share, 0.99);
    JointMotion probe;
    if (!testing::vehicle_operations()[i].op->invert(probe)) continue;
    const ContainmentStats lifted =
        latency_monte_carlo(testing::vehicle_operations()[i], 1950 + i, Drop::Nothing, cases / 2, true, 0.3, &share);
    EXPECT_EQ(lifted.violations, 0);
    EXPECT_GT(lifted.hit_rate(), 0.005);
    EXPECT_GT(share, 0.99);
  }
}

TEST(VehicleSlip, UndeclaredSlipIsCaught) {
  const int cases = testing::scaled(200, 60);
  for (std::size_t i = 0; i < testing::vehicle_operations().size(); ++i) {
    SCOPED_TRACE(testing::vehicle_operations()[i].label);
    const std::int64_t outside =
        latency_monte_carlo(testing::vehicle_operations()[i], 1900 + i, Drop::Slip, cases, false, 0.3).violations;
    EXPECT_GT(outside, 0);
  }
}

// A base braking from (1 m/s, 0.5 rad/s) after 0.1 s, (v, ω) held through the latency.
VehicleBraking held_braking() {
  return {.latency = 0.1,
          .linear_deceleration = 1.0,
          .angular_deceleration = 2.0,
          .linear_velocity_uncertainty = 0.05,
          .angular_velocity_uncertainty = 0.02};
}

TEST(VehicleSlip, SlideAddsToThePathDeviation) {
  VehicleBraking b = held_braking();
  b.latency_linear_acceleration = 2.0;
  b.latency_angular_acceleration = 3.0;
  const VehicleBrakingIntervals held = vehicle_braking_intervals(1.0, 0.5, b);
  b.slip_speed = 0.04;
  const VehicleBrakingIntervals slid = vehicle_braking_intervals(1.0, 0.5, b);
  EXPECT_EQ(slid.s.lo, held.s.lo);
  EXPECT_EQ(slid.s.hi, held.s.hi);
  EXPECT_EQ(slid.alpha.lo, held.alpha.lo);
  EXPECT_EQ(slid.alpha.hi, held.alpha.hi);
  EXPECT_EQ(slid.deviation.heading, held.deviation.heading);  // a slide does not turn the base
  // The slide: slip_speed times the stop time, without its rounding margin.
  EXPECT_NEAR(slid.deviation.path - held.deviation.path, 0.04 * vehicle_stop_time(1.0, 0.5, b), 1e-14);
  // Alone, it is the whole deviation.
  b.latency_linear_acceleration = b.latency_angular_acceleration = 0.0;
  EXPECT_NEAR(vehicle_braking_intervals(1.0, 0.5, b).deviation.path, 0.04 * vehicle_stop_time(1.0, 0.5, b), 1e-14);
  b.slip_speed = -0.01;
  try {
    vehicle_braking_intervals(1.0, 0.5, b);
    ADD_FAILURE() << "a negative slip_speed was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("slip_speed"), std::string::npos) << e.what();
  }
}

TEST(VehicleLatencyAcceleration, IntervalsWidenAndDeviationsFollowTheBound) {
  VehicleBraking b = held_braking();
  const VehicleBrakingIntervals held = vehicle_braking_intervals(1.0, 0.5, b);
  EXPECT_EQ(held.deviation.path, 0.0);
  EXPECT_EQ(held.deviation.heading, 0.0);
  b.latency_linear_acceleration = 2.0;
  b.latency_angular_acceleration = 3.0;
  const VehicleBrakingIntervals r = vehicle_braking_intervals(1.0, 0.5, b);
  // The same as held (v, ω) uncertain by 0.05 + 0.2 and 0.02 + 0.3.
  VehicleBraking wide = b;
  wide.latency_linear_acceleration = wide.latency_angular_acceleration = 0.0;
  wide.linear_velocity_uncertainty = 0.25;
  wide.angular_velocity_uncertainty = 0.32;
  const VehicleBrakingIntervals w = vehicle_braking_intervals(1.0, 0.5, wide);
  EXPECT_DOUBLE_EQ(r.s.lo, w.s.lo);
  EXPECT_DOUBLE_EQ(r.s.hi, w.s.hi);
  EXPECT_DOUBLE_EQ(r.alpha.lo, w.alpha.lo);
  EXPECT_DOUBLE_EQ(r.alpha.hi, w.alpha.hi);
  const double heading = 0.5 * 3.0 * 0.01, pos = 0.5 * 2.0 * 0.01 + 1.25 * 3.0 * 0.001 / 3.0;
  EXPECT_NEAR(r.deviation.heading, heading, 1e-15);
  EXPECT_NEAR(r.deviation.path, pos + heading * (std::max(std::abs(r.s.lo), std::abs(r.s.hi)) + pos), 1e-15);
  EXPECT_DOUBLE_EQ(vehicle_stop_time(1.0, 0.5, b), vehicle_stop_time(1.0, 0.5, wide));
  b.latency_angular_acceleration = -1.0;
  EXPECT_THROW(vehicle_braking_intervals(1.0, 0.5, b), Error);
}

}  // namespace
}  // namespace kinsweep
