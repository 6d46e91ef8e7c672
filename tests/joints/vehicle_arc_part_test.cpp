// A part λ ∈ [λ0, λ1] of a vehicle's braking arcs (vehicle_arc_part, the subdivision's
// vehicle boxes): every vehicle operation's sweep of the part from X_start, grown by
// vehicle_arc_part_slack(), contains X_veh(λs', λα')·p for every λ in the part and every
// (s', α') of the box, by the exact point-to-hull distance; the samples reach the
// boundary; and dropping the slack, its travel-direction term or the start is caught.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "kinsweep/joints/vehicle.hpp"
#include "support/circular_braking.hpp"
#include "support/containment.hpp"
#include "support/operations.hpp"

namespace kinsweep {
namespace {

using testing::circular;
using testing::ContainmentStats;
using testing::log_uniform;
using testing::uniform_real;

Interval draw_box_side(std::mt19937_64& rng, int c, double extent) {
  const double a = uniform_real(rng, -extent, extent), b = uniform_real(rng, -extent, extent);
  switch (c % 5) {
    case 0: return {a, a};  // a point: the common case of an exactly known velocity
    case 1: return {std::min(a, b), std::max(a, b)};
    case 2: {  // a small uncertainty
      const double w = log_uniform(rng, -6, -1) * extent;
      return {a, a + w};
    }
    case 3: return {0, 0};
    default: {  // → 0
      const double t = log_uniform(rng, -12, -6);
      return {-t * uniform_real(rng, 0, 1), t};
    }
  }
}

Interval draw_fraction(std::mt19937_64& rng, int c) {
  const double a = uniform_real(rng, 0, 1), b = uniform_real(rng, 0, 1);
  switch (c % 6) {
    case 0: return {std::min(a, b), std::max(a, b)};
    case 1: return {0, a};
    case 2: return {a, 1};
    case 3: return {a, a};  // a point of the arc
    case 4: {               // λ0 → 0
      const double t = log_uniform(rng, -12, -4);
      return {t, t + uniform_real(rng, 0, 0.5)};
    }
    default: {  // a short part near the end, as deep halvings give
      const double w = std::ldexp(1.0, -static_cast<int>(4 + rng() % 12));
      return {1 - w, 1};
    }
  }
}

Vec3 draw_point(std::mt19937_64& rng, int i) {
  switch (i % 4) {
    case 0: return Vec3(0, 0, uniform_real(rng, -1, 1));  // on the vehicle's z axis
    case 1: return Vec3(uniform_real(rng, -1e-9, 1e-9), uniform_real(rng, -1e-9, 1e-9), 0.3);  // near it
    case 2: return Vec3(uniform_real(rng, -10, 10), uniform_real(rng, -10, 10), uniform_real(rng, -1, 1));
    default: return Vec3(uniform_real(rng, -2, 2), uniform_real(rng, -2, 2), uniform_real(rng, -1, 1));
  }
}

double pick(std::mt19937_64& rng, const Interval& i, int k) {
  return k == 0 ? i.lo : k == 1 ? i.hi : uniform_real(rng, i.lo, i.hi);
}

enum class Drop { Nothing, Slack, Start, PhiSlack };

// The travel direction: for the omnidirectional operations a point, an interval (up to
// a half turn) or 0; for the others 0 (the cycle refuses anything else).
Interval draw_phi(std::mt19937_64& rng, int c, bool omni) {
  if (!omni) return {0, 0};
  const double a = uniform_real(rng, -M_PI, M_PI);
  switch (c % 4) {
    case 0: return {a, a};
    case 1: return {a, a + uniform_real(rng, 0, 0.5)};
    case 2: return {a, a + uniform_real(rng, 0.5, M_PI)};
    default: return {0, 0};
  }
}

// The part's volume of point p as the subdivision's chain sweep forms it (chain_sweep.cpp).
testing::SweepResult part_volume(const JointOperation& op, const JointMotion& m, const Vec3& p, Drop drop) {
  JointMotion part;
  Isometry X_start;
  EXPECT_TRUE(vehicle_arc_part(m, &part, &X_start));
  if (drop == Drop::Start) X_start = Isometry::Identity();
  std::vector<Vec3> out(static_cast<std::size_t>(op.max_points()));
  SweepTask task{std::span<const Vec3>(&p, 1), out.data(), {}};
  op.sweep_batch(part, &X_start, std::span<SweepTask>(&task, 1));
  out.resize(static_cast<std::size_t>(task.result.count));
  double radius = task.result.radius;
  const double reach = p.head<2>().norm() + std::max(std::abs(part.s.lo), std::abs(part.s.hi));
  JointMotion slack_motion = m;
  if (drop == Drop::PhiSlack) slack_motion.phi = {m.phi.lo, m.phi.lo};  // without the direction's term
  if (drop != Drop::Slack) radius += vehicle_arc_part_slack(slack_motion, reach);
  return {out, radius};
}

// `inside`: the samples with λ drawn inside a part of non-zero length, which are not on
// the boundary by construction (their hit rate guards against a vacuous test).
ContainmentStats arc_part_monte_carlo(const std::string& label, const JointOperation& op, std::uint64_t seed,
                                      Drop drop, ContainmentStats* inside = nullptr, int draws = 3000) {
  std::mt19937_64 rng(seed);
  ContainmentStats total, interior;
  for (int i = 0; i < draws; ++i) {
    JointMotion m;
    m.s = draw_box_side(rng, i, 2.0);
    m.alpha = draw_box_side(rng, i / 5 + (i % 7 == 0 ? 1 : 0), i % 11 == 0 ? 3.0 : 1.0);  // near ±π too
    m.fraction = draw_fraction(rng, i / 25);
    m.phi = draw_phi(rng, i / 3, op.sweeps_travel_direction() || drop == Drop::PhiSlack);
    const Vec3 p = draw_point(rng, i / 150);
    const testing::SweepResult v = part_volume(op, m, p, drop);
    const double scale = std::max({p.norm(), std::abs(m.s.lo), std::abs(m.s.hi), 1e-3});
    for (int k = 0; k < 40; ++k) {
      const double lambda = pick(rng, m.fraction, k % 3);
      const double s = pick(rng, m.s, (k / 3) % 3), a = pick(rng, m.alpha, (k / 9) % 3);
      const double phi = pick(rng, m.phi, (k / 27) % 3);
      ContainmentStats one;
      one.check(v.view(), circular(phi, lambda * s, lambda * a, p), scale);
      total.merge(one);
      if (k % 3 == 2 && m.fraction.hi > m.fraction.lo) interior.merge(one);
    }
  }
  std::printf("%s\n  %s\n", total.summary(label).c_str(), interior.summary("λ inside the part").c_str());
  if (inside) *inside = interior;
  return total;
}

TEST(VehicleArcPart, EveryPartOfTheArcsLiesInsideItsVolume) {
  std::uint64_t seed = 801;
  for (const testing::LabelledOperation& c : testing::vehicle_operations()) {
    ContainmentStats inside;
    const ContainmentStats st = arc_part_monte_carlo(c.label, *c.op, seed++, Drop::Nothing, &inside);
    EXPECT_EQ(st.violations, 0) << c.label;
    EXPECT_GE(st.samples, 3000 * 40);
    // Not vacuous: samples drawn inside the parts reach the boundary, as points of an arc
    // lie on their hull's (measured 63–73 %).
    EXPECT_GT(inside.hit_rate(), 0.3) << c.label;
  }
}

TEST(VehicleArcPart, DroppingTheSlackOrTheStartIsCaught) {
  const VehicleCirc op(2);
  EXPECT_GT(arc_part_monte_carlo("vehicle_circ:2 without the slack", op, 811, Drop::Slack).violations, 0);
  EXPECT_GT(arc_part_monte_carlo("vehicle_circ:2 from the start of the whole arc", op, 812, Drop::Start).violations, 0);
  // The direction's term: a start that turns with φ' moves the part by up to λ0·max|s|·w_φ.
  const VehicleCircOmni omni(2);
  EXPECT_GT(arc_part_monte_carlo("vehicle_circ_omni:2 without the direction's slack", omni, 813, Drop::PhiSlack).violations, 0);
}

TEST(VehicleArcPart, AppliesToEveryPartButTheWholeArc) {
  JointMotion m;
  m.s = {0.2, 0.3};
  m.alpha = {0.1, 0.1};
  JointMotion part;
  Isometry X;
  EXPECT_FALSE(vehicle_arc_part(m, &part, &X));  // the whole arc
  m.fraction = {0.25, 0.5};
  ASSERT_TRUE(vehicle_arc_part(m, &part, &X));
  EXPECT_DOUBLE_EQ(part.s.lo, 0.05);
  EXPECT_DOUBLE_EQ(part.s.hi, 0.075);
  EXPECT_DOUBLE_EQ(part.alpha.lo, 0.025);
  EXPECT_EQ(part.fraction.lo, 0.0);
  EXPECT_EQ(part.fraction.hi, 1.0);
  EXPECT_TRUE(X.isApprox(vehicle_transform(0.05, 0.025)));
  m.phi = {0.3, 0.3};  // an omnidirectional direction: the start travels in it
  ASSERT_TRUE(vehicle_arc_part(m, &part, &X));
  EXPECT_TRUE(X.isApprox(omni_vehicle_transform(0.3, 0.05, 0.025)));
  EXPECT_EQ(part.phi.lo, 0.3);
  // Point intervals need no slack; a direction interval adds λ0·max|s|·w_φ.
  m.s = {0.2, 0.2};
  EXPECT_EQ(vehicle_arc_part_slack(m, 5.0), 0.0);
  m.phi = {0.3, 0.5};
  EXPECT_DOUBLE_EQ(vehicle_arc_part_slack(m, 5.0), 0.25 * 0.2 * 0.2);
}

}  // namespace
}  // namespace kinsweep
