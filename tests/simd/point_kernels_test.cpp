// The SIMD point kernels: every instruction set gives the scalar path's bits, the scalar
// path agrees with a plain reference, and a whole cycle is bit-identical on every target
// (the Justin-class model for the revolute maps, the Stretch for the prismatic ones).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/simd/point_kernels.hpp"
#include "support/allocation_count.hpp"
#include "support/allocation_counter.hpp"
#include "support/random_state.hpp"
#include "support/sampling.hpp"

namespace kinsweep {
namespace {

using testing::Rng;
using testing::uniform;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }

// Restores the best target when a test ends, however it ends.
struct TargetGuard {
  ~TargetGuard() { simd::set_target(""); }
};

// A point set of every size up to 70 (full blocks and every tail of 8-lane targets), far
// from the origin or near it, with repeated points so that scores tie.
std::vector<Vec3> random_points(Rng& rng, std::size_t n) {
  const Vec3 offset = testing::uniform(rng, 0, 1) < 0.3 ? Vec3(1e3, -2e3, 5e2) : Vec3::Zero();
  std::vector<Vec3> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    p[i] = offset + testing::in_ball(rng, uniform(rng, 0.01, 2.0));
    if (i > 0 && uniform(rng, 0, 1) < 0.15) p[i] = p[static_cast<std::size_t>(uniform(rng, 0, double(i)))];
  }
  return p;
}

// What each kernel gives on one input, for comparing targets.
struct Outputs {
  std::vector<int> support;
  std::vector<std::size_t> nearest;  // three per case
  std::vector<double> nearest_d2;
  std::vector<double> extent, r2;
  std::vector<Vec3> lo, hi, arc, affine;
  std::vector<simd::ArcPoints> arc_results;
};

struct Case {
  std::vector<Vec3> p;
  Vec3 d, c;
  std::vector<Mat3> maps;
  simd::ArcMaps arc;
  std::vector<Vec3> shifts;  // affine_points: M = maps[0], t_i = shifts[i]
};

std::vector<Case> random_cases(int count) {
  Rng rng(20261221);
  std::vector<Case> cases(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    Case& c = cases[static_cast<std::size_t>(k)];
    c.p = random_points(rng, 1 + static_cast<std::size_t>(k % 70));
    c.d = testing::random_unit(rng) * uniform(rng, 0.1, 10);
    if (k % 7 == 0) c.d = Vec3::UnitX();  // axis-aligned: many exact ties
    c.c = c.p[0] + testing::in_ball(rng, 0.5);
    const Vec3 axis = testing::random_unit(rng);
    c.maps.resize(static_cast<std::size_t>(1 + k % 4));
    for (Mat3& m : c.maps) m = testing::random_rotation(rng, 3.0) * uniform(rng, 0.5, 1.5);
    // Some points on the axis: they become their centre, in the scalar way.
    if (k % 5 == 0)
      for (std::size_t i = 0; i < c.p.size(); i += 3) c.p[i] = uniform(rng, -1, 1) * axis;
    c.arc.m = c.maps.data();
    c.arc.count = static_cast<int>(c.maps.size());
    c.arc.axis = axis;
    c.arc.t = k % 2 ? Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)) : Vec3::Zero();
    c.arc.R = testing::random_rotation(rng, 3.0);
    c.arc.bound = k % 2 == 1;
    c.arc.axis_test = k % 3 != 0;
    c.arc.all_centres = k % 11 == 0;
    c.shifts.resize(static_cast<std::size_t>(1 + k % 2));
    for (Vec3& t : c.shifts) t = testing::in_ball(rng, 2.0);
  }
  return cases;
}

