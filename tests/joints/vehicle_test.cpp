// Vehicle operations: the NOTES.md counterexample to eq. (19), eq. (22) as printed,
// and seeded Monte Carlo against circular braking (eq. (21)) and general
// non-reversing motions, computed with a motion model independent of vehicle.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numbers>

#include "kinsweep/core/error.hpp"
#include "kinsweep/joints/prismatic.hpp"
#include "kinsweep/joints/revolute.hpp"
#include "kinsweep/joints/vehicle.hpp"
#include "support/circular_braking.hpp"
#include "support/containment.hpp"

namespace kinsweep {
namespace {

using testing::apply_checked;
using testing::circular;
using testing::rot_z;
using testing::ContainmentStats;
using testing::log_uniform;
using testing::ssch_excess;
using testing::SweepResult;
using testing::uniform_real;
constexpr double kPi = std::numbers::pi;

JointMotion vehicle_motion(Interval s, Interval alpha, Interval phi = {}) {
  JointMotion m;
  m.s = s;
  m.alpha = alpha;
  m.phi = phi;
  return m;
}

// ---- eq. (20), (23) ----------------------------------------------------------------

TEST(VehicleTransform, MatchesCircularMotion) {
  std::mt19937_64 rng(500);
  for (int i = 0; i < 1000; ++i) {
    const double s = uniform_real(rng, -3, 3);
    const double a = i % 3 == 0 ? log_uniform(rng, -12, -3) : uniform_real(rng, -6, 6);
    const double phi = uniform_real(rng, -4, 4);
    const Vec3 p = Vec3::Random() * 2;
    EXPECT_NEAR((vehicle_transform(s, a) * p - circular(0, s, a, p)).norm(), 0, 1e-12);
    EXPECT_NEAR((omni_vehicle_transform(phi, s, a) * p - circular(phi, s, a, p)).norm(), 0, 1e-12);
  }
  EXPECT_NEAR((vehicle_transform(2, 0) * Vec3::Zero() - Vec3(2, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((vehicle_transform(0, 1) * Vec3::UnitX() - rot_z(1, Vec3::UnitX())).norm(), 0, 1e-15);
}

// ---- NOTES.md §2 ---------------------------------------------------------------------

// Eq. (19) as printed: Circ2(z, [0, α]) ∘ Trans2(x, [0, s]), composed by eq. (7).
SweepResult printed_vehicle_x(double s, double alpha, const Vec3& p) {
  JointMotion ms, ma;
  ms.q = {std::min(0.0, s), std::max(0.0, s)};
  ma.q = {std::min(0.0, alpha), std::max(0.0, alpha)};
  const SweepResult t = apply_checked(Trans2(Vec3::UnitX()), ms, p);
  SweepResult out;
  for (const Vec3& q : t.points) {
    const SweepResult r = apply_checked(Circ2(Vec3::UnitZ()), ma, q);
    out.points.insert(out.points.end(), r.points.begin(), r.points.end());
    out.radius = std::max(out.radius, r.radius + t.radius);
  }
  return out;
}

TEST(VehicleX, NotesCounterexampleToPrintedEq19) {
  const Vec3 p(0, -1, 0);
  const Vec3 end = circular(0, 1, 1, p);
  EXPECT_NEAR(end.x(), 1.683, 1e-3);
  EXPECT_NEAR(end.y(), -0.081, 1e-3);
  const SweepResult printed = printed_vehicle_x(1, 1, p);
  const double printed_excess = ssch_excess(printed.view(), end);
  std::printf("printed eq. (19): end point %.3f m outside\n", printed_excess);
  EXPECT_GT(printed_excess, 0.05);
  const SweepResult fixed = apply_checked(VehicleX(), vehicle_motion({1, 1}, {1, 1}), p);
  EXPECT_LE(ssch_excess(fixed.view(), end), 1e-12);
}

// ---- eq. (22) as printed -------------------------------------------------------------

// A literal transcription of eq. (22): 4L + 5 points, no deduplication, no large-turn
// handling, radius with ‖p‖.
SweepResult printed_vehicle_circ(int L, Interval s, Interval a, const Vec3& p, double q_sign = 1.0) {
  SweepResult out;
  out.points.push_back(p);
  for (const double si : {s.lo, s.hi})
    for (const double aj : {a.lo, a.hi}) {
      out.points.push_back(vehicle_transform(si, aj) * p);
      const Vec3 d = vehicle_transform(si / L, aj / L) * p - p;
      const double t = q_sign * std::tan(aj / L / 2);
      const Vec3 u = p + 0.5 * Vec3(d.x() + t * d.y(), -t * d.x() + d.y(), d.z());
      for (int l = 0; l < L; ++l) out.points.push_back(vehicle_transform(l * si / L, l * aj / L) * u);
    }
  const double w = (a.hi - a.lo) / 2;
  out.radius = w * w / 6 * std::max(std::abs(s.lo), std::abs(s.hi)) + (1 - std::cos(w)) * p.norm();
  return out;
}

TEST(VehicleCirc, AgreesWithPrintedEq22) {
  std::mt19937_64 rng(501);
  for (int i = 0; i < 500; ++i) {
    const int L = 1 + i % 4;
    const double s0 = uniform_real(rng, -3, 3), s1 = s0 + uniform_real(rng, 0, 2);
    const double a0 = uniform_real(rng, -1.5, 1.5), a1 = a0 + uniform_real(rng, 0, 0.5);
    if (std::max(std::abs(a0), std::abs(a1)) > L * kPi / 2) continue;
    const Vec3 p(uniform_real(rng, -2, 2), uniform_real(rng, -2, 2), 0.0);  // z = 0: ρ = ‖p‖
    const SweepResult ours = apply_checked(VehicleCirc(L), vehicle_motion({s0, s1}, {a0, a1}), p);
    const SweepResult printed = printed_vehicle_circ(L, {s0, s1}, {a0, a1}, p);
    EXPECT_EQ(ours.points.size(), printed.points.size());
    EXPECT_NEAR(ours.radius, printed.radius, 1e-12);
    for (const Vec3& q : printed.points) EXPECT_LE(testing::hull_distance(ours.points, q).upper, 1e-12);
    for (const Vec3& q : ours.points) EXPECT_LE(testing::hull_distance(printed.points, q).upper, 1e-12);
  }
}

TEST(VehicleCirc, PrintedEq22FailsForLargeTurnsFixedVersionHolds) {
  // One segment turning by more than π: tan(α/2) < 0 puts the apex on the inner side.
  const Vec3 p(0.5, -1.0, 0.0);
  const Interval s{1.0, 1.0}, a{4.0, 4.0};
  const SweepResult printed = printed_vehicle_circ(1, s, a, p);
  const VehicleCirc ours(1, 3);
  const SweepResult fixed = apply_checked(ours, vehicle_motion(s, a), p);
  EXPECT_EQ(fixed.points.size(), 2u + 3u);  // p, end point, 3 segments
  double worst_printed = -1, worst_fixed = -1;
  for (int i = 0; i <= 200; ++i) {
    const Vec3 x = circular(0, i / 200.0 * s.lo, i / 200.0 * a.lo, p);
    worst_printed = std::max(worst_printed, ssch_excess(printed.view(), x));
    worst_fixed = std::max(worst_fixed, ssch_excess(fixed.view(), x));
  }
  EXPECT_GT(worst_printed, 0.1);
  EXPECT_LE(worst_fixed, 1e-12);
  // Beyond the capacity: the ball of radius ρ + max|s| about (0, 0, p_z).
  const SweepResult fb = apply_checked(VehicleCirc(1, 1), vehicle_motion(s, a), Vec3(0.5, -1.0, 0.3));
  ASSERT_EQ(fb.points.size(), 1u);
  EXPECT_EQ(fb.points[0], Vec3(0, 0, 0.3));
  EXPECT_NEAR(fb.radius, std::hypot(0.5, 1.0) + 1.0, 1e-15);
}

TEST(Vehicle, PointCountsAndParameters) {
  EXPECT_EQ(VehicleCirc(1).max_points(), 9);
  EXPECT_EQ(VehicleCirc(2).max_points(), 13);
  EXPECT_EQ(VehicleCirc(4).max_points(), 21);
  EXPECT_EQ(VehicleCirc(2).name(), "vehicle_circ:2");
  EXPECT_EQ(VehicleCircOmni(2).max_points(), 1 + 2 * 4 * 3);
  EXPECT_EQ(VehicleX().max_points(), 10);
  EXPECT_EQ(VehicleX(2).max_points(), 36);
  EXPECT_EQ(VehicleX(5).max_points(), 36);
  EXPECT_THROW(VehicleCirc(0), Error);
  EXPECT_THROW(VehicleCircOmni(2, 0), Error);
  EXPECT_THROW(VehicleX(0), Error);
  // Fewer points for degenerate intervals.
  const Vec3 p(1, 2, 0);
  EXPECT_EQ(apply_checked(VehicleCirc(2), vehicle_motion({1, 1}, {0.3, 0.3}), p).points.size(), 4u);
  EXPECT_EQ(apply_checked(VehicleCirc(2), vehicle_motion({0, 0}, {0, 0}), p).points.size(), 1u);
  EXPECT_EQ(apply_checked(VehicleX(), vehicle_motion({0, 2}, {0, 0}), p).points.size(), 2u);
  EXPECT_EQ(apply_checked(VehicleX(), vehicle_motion({0, 0}, {0, 0}), p).points.size(), 1u);
  // A fixed φ costs no more than VehicleCirc.
  EXPECT_EQ(apply_checked(VehicleCircOmni(2), vehicle_motion({0.5, 1}, {0.1, 0.3}, {0.4, 0.4}), p).points.size(),
            13u);
}

// ---- Monte Carlo ---------------------------------------------------------------------

enum class SCase { Positive, Negative, Straddling, ZeroWidth, Zero, Tiny, Count };
enum class ACase { Positive, Negative, Straddling, ZeroWidth, Zero, Tiny, Large, Count };
const char* s_name(SCase c) {
  static const char* n[] = {"s > 0", "s < 0", "s straddles 0", "s zero width", "s = 0", "s -> 0"};
  return n[int(c)];
}
const char* a_name(ACase c) {
  static const char* n[] = {"alpha > 0", "alpha < 0",  "alpha straddles 0", "alpha zero width",
                            "alpha = 0", "alpha -> 0", "large alpha"};
  return n[int(c)];
}

struct Draw {
  Interval s, alpha, phi;
  Vec3 p;
  SCase sc;
  ACase ac;
  int cap = 1;
};

Interval draw_s(std::mt19937_64& rng, SCase c) {
  const double a = uniform_real(rng, 0, 3), b = uniform_real(rng, 0, 3);
  switch (c) {
    case SCase::Positive: return {std::min(a, b), std::max(a, b)};
    case SCase::Negative: return {-std::max(a, b), -std::min(a, b)};
    case SCase::Straddling: return {-a, b};
    case SCase::ZeroWidth: return {a - 1.5, a - 1.5};
    case SCase::Zero: return {0, 0};
    default: {
      const double t = log_uniform(rng, -12, -6);
      return {-t * uniform_real(rng, 0, 1), t};
    }
  }
}

Interval draw_alpha(std::mt19937_64& rng, ACase c, int L) {
  const double a = uniform_real(rng, 0, 1.5), b = uniform_real(rng, 0, 1.5);
  switch (c) {
    case ACase::Positive: return {std::min(a, b), std::max(a, b)};
    case ACase::Negative: return {-std::max(a, b), -std::min(a, b)};
    case ACase::Straddling: return {-a, b};
    case ACase::ZeroWidth: return {a - 0.75, a - 0.75};
    case ACase::Zero: return {0, 0};
    case ACase::Tiny: {
      const double t = log_uniform(rng, -12, -6);
      return {-t, t * uniform_real(rng, 0, 1)};
    }
    default: {  // up to 2.5 times the single-segment limit L·π/2, either sign
      const double hi = uniform_real(rng, 0, 2.5 * L * kPi / 2);
      const double lo = hi - uniform_real(rng, 0, 1.0);
      return uniform_real(rng, 0, 1) < 0.5 ? Interval{lo, hi} : Interval{-hi, -lo};
    }
  }
}

Vec3 draw_p(std::mt19937_64& rng, int i) {
  switch (i % 6) {
    case 0: return Vec3(0, -1, 0);
    case 1: return Vec3(0, 0, uniform_real(rng, -1, 1));  // the reference point
    case 2: return Vec3(uniform_real(rng, -10, 10), uniform_real(rng, -10, 10), uniform_real(rng, -1, 1));
    default: return Vec3(uniform_real(rng, -2, 2), uniform_real(rng, -2, 2), uniform_real(rng, -1, 1));
  }
}

// Samples of the motion set: fills `xs` for one draw.
using Sampler = std::function<void(std::mt19937_64&, const Draw&, std::vector<Vec3>& xs)>;

double pick(std::mt19937_64& rng, const Interval& i, int k) {
  if (k == 0) return i.lo;
  if (k == 1) return i.hi;
  return uniform_real(rng, i.lo, i.hi);
}

// Eq. (21) (with X_veh+ and φ' ∈ phi): λ, s', α', φ' on their ends or inside.
void sample_circular(std::mt19937_64& rng, const Draw& d, std::vector<Vec3>& xs) {
  for (int i = 0; i < 50; ++i) {
    const double lambda = i % 5 == 0 ? 1.0 : i % 5 == 1 ? 0.0 : uniform_real(rng, 0, 1);
    const double s = pick(rng, d.s, (i / 5) % 3), a = pick(rng, d.alpha, (i / 15) % 3);
    const double phi = pick(rng, d.phi, i % 3);
    xs.push_back(circular(phi, lambda * s, lambda * a, d.p));
  }
}

// General non-reversing motions: piecewise-constant heading in H and travel direction
// heading + φ(t), φ(t) ∈ phi, with turns on the spot between the pieces; stopped at a
// random path length within [0, s_max] (or [s_min, 0]) and a random final heading.
void sample_general(std::mt19937_64& rng, const Draw& d, std::vector<Vec3>& xs) {
  const Interval H{std::min(0.0, d.alpha.lo), std::max(0.0, d.alpha.hi)};
  const double s_max = std::max(0.0, d.s.hi), s_min = std::min(0.0, d.s.lo);
  for (int i = 0; i < 50; ++i) {
    const double sign = (s_max > 0 && (s_min == 0 || i % 2 == 0)) ? 1.0 : -1.0;
    const double total = (sign > 0 ? s_max : -s_min) * (i % 4 == 0 ? 1.0 : uniform_real(rng, 0, 1));
    const int pieces = 1 + i % 5;
    Vec3 c = Vec3::Zero();
    double rest = total;
    for (int k = 0; k < pieces; ++k) {
      const double len = k + 1 == pieces ? rest : rest * uniform_real(rng, 0, 1);
      rest -= len;
      const double heading = pick(rng, H, int(rng() % 3)), phi = pick(rng, d.phi, int(rng() % 3));
      c += sign * len * Vec3(std::cos(heading + phi), std::sin(heading + phi), 0);
    }
    xs.push_back(c + rot_z(pick(rng, H, int(rng() % 3)), d.p));
  }
}

using MakeOp = std::function<JointOperationPtr(int cap)>;
using DrawPhi = std::function<Interval(std::mt19937_64&, int)>;

void vehicle_monte_carlo(const std::string& label, const MakeOp& make, int L, const Sampler& sampler,
                         const DrawPhi& draw_phi, std::uint64_t seed, int draws = 2000,
                         ContainmentStats* out_total = nullptr, bool expect_conservative = true) {
  std::mt19937_64 rng(seed);
  std::map<SCase, ContainmentStats> by_s;
  std::map<ACase, ContainmentStats> by_a;
  std::vector<Vec3> xs;
  for (int i = 0; i < draws; ++i) {
    Draw d;
    d.sc = SCase(i % int(SCase::Count));
    d.ac = ACase((i / int(SCase::Count)) % int(ACase::Count));
    d.s = draw_s(rng, d.sc);
    d.alpha = draw_alpha(rng, d.ac, L);
    d.phi = draw_phi(rng, i);
    d.p = draw_p(rng, i / 42);
    d.cap = d.ac == ACase::Large ? 1 + (i / 42) % 3 : 1;
    const JointOperationPtr op = make(d.cap);
    const SweepResult r = apply_checked(*op, vehicle_motion(d.s, d.alpha, d.phi), d.p);
    const double s_ext = std::max(std::abs(d.s.lo), std::abs(d.s.hi));
    const double scale = std::max({d.p.norm(), s_ext, 1e-3});
    xs.clear();
    sampler(rng, d, xs);
    for (const Vec3& x : xs) {
      ContainmentStats one;
      one.check(r.view(), x, scale);
      by_s[d.sc].merge(one);
      by_a[d.ac].merge(one);
    }
  }
  ContainmentStats total;
  for (const auto& [c, st] : by_s) {
    std::printf("  %s\n", st.summary(label + " / " + s_name(c)).c_str());
    if (expect_conservative) {
      EXPECT_EQ(st.violations, 0) << label << " / " << s_name(c);
    }
    total.merge(st);
  }
  for (const auto& [c, st] : by_a) {
    std::printf("  %s\n", st.summary(label + " / " + a_name(c)).c_str());
    if (expect_conservative) {
      EXPECT_EQ(st.violations, 0) << label << " / " << a_name(c);
      EXPECT_GT(st.hits, 0) << label << " / " << a_name(c);
    }
  }
  std::printf("%s\n", total.summary(label).c_str());
  EXPECT_GE(total.samples, int64_t(draws) * 50);
  if (out_total) *out_total = total;
}

Interval no_phi(std::mt19937_64&, int) { return {0, 0}; }
Interval fixed_phi(std::mt19937_64& rng, int) {
  const double f = uniform_real(rng, -kPi, kPi);
  return {f, f};
}
Interval phi_interval(std::mt19937_64& rng, int i) {
  switch (i % 4) {
    case 0: {
      const double f = uniform_real(rng, -kPi, kPi);
      return {f, f};
    }
    case 1: {  // small uncertainty
      const double f = uniform_real(rng, -kPi, kPi), w = log_uniform(rng, -4, -0.5);
      return {f - w / 2, f + w / 2};
    }
    case 2: {  // straddling 0
      return {-uniform_real(rng, 0, 1), uniform_real(rng, 0, 1)};
    }
    default: {  // wide, up to beyond a full turn
      const double f = uniform_real(rng, -kPi, kPi);
      return {f, f + uniform_real(rng, 1, 7)};
    }
  }
}

TEST(VehicleMonteCarlo, VehicleXCircular) {
  vehicle_monte_carlo("vehicle_x circular", [](int c) { return std::make_shared<VehicleX>(c); }, 1,
                      sample_circular, no_phi, 601);
}
TEST(VehicleMonteCarlo, VehicleXGeneral) {
  vehicle_monte_carlo("vehicle_x general", [](int c) { return std::make_shared<VehicleX>(c); }, 1,
                      sample_general, no_phi, 602);
}
TEST(VehicleMonteCarlo, VehicleCircL1) {
  vehicle_monte_carlo("vehicle_circ:1", [](int c) { return std::make_shared<VehicleCirc>(1, c); }, 1,
                      sample_circular, no_phi, 611);
}
TEST(VehicleMonteCarlo, VehicleCircL2) {
  vehicle_monte_carlo("vehicle_circ:2", [](int c) { return std::make_shared<VehicleCirc>(2, c); }, 2,
                      sample_circular, no_phi, 612);
}
TEST(VehicleMonteCarlo, VehicleCircL4) {
  vehicle_monte_carlo("vehicle_circ:4", [](int c) { return std::make_shared<VehicleCirc>(4, c); }, 4,
                      sample_circular, no_phi, 614);
}
TEST(VehicleMonteCarlo, VehicleXOmniCircular) {
  vehicle_monte_carlo("vehicle_x_omni circular", [](int c) { return std::make_shared<VehicleXOmni>(c); }, 1,
                      sample_circular, phi_interval, 621);
}
TEST(VehicleMonteCarlo, VehicleXOmniGeneral) {
  vehicle_monte_carlo("vehicle_x_omni general", [](int c) { return std::make_shared<VehicleXOmni>(c); }, 1,
                      sample_general, phi_interval, 622);
}
TEST(VehicleMonteCarlo, VehicleCircOmniFixedPhi) {
  vehicle_monte_carlo("vehicle_circ_omni:2 fixed phi",
                      [](int c) { return std::make_shared<VehicleCircOmni>(2, c); }, 2, sample_circular,
                      fixed_phi, 631);
}
TEST(VehicleMonteCarlo, VehicleCircOmniPhiInterval) {
  vehicle_monte_carlo("vehicle_circ_omni:1 phi interval",
                      [](int c) { return std::make_shared<VehicleCircOmni>(1, c); }, 1, sample_circular,
                      phi_interval, 632);
  vehicle_monte_carlo("vehicle_circ_omni:3 phi interval",
                      [](int c) { return std::make_shared<VehicleCircOmni>(3, c + 1); }, 3, sample_circular,
                      phi_interval, 633);
}

// The harness detects non-conservative constructions: printed eq. (19) and eq. (22)
// with a shrunk radius both show samples outside.
TEST(VehicleMonteCarlo, DetectsNonConservativeBounds) {
  ContainmentStats printed;
  vehicle_monte_carlo(
      "printed eq. (19), expected to fail",
      [](int) {
        struct Printed final : PointwiseOperation {
          JointKind motion_kind() const override { return JointKind::Vehicle; }
          std::string name() const override { return "printed_vehicle_x"; }
          int max_points() const override { return 4; }
          PointSweep apply_point(const JointMotion& m, const Vec3& p, Vec3* out) const override {
            const double s = std::abs(m.s.hi) > std::abs(m.s.lo) ? m.s.hi : m.s.lo;
            const double a = std::abs(m.alpha.hi) > std::abs(m.alpha.lo) ? m.alpha.hi : m.alpha.lo;
            const SweepResult r = printed_vehicle_x(s, a, p);
            std::copy(r.points.begin(), r.points.end(), out);
            return {int(r.points.size()), r.radius};
          }
        };
        return std::make_shared<Printed>();
      },
      1, sample_circular, no_phi, 641, 420, &printed, false);
  EXPECT_GT(printed.violations, 0);
  // Eq. (22) (Vehicle_circ) with its radius 1 % too small.
  for (const int L : {1, 2}) {
    ContainmentStats shrunk;
    vehicle_monte_carlo(
        "vehicle_circ:" + std::to_string(L) + " radius x 0.99, expected to fail",
        [L](int c) { return std::make_shared<testing::ScaledRadiusOperation>(std::make_shared<VehicleCirc>(L, c), 0.99); },
        L, sample_circular, no_phi, 642 + L, 420, &shrunk, false);
    EXPECT_GT(shrunk.violations, 0) << L;
  }
}

// Eq. (22) with the sign of Q(α) flipped (NOTES.md) puts the apexes inside the arcs.
TEST(VehicleMonteCarlo, DetectsFlippedSignOfQ) {
  struct Flipped final : PointwiseOperation {
    JointKind motion_kind() const override { return JointKind::Vehicle; }
    std::string name() const override { return "vehicle_circ:2 with -Q"; }
    int max_points() const override { return 13; }
    PointSweep apply_point(const JointMotion& m, const Vec3& p, Vec3* out) const override {
      const SweepResult r = printed_vehicle_circ(2, m.s, m.alpha, p, -1.0);
      std::copy(r.points.begin(), r.points.end(), out);
      return {int(r.points.size()), r.radius};
    }
  };
  ContainmentStats flipped;
  vehicle_monte_carlo("eq. (22) with -Q, expected to fail", [](int) { return std::make_shared<Flipped>(); }, 2,
                      sample_circular, no_phi, 642, 420, &flipped, false);
  EXPECT_GT(flipped.violations, 0);
}

}  // namespace
}  // namespace kinsweep
