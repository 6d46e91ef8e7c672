// Revolute operations: known values, and seeded Monte-Carlo conservativeness against
// exact point-to-hull distances (tests/support/containment.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numbers>
#include <vector>

#include "kinsweep/core/error.hpp"
#include "kinsweep/joints/revolute.hpp"
#include "support/containment.hpp"

namespace kinsweep {
namespace {

using testing::ContainmentStats;
using testing::axis_angle;
using testing::log_uniform;
using testing::random_direction;
using testing::random_direction_orthogonal;
using testing::ssch_excess;
using testing::uniform_real;
constexpr double kPi = std::numbers::pi;

JointMotion revolute_motion(double lo, double hi) {
  JointMotion m;
  m.q = {lo, hi};
  return m;
}

using Result = testing::SweepResult;
Result run(const JointOperation& op, const JointMotion& m, const Vec3& p) { return testing::apply_checked(op, m, p); }

// ---- known values ----------------------------------------------------------------

TEST(Circ2, UnitArcTouchesMidpointAndEnds) {
  const Circ2 op(Vec3::UnitZ());
  for (const double phi : {1e-3, 0.3, 1.0, 1.5, kPi / 2}) {
    const Result r = run(op, revolute_motion(-phi, phi), Vec3::UnitX());
    ASSERT_EQ(r.points.size(), 2u);
    const double h = std::cos(phi / 2);
    EXPECT_NEAR(r.radius, std::pow(std::sin(phi / 2), 2), 1e-15);
    EXPECT_NEAR((r.points[0] - Vec3(h * h, -std::sin(phi), 0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR((r.points[1] - Vec3(h * h, std::sin(phi), 0)).norm(), 0.0, 1e-15);
    // The arc midpoint and both ends lie on the boundary.
    EXPECT_NEAR(ssch_excess(r.view(), Vec3::UnitX()), 0.0, 1e-14);
    EXPECT_NEAR(ssch_excess(r.view(), Vec3(std::cos(phi), std::sin(phi), 0)), 0.0, 1e-14);
    EXPECT_NEAR(ssch_excess(r.view(), Vec3(std::cos(phi), -std::sin(phi), 0)), 0.0, 1e-14);
  }
}

TEST(Circ1, UnitArcIsSmallestBall) {
  const Circ1 op(Vec3::UnitZ());
  for (const double phi : {1e-3, 0.5, 1.2, kPi / 2}) {
    const Result r = run(op, revolute_motion(0.3 - phi, 0.3 + phi), Vec3::UnitX());
    ASSERT_EQ(r.points.size(), 1u);
    EXPECT_NEAR(r.radius, std::sin(phi), 1e-15);
    EXPECT_NEAR((r.points[0] - std::cos(phi) * Vec3(std::cos(0.3), std::sin(0.3), 0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR(ssch_excess(r.view(), Vec3(std::cos(0.3 + phi), std::sin(0.3 + phi), 0)), 0.0, 1e-14);
  }
}

TEST(CircN, TwoPointsIsCirc2AndRadiusShrinks) {
  const Vec3 axis = Vec3(1, 2, 3).normalized();
  const Vec3 p(0.4, -1.1, 0.7);
  const JointMotion m = revolute_motion(-0.2, 1.7);
  const Result c2 = run(Circ2(axis), m, p);
  const Result n2 = run(CircN(axis, 2), m, p);
  ASSERT_EQ(n2.points.size(), 2u);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR((c2.points[i] - n2.points[i]).norm(), 0.0, 1e-14);
  EXPECT_NEAR(c2.radius, n2.radius, 1e-15);
  const double rho = (p - axis.dot(p) * axis).norm();
  for (const int n : {3, 4, 8}) {
    const Result rn = run(CircN(axis, n), m, p);
    EXPECT_EQ(rn.points.size(), size_t(n));
    EXPECT_NEAR(rn.radius, rho * std::pow(std::sin(0.95 / (2 * (n - 1))), 2), 1e-14);
    EXPECT_LT(rn.radius, c2.radius);
  }
}

TEST(Revolute, AxialComponentIsKept) {
  // p far along the axis: points stay in the arc's plane, radius scales with ρ only.
  const Vec3 p(1.0, 0.0, 5.0);
  for (const auto& op : std::vector<JointOperationPtr>{std::make_shared<Circ1>(Vec3::UnitZ()),
                                                       std::make_shared<Circ2>(Vec3::UnitZ()),
                                                       std::make_shared<CircN>(Vec3::UnitZ(), 5)}) {
    const Result r = run(*op, revolute_motion(0.0, 1.0), p);
    for (const Vec3& q : r.points) EXPECT_NEAR(q.z(), 5.0, 1e-15) << op->name();
    EXPECT_LE(r.radius, std::sin(0.5) + 1e-15) << op->name();
  }
}

TEST(Revolute, TrivialCasesGiveOnePoint) {
  const Vec3 axis = Vec3(0, 1, 1).normalized();
  for (const auto& op : std::vector<JointOperationPtr>{std::make_shared<Circ1>(axis),
                                                       std::make_shared<Circ2>(axis),
                                                       std::make_shared<CircN>(axis, 6)}) {
    const Vec3 p(0.3, -0.2, 0.9);
    const Result zero = run(*op, revolute_motion(0.7, 0.7), p);
    ASSERT_EQ(zero.points.size(), 1u) << op->name();
    EXPECT_EQ(zero.radius, 0.0);
    EXPECT_NEAR((zero.points[0] - axis_angle(axis, 0.7) * p).norm(), 0.0, 1e-15);
    // On the axis up to rounding: one point on the axis, radius ~ the rounding.
    const Result on_axis = run(*op, revolute_motion(-1.0, 2.0), 2.5 * axis);
    ASSERT_EQ(on_axis.points.size(), 1u) << op->name();
    EXPECT_LE(on_axis.radius, 1e-15);
    EXPECT_NEAR((on_axis.points[0] - 2.5 * axis).norm(), 0.0, 1e-15);
  }
}

TEST(Revolute, SubarcsAndFallback) {
  EXPECT_EQ(revolute_subarcs(0.0), 1);
  EXPECT_EQ(revolute_subarcs(kPi), 1);
  EXPECT_EQ(revolute_subarcs(std::nextafter(kPi, 4.0)), 2);
  EXPECT_EQ(revolute_subarcs(2 * kPi), 2);
  EXPECT_EQ(revolute_subarcs(100.0), 2);
  const Vec3 p(2.0, 0.0, 1.0);
  // Capacity 1, width > π: the ball of radius ρ about the axis point.
  const Result fb = run(Circ2(Vec3::UnitZ(), 1), revolute_motion(0.0, 4.0), p);
  ASSERT_EQ(fb.points.size(), 1u);
  EXPECT_EQ(fb.points[0], Vec3(0, 0, 1));
  EXPECT_EQ(fb.radius, 2.0);
  // Capacity 2: two sub-arcs, never rejected, even for many turns.
  const Result two = run(Circ2(Vec3::UnitZ(), 2), revolute_motion(0.0, 40.0), p);
  EXPECT_EQ(two.points.size(), 4u);
  EXPECT_NEAR(two.radius, 1.0, 1e-15);  // half circles: ρ·sin²(π/4)
  EXPECT_EQ(CircN(Vec3::UnitZ(), 5, 2).max_points(), 10);
  EXPECT_EQ(Circ1(Vec3::UnitZ(), 2).max_points(), 2);
}

TEST(Revolute, RejectsInvalidParameters) {
  EXPECT_THROW((void)Circ1(Vec3::Zero()), Error);  // (void): not a declaration for clang
  EXPECT_THROW(Circ2(Vec3(0, 0, 2)), Error);
  EXPECT_THROW(Circ2(Vec3(0, 0, std::nan(""))), Error);
  EXPECT_THROW(CircN(Vec3::UnitZ(), 1), Error);
  EXPECT_THROW(Circ2(Vec3::UnitZ(), 0), Error);
  EXPECT_NO_THROW(Circ2(Vec3(0, 0, 1 + 1e-9)));
}

// ---- Monte Carlo -----------------------------------------------------------------

enum class Case {
  Generic,
  SmallWidth,
  ZeroWidth,
  NearPi,
  WiderThanPi,
  FullTurn,
  CapacityFallback,
  OnAxis,
  NearAxis,
  LargeAxial,
  CoordinateAxis,
  Count
};
const char* case_name(Case c) {
  static const char* names[] = {"generic",      "small width",       "zero width", "near pi",
                                "wider than pi", "full turn and more", "capacity fallback",
                                "on axis",      "near axis",         "large axial",
                                "coordinate axis"};
  return names[int(c)];
}
// Cases whose SSCH is non-trivial, so a boundary hit says the bound is tight there.
bool expects_hits(Case c) { return c != Case::OnAxis && c != Case::NearAxis && c != Case::LargeAxial; }

using MakeOp = std::function<JointOperationPtr(const Vec3& axis, int max_subarcs)>;

// Returns the total statistics; with expect_conservative = false only reports.
// `random_rate`: the least share of the random angles (not at an interval end or sub-arc
// point by construction) that must lie within the band of the volume's boundary.
ContainmentStats monte_carlo(const std::string& label, const MakeOp& make, std::uint64_t seed,
                             bool expect_conservative = true, int draws = 2200, double random_rate = 0.0) {
  std::mt19937_64 rng(seed);
  const int kDraws = draws;
  constexpr int kPerDraw = 50;
  std::map<Case, ContainmentStats> stats;
  ContainmentStats random;
  for (int d = 0; d < kDraws; ++d) {
    const Case c = Case(d % int(Case::Count));
    Vec3 axis = random_direction(rng);
    if (c == Case::CoordinateAxis) axis = (d % 2 ? -1.0 : 1.0) * Vec3::Unit((d / 2) % 3);
    Vec3 p = log_uniform(rng, -2, 1) * random_direction(rng);
    const double lo = uniform_real(rng, -20, 20);
    double width = uniform_real(rng, 0, kPi);
    int cap = 2;
    switch (c) {
      case Case::SmallWidth: width = log_uniform(rng, -9, -2); break;
      case Case::ZeroWidth: width = 0.0; break;
      case Case::NearPi: width = kPi * (1 + (d % 3 - 1) * log_uniform(rng, -13, -4)); break;
      case Case::WiderThanPi: width = uniform_real(rng, kPi, 2 * kPi); break;
      case Case::FullTurn: width = (d % 3 == 0) ? 2 * kPi : uniform_real(rng, 2 * kPi - 1e-9, 30); break;
      case Case::CapacityFallback: width = uniform_real(rng, kPi + 1e-12, 30), cap = 1; break;
      case Case::OnAxis: p = uniform_real(rng, -3, 3) * axis; break;
      case Case::NearAxis:
        p = uniform_real(rng, -3, 3) * axis + log_uniform(rng, -12, -5) * random_direction_orthogonal(rng, axis);
        break;
      case Case::LargeAxial:
        p = uniform_real(rng, 5, 50) * axis + log_uniform(rng, -3, 0) * random_direction_orthogonal(rng, axis);
        break;
      default: break;
    }
    const double hi = lo + width;
    const JointOperationPtr op = make(axis, cap);
    const Result r = run(*op, revolute_motion(lo, hi), p);
    const double scale = p.norm();
    ContainmentStats& st = stats[c];
    const int k = revolute_subarcs(width);
    for (int i = 0; i < kPerDraw; ++i) {
      double a;
      if (i == 0) a = lo;
      else if (i == 1) a = hi;
      else if (i == 2) a = 0.5 * (lo + hi);
      else if (i < 3 + 2 * k) a = lo + std::min(width, 2 * kPi) * (i - 3) / (2.0 * k);  // sub-arc mids/ends
      else a = uniform_real(rng, lo, hi);
      st.check(r.view(), axis_angle(axis, a) * p, scale);
      // Random angles of a non-zero interval, off the axis: on the boundary only where the bound is tight.
      if (i >= 3 + 2 * k && width > 0 && expects_hits(c)) random.check(r.view(), axis_angle(axis, a) * p, scale);
    }
  }
  std::printf("  %s\n", random.summary(label + ", random angles").c_str());
  if (expect_conservative) EXPECT_GE(random.hit_rate(), random_rate) << label;
  ContainmentStats total;
  for (const auto& [c, st] : stats) {
    std::printf("  %s\n", st.summary(label + " / " + case_name(c)).c_str());
    if (expect_conservative) {
      EXPECT_EQ(st.violations, 0) << label << " / " << case_name(c);
      if (expects_hits(c)) {
        EXPECT_GT(st.hits, 0) << label << " / " << case_name(c);
      }
    }
    total.merge(st);
  }
  std::printf("%s\n", total.summary(label).c_str());
  if (expect_conservative) {
    EXPECT_GE(total.samples, 100000);
    EXPECT_EQ(total.violations, 0);
  }
  return total;
}

// Random angles within the band of the boundary, measured: Circ1 52.0 %, Circ2 35.5 %,
// CircN:3 39.9 %, CircN:4 44.3 %, CircN:8 58.8 %; asserted at about half.
TEST(RevoluteMonteCarlo, Circ1) {
  monte_carlo("circ1", [](const Vec3& a, int c) { return std::make_shared<Circ1>(a, c); }, 101, true, 2200, 0.25);
}
TEST(RevoluteMonteCarlo, Circ2) {
  monte_carlo("circ2", [](const Vec3& a, int c) { return std::make_shared<Circ2>(a, c); }, 102, true, 2200, 0.17);
}
TEST(RevoluteMonteCarlo, CircN3) {
  monte_carlo("circn:3", [](const Vec3& a, int c) { return std::make_shared<CircN>(a, 3, c); }, 103, true, 2200, 0.2);
}
TEST(RevoluteMonteCarlo, CircN4) {
  monte_carlo("circn:4", [](const Vec3& a, int c) { return std::make_shared<CircN>(a, 4, c); }, 104, true, 2200, 0.2);
}
TEST(RevoluteMonteCarlo, CircN8) {
  monte_carlo("circn:8", [](const Vec3& a, int c) { return std::make_shared<CircN>(a, 8, c); }, 108, true, 2200, 0.3);
}

// The harness fails bounds 1% too small: every operation touches its motion set.
TEST(RevoluteMonteCarlo, DetectsShrunkRadius) {
  for (const int n : {0, 1, 3, 4, 8}) {
    const MakeOp make = [n](const Vec3& a, int c) -> JointOperationPtr {
      JointOperationPtr op;
      if (n == 0) op = std::make_shared<Circ1>(a, c);
      else if (n == 1) op = std::make_shared<Circ2>(a, c);
      else op = std::make_shared<CircN>(a, n, c);
      return std::make_shared<testing::ScaledRadiusOperation>(op, 0.99);
    };
    const std::string name = make(Vec3::UnitZ(), 1)->name();
    const ContainmentStats st = monte_carlo(name.substr(0, name.find('*')) + " radius x 0.99, expected to fail",
                                            make, 109 + n, false, 220);
    EXPECT_GT(st.violations, 0) << n;
  }
}

}  // namespace
}  // namespace kinsweep