Outputs run(const std::vector<Case>& cases) {
  Outputs o;
  for (const Case& c : cases) {
    double e = 0.0;
    o.support.push_back(simd::support_scan(c.p.data(), c.p.size(), c.d, &e));
    o.support.push_back(simd::support_scan(c.p.data(), c.p.size(), -c.d, nullptr));
    o.extent.push_back(e);
    Vec3 lo, hi;
    simd::box(c.p.data(), c.p.size(), lo, hi);
    o.lo.push_back(lo), o.hi.push_back(hi);
    o.r2.push_back(simd::max_squared_distance(c.p.data(), c.p.size(), c.c));
    std::vector<Vec3> out(c.p.size() * c.maps.size(), Vec3::Constant(-7.0));
    o.arc_results.push_back(simd::arc_points(c.arc, c.p.data(), c.p.size(), out.data()));
    o.arc.insert(o.arc.end(), out.begin(), out.end());
    std::vector<Vec3> moved(c.p.size() * c.shifts.size(), Vec3::Constant(-7.0));
    simd::affine_points(c.maps[0], c.shifts.data(), static_cast<int>(c.shifts.size()), c.p.data(), c.p.size(),
                        moved.data());
    o.affine.insert(o.affine.end(), moved.begin(), moved.end());
    std::vector<double> x, y, z;
    for (const Vec3& q : c.p) x.push_back(q.x()), y.push_back(q.y()), z.push_back(q.z());
    std::size_t near[3];
    o.nearest_d2.push_back(simd::nearest_three(x.data(), y.data(), z.data(), c.p.size(), c.c, near));
    o.nearest.insert(o.nearest.end(), near, near + 3);
  }
  return o;
}

TEST(PointKernels, EveryTargetGivesTheScalarBits) {
  TargetGuard guard;
  const std::vector<Case> cases = random_cases(700);
  ASSERT_TRUE(simd::set_target("scalar"));
  EXPECT_EQ(simd::target(), "scalar");
  const Outputs ref = run(cases);
  const std::vector<std::string> targets = simd::targets();
  ASSERT_EQ(targets.back(), "scalar");
  std::printf("targets here:");
  for (const std::string& t : targets) std::printf(" %s", t.c_str());
  std::printf("\n");
  for (const std::string& t : targets) {
    ASSERT_TRUE(simd::set_target(t)) << t;
    EXPECT_EQ(simd::target(), t);
    const Outputs o = run(cases);
    ASSERT_EQ(o.support, ref.support) << t;
    ASSERT_EQ(o.arc.size(), ref.arc.size());
    for (std::size_t i = 0; i < ref.extent.size(); ++i) {
      EXPECT_TRUE(same_bits(o.extent[i], ref.extent[i])) << t << " case " << i;
      EXPECT_TRUE(same_bits(o.lo[i], ref.lo[i]) && same_bits(o.hi[i], ref.hi[i])) << t << " case " << i;
      EXPECT_TRUE(same_bits(o.r2[i], ref.r2[i])) << t << " case " << i;
      EXPECT_EQ(o.arc_results[i].count, ref.arc_results[i].count) << t << " case " << i;
      EXPECT_TRUE(same_bits(o.arc_results[i].mapped_rho2, ref.arc_results[i].mapped_rho2)) << t << " case " << i;
      EXPECT_TRUE(same_bits(o.arc_results[i].centre_rho2, ref.arc_results[i].centre_rho2)) << t << " case " << i;
    }
    for (std::size_t i = 0; i < ref.arc.size(); ++i) ASSERT_TRUE(same_bits(o.arc[i], ref.arc[i])) << t << " point " << i;
    ASSERT_EQ(o.nearest, ref.nearest) << t;
    for (std::size_t i = 0; i < ref.nearest_d2.size(); ++i)
      EXPECT_TRUE(same_bits(o.nearest_d2[i], ref.nearest_d2[i])) << t << " case " << i;
    ASSERT_EQ(o.affine.size(), ref.affine.size());
    for (std::size_t i = 0; i < ref.affine.size(); ++i)
      ASSERT_TRUE(same_bits(o.affine[i], ref.affine[i])) << t << " affine point " << i;
  }
  EXPECT_FALSE(simd::set_target("no-such-target"));
}

TEST(PointKernels, AgreeWithAPlainReference) {
  TargetGuard guard;
  const std::vector<Case> cases = random_cases(700);
  const Outputs o = run(cases);  // the best target
  int ties = 0, centres = 0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    // Support: the lowest index of the highest score d·(p_i − p_0).
    double best = 0.0;
    int index = 0;
    Vec3 e = Vec3::Zero();
    for (std::size_t i = 1; i < c.p.size(); ++i) {
      const double s = c.d.dot(c.p[i] - c.p[0]);
      if (s > best) best = s, index = static_cast<int>(i);
      e = e.cwiseMax((c.p[i] - c.p[0]).cwiseAbs());
    }
    const int got = o.support[2 * k];
    const double got_score = c.d.dot(c.p[static_cast<std::size_t>(got)] - c.p[0]);
    // The score of the index found is the best within the dot product's rounding.
    EXPECT_NEAR(got_score, best, 1e-14 * c.d.norm() * (e.sum() + 1.0)) << "case " << k;
    if (got_score == best) EXPECT_EQ(got, index) << "the lowest index wins a tie, case " << k;
    // Later copies of the support point score the same: the scan had to pass them over.
    for (std::size_t i = static_cast<std::size_t>(got) + 1; i < c.p.size(); ++i)
      if (got > 0 && c.p[i] == c.p[static_cast<std::size_t>(got)]) ++ties;
    EXPECT_EQ(o.extent[k], e.sum()) << "case " << k;
    // Box and radius: exact.
    Vec3 lo = c.p[0], hi = c.p[0];
    double r2 = 0.0;
    for (const Vec3& p : c.p) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p), r2 = std::max(r2, (p - c.c).squaredNorm());
    EXPECT_EQ(o.lo[k], lo);
    EXPECT_EQ(o.hi[k], hi);
    EXPECT_NEAR(o.r2[k], r2, 1e-15 * r2);
    // The arc maps: M_i·p + t, or the mapped centre.
    const simd::ArcMaps& a = c.arc;
    std::size_t at = 0;
    for (std::size_t k2 = 0; k2 < k; ++k2) at += cases[k2].p.size() * cases[k2].maps.size();
    std::size_t w = 0;
    for (const Vec3& p : c.p) {
      const Vec3 centre = a.axis.dot(p) * a.axis;
      const double rho2 = (p - centre).squaredNorm();
      if (a.all_centres || (a.axis_test && rho2 <= 1e-24 * centre.squaredNorm())) {
        const Vec3 want = a.bound ? Vec3(a.R * centre + a.t) : centre;
        EXPECT_LE((o.arc[at + w] - want).norm(), 1e-13 * (1 + want.norm())) << "case " << k;
        ++w, ++centres;
        continue;
      }
      for (int i = 0; i < a.count; ++i, ++w) {
        const Vec3 want = a.m[i] * p + a.t;
        EXPECT_LE((o.arc[at + w] - want).norm(), 1e-13 * (1 + want.norm())) << "case " << k;
      }
    }
    EXPECT_EQ(static_cast<std::size_t>(o.arc_results[k].count), w) << "case " << k;
    // The three nearest: sorted by distance, then index (a stable sort is the scalar
    // selection's order), as many as there are points.
    std::vector<std::size_t> order(c.p.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return (c.p[a] - c.c).squaredNorm() < (c.p[b] - c.c).squaredNorm(); });
    for (std::size_t i = 0; i < std::min<std::size_t>(3, order.size()); ++i)
      EXPECT_EQ(o.nearest[3 * k + i], order[i]) << "case " << k << ", nearest " << i;
    EXPECT_EQ(o.nearest_d2[k], (c.p[order[0]] - c.c).squaredNorm()) << "case " << k;
    // The affine maps: M·p + t_i, point by point, then shift by shift.
    std::size_t moved_at = 0;
    for (std::size_t k2 = 0; k2 < k; ++k2) moved_at += cases[k2].p.size() * cases[k2].shifts.size();
    for (std::size_t j = 0; j < c.p.size(); ++j)
      for (std::size_t i = 0; i < c.shifts.size(); ++i) {
        const Vec3 want = c.maps[0] * c.p[j] + c.shifts[i];
        EXPECT_LE((o.affine[moved_at + j * c.shifts.size() + i] - want).norm(), 1e-13 * (1 + want.norm()))
            << "case " << k;
      }
  }
  // The cases reach what they are meant to: ties between repeated points, and centres.
  EXPECT_GT(ties, 50);
  EXPECT_GT(centres, 500);
  std::printf("%d later copies of the support point passed over, %d centres\n", ties, centres);
}

// The whole verdict cycle, on every target: the same distances and bounds, bit for bit,
// and no allocation.
void expect_cycle_bit_identical(const Model& m, const State* posture, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<State> states;
  for (int i = 0; i < 24; ++i) states.push_back(testing::random_state(rng, m, posture));
  int stops = 0;
  const auto distances = [&](const std::string& t) {
    EXPECT_TRUE(simd::set_target(t));
    std::vector<double> d;
    d.reserve(2 * states.size() * (1 + 2 * m.pairs().size()));
    stops = 0;
    for (const bool verdict : {false, true}) {
      Workspace ws(m);
      CycleOptions o;
      if (verdict) o.refine_below = 0.02;
      run_cycle(m, states[0], ws, o);  // warm-up: the first call chooses the target
      const long before = testing::allocations.load();
      for (const State& s : states) {
        const CycleResult r = run_cycle(m, s, ws, o);
        EXPECT_EQ(r.error, StateError::None);
        stops += r.verdict == Verdict::Stop;
        d.push_back(static_cast<double>(r.verdict));
        for (const PairResult& p : ws.pairs()) d.push_back(p.distance.distance), d.push_back(p.distance.lower_bound);
      }
      EXPECT_EQ(testing::allocations.load(), before) << t;
    }
    return d;
  };
  const std::vector<double> ref = distances("scalar");
  for (const std::string& t : simd::targets()) {
    const std::vector<double> d = distances(t);
    ASSERT_EQ(d.size(), ref.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < d.size(); ++i) differ += !same_bits(d[i], ref[i]);
    EXPECT_EQ(differ, 0u) << t << ": " << differ << " of " << d.size() << " values differ from the scalar path";
  }
  // Stopping cycles occur: their pairs at contact are compared too. (The verdict cycles
  // keep bounds for the far pairs and exact distances for the near ones: both compared.)
  EXPECT_GT(stops, 0);
  std::printf("%zu pairs, %zu states, %d of %zu cycles stop\n", m.pairs().size(), states.size(), stops,
              2 * states.size());
}

TEST(PointKernels, CycleIsBitIdenticalOnEveryTarget) {
  TargetGuard guard;
  const Model m = load_model(std::string(KINSWEEP_SOURCE_DIR) + "/models/justin_like/justin_like.yaml");
  const State posture = load_state(std::string(KINSWEEP_TEST_DATA) + "/justin_like_fig8_state.json", m);
  expect_cycle_bit_identical(m, &posture, 7);
}

TEST(PointKernels, PrismaticCycleIsBitIdenticalOnEveryTarget) {
  TargetGuard guard;
  const Model m = load_model(std::string(KINSWEEP_TEST_DATA) + "/stretch/stretch_re2.fitted.yaml");
  int prismatic = 0;
  for (const Joint& j : m.joints()) prismatic += j.kind == JointKind::Prismatic;
  ASSERT_GT(prismatic, 0);
  expect_cycle_bit_identical(m, nullptr, 8);
}

}  // namespace
}  // namespace kinsweep
