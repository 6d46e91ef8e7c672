// Batch checking: thread-count-independent results equal to run_cycle, conservative
// segment certification against densely sampled configurations, and a scaling figure.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <numbers>
#include <random>

#include "kinsweep/core/error.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/monitor/batch.hpp"
#include "support/models.hpp"
#include "support/sampling.hpp"

namespace kinsweep {
namespace {

Model panda() { return testing::panda_primitives(); }

Model justin() { return load_model(std::string(KINSWEEP_TEST_DATA) + "/justin_like/justin_like.urdf"); }

/// Justin-like's arms hang into the base at the null configuration, so its samples are
/// drawn ±0.05 rad around a working posture (the one of bench/justin_like_state.json,
/// 3 cm from collision), and its segments are shorter (step_scale).
const std::map<std::string, double>& justin_posture() {
  static const std::map<std::string, double> q{
      {"torso_j2", 0.165},     {"torso_j3", -0.085},     {"torso_j4", 0.065},     {"neck_j2", 0.325},
      {"left_arm_j1", -0.67},  {"left_arm_j2", 0.23},    {"left_arm_j3", -0.97},  {"left_arm_j4", 0.33},
      {"left_arm_j5", 0.43},   {"right_arm_j1", -0.47},  {"right_arm_j2", -0.27}, {"right_arm_j3", -1.17},
      {"right_arm_j4", -0.17}, {"right_arm_j5", 0.63}};
  return q;
}

/// A random configuration vector: panda within its limits, justin-like around its
/// posture; planar bases near the origin.
std::vector<double> random_configuration(testing::Rng& rng, const Model& m) {
  const bool mobile = std::any_of(m.inputs().begin(), m.inputs().end(),
                                  [](const Input& i) { return i.kind == InputKind::Planar; });
  std::vector<double> q;
  for (const Input& in : m.inputs()) {
    if (in.kind == InputKind::OneDof) {
      const Interval lim = in.limits.value_or(Interval{-1, 1});
      if (!mobile) {
        q.push_back(testing::uniform(rng, lim.lo, lim.hi));
        continue;
      }
      const auto it = justin_posture().find(in.name);
      const double c = it == justin_posture().end() ? 0.0 : it->second;
      q.push_back(std::clamp(c + testing::uniform(rng, -0.05, 0.05), lim.lo, lim.hi));
    } else if (in.kind == InputKind::Planar) {
      q.insert(q.end(), {testing::uniform(rng, -0.5, 0.5), testing::uniform(rng, -0.5, 0.5),
                         testing::uniform(rng, -std::numbers::pi, std::numbers::pi)});
    } else {
      for (int k = 0; k < 6; ++k) q.push_back(testing::uniform(rng, -0.3, 0.3));
    }
  }
  return q;
}

bool is_mobile(const Model& m) {
  return std::any_of(m.inputs().begin(), m.inputs().end(), [](const Input& i) { return i.kind == InputKind::Planar; });
}

/// A nearby configuration: every coordinate moved by at most `step` (a fifth of it for
/// justin-like; clamped to limits).
std::vector<double> nearby(testing::Rng& rng, const Model& m, const std::vector<double>& q, double step) {
  if (is_mobile(m)) step *= 0.2;
  std::vector<double> r = q;
  std::size_t k = 0;
  for (const Input& in : m.inputs()) {
    const std::size_t n = in.kind == InputKind::OneDof ? 1 : in.kind == InputKind::Planar ? 3 : 6;
    for (std::size_t j = 0; j < n; ++j, ++k) {
      r[k] += testing::uniform(rng, -step, step);
      if (in.kind == InputKind::OneDof && in.limits) r[k] = std::clamp(r[k], in.limits->lo, in.limits->hi);
    }
  }
  return r;
}

/// Random interval states (as in the budget tests), plus some segment states.
std::vector<State> random_states(testing::Rng& rng, const Model& m, int count) {
  std::vector<State> states;
  for (int t = 0; t < count; ++t) {
    const std::vector<double> a = random_configuration(rng, m);
    const std::vector<double> b = nearby(rng, m, a, t % 2 ? 0.4 : 0.05);
    states.push_back(segment_state(m, a, b));
  }
  return states;
}

/// The single-threaded reference: run_cycle on a freshly constructed workspace.
std::vector<CycleResult> reference(const Model& m, std::span<const State> states, const CycleOptions& o = {}) {
  std::vector<CycleResult> out;
  for (const State& s : states) {
    Workspace ws(m);
    out.push_back(run_cycle(m, s, ws, o));
  }
  return out;
}

void expect_identical(const std::vector<CycleResult>& got, const std::vector<CycleResult>& want, int threads) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    SCOPED_TRACE("threads " + std::to_string(threads) + ", item " + std::to_string(i));
    EXPECT_EQ(got[i].verdict, want[i].verdict);
    EXPECT_EQ(got[i].error, want[i].error);
    EXPECT_EQ(got[i].error_input, want[i].error_input);
    EXPECT_EQ(got[i].closest_pair, want[i].closest_pair);
    // Bit for bit, not merely close.
    EXPECT_EQ(std::memcmp(&got[i].min_distance, &want[i].min_distance, sizeof(double)), 0)
        << got[i].min_distance << " vs " << want[i].min_distance;
    EXPECT_EQ(got[i].pairs_converged, want[i].pairs_converged);
    EXPECT_EQ(got[i].pairs_bounded, want[i].pairs_bounded);
  }
}

void check_matches_reference(const Model& m, int count, std::uint64_t seed) {
  testing::Rng rng(seed);
  std::vector<State> states = random_states(rng, m, count);
  // An invalid state in the middle: its slot, and only its slot, reports the error.
  std::size_t one_dof = 0;
  while (m.inputs()[one_dof].kind != InputKind::OneDof) ++one_dof;
  states[states.size() / 2].inputs[one_dof].interval = {1.0, -1.0};
  CycleOptions limited;
  limited.max_refinements = 3;
  const std::vector<CycleResult> want = reference(m, states);
  const std::vector<CycleResult> want_limited = reference(m, states, limited);
  EXPECT_EQ(want[states.size() / 2].error, StateError::InvertedInterval);
  int stops = 0;
  for (const CycleResult& r : want) stops += r.verdict == Verdict::Stop;
  EXPECT_GT(stops, 1);
  EXPECT_LT(stops, count);
  for (int threads : {1, 2, 4}) {
    BatchChecker checker(m, threads);
    EXPECT_EQ(checker.threads(), threads);
    expect_identical(checker.check(states), want, threads);
    // The same checker again, with warm workspaces and other options: still identical.
    expect_identical(checker.check(states, limited), want_limited, threads);
    expect_identical(checker.check(states), want, threads);
  }
}

TEST(Batch, PandaEqualsRunCycleForAnyThreadCount) { check_matches_reference(panda(), 60, 11); }

TEST(Batch, JustinLikeEqualsRunCycleForAnyThreadCount) { check_matches_reference(justin(), 30, 12); }

TEST(Batch, CheckPathCertifiesConsecutiveSegments) {
  const Model m = justin();
  testing::Rng rng(13);
  std::vector<std::vector<double>> path{random_configuration(rng, m)};
  for (int i = 0; i < 8; ++i) path.push_back(nearby(rng, m, path.back(), 0.1));
  std::vector<State> segments;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) segments.push_back(segment_state(m, path[i], path[i + 1]));
  BatchChecker checker(m, 2);
  expect_identical(checker.check_path(path), reference(m, segments), 2);
  EXPECT_TRUE(checker.check_path(std::span(path).first(1)).empty());
  EXPECT_TRUE(checker.check(std::span<const State>{}).empty());
  path[3].pop_back();
  EXPECT_THROW(checker.check_path(path), Error);
  EXPECT_THROW(configuration_state(m, path[3]), Error);
}

TEST(Batch, SegmentStateBoundsBothEnds) {
  const Model m = justin();
  testing::Rng rng(14);
  const std::vector<double> a = random_configuration(rng, m), b = nearby(rng, m, a, 0.3);
  const State s = segment_state(m, a, b);
  std::size_t k = 0;
  for (std::size_t i = 0; i < m.inputs().size(); ++i) {
    const InputState& in = s.inputs[i];
    if (m.inputs()[i].kind == InputKind::OneDof) {
      EXPECT_EQ(in.mode, InputState::Mode::Interval);
      EXPECT_EQ(in.interval.lo, std::min(a[k], b[k]));
      EXPECT_EQ(in.interval.hi, std::max(a[k], b[k]));
      ++k;
    } else {
      ASSERT_EQ(m.inputs()[i].kind, InputKind::Planar);
      EXPECT_EQ(in.mode, InputState::Mode::Pose);
      const Vec3 pa(a[k], a[k + 1], 0), pb(b[k], b[k + 1], 0);
      EXPECT_LE((pa - in.xyz).norm(), in.position_error);
      EXPECT_LE((pb - in.xyz).norm(), in.position_error);
      EXPECT_LE(std::abs(a[k + 2] - in.rpy.z()), in.angle_error);
      EXPECT_LE(std::abs(b[k + 2] - in.rpy.z()), in.angle_error);
      k += 3;
    }
  }
}

/// Every sampled configuration of a segment is at least as far from collision as the
/// segment reports, and a colliding sample forces STOP.
void check_segments_conservative(const Model& m, int segments, int samples, std::uint64_t seed) {
  testing::Rng rng(seed);
  std::vector<std::vector<double>> from, to;
  std::vector<State> states;
  for (int i = 0; i < segments; ++i) {
    from.push_back(random_configuration(rng, m));
    to.push_back(nearby(rng, m, from.back(), i % 3 == 0 ? 0.5 : 0.15));
    states.push_back(segment_state(m, from.back(), to.back()));
  }
  BatchChecker checker(m, 2);
  const std::vector<CycleResult> seg = checker.check(states);
  Workspace ws(m);
  int stop_segments = 0, colliding_samples = 0, conservative_stops = 0;
  double worst_margin = std::numeric_limits<double>::infinity();
  std::vector<double> q(from[0].size());
  for (int i = 0; i < segments; ++i) {
    ASSERT_EQ(seg[i].error, StateError::None);
    bool any_stop = false;
    for (int k = 0; k <= samples; ++k) {
      const double t = static_cast<double>(k) / samples;
      for (std::size_t j = 0; j < q.size(); ++j) q[j] = (1 - t) * from[i][j] + t * to[i][j];
      const CycleResult r = run_cycle(m, configuration_state(m, q), ws);
      ASSERT_EQ(r.error, StateError::None);
      EXPECT_GE(r.min_distance, seg[i].min_distance - 1e-12) << "segment " << i << " t " << t;
      if (seg[i].min_distance > 0) worst_margin = std::min(worst_margin, r.min_distance - seg[i].min_distance);
      if (r.verdict == Verdict::Stop) any_stop = true, ++colliding_samples;
    }
    if (any_stop) EXPECT_EQ(seg[i].verdict, Verdict::Stop) << "segment " << i;
    if (!any_stop && seg[i].verdict == Verdict::Stop) ++conservative_stops;
    stop_segments += seg[i].verdict == Verdict::Stop;
  }
  std::printf("[ segments ] %s: %d segments x %d samples: %d STOP segments (%d with no colliding sample), "
              "%d STOP samples; smallest sample-minus-segment distance on segments at positive "
              "distance %.3g m\n",
              m.name().c_str(), segments, samples + 1, stop_segments, conservative_stops, colliding_samples,
              worst_margin);
  EXPECT_GT(colliding_samples, 0);          // some segments really collide
  EXPECT_LT(stop_segments, segments);       // and some are certified free
}

// A NaN at either end of a segment stops it, naming the input (std::min/max would drop it).
TEST(Batch, NanWaypointStopsNamingTheInput) {
  const Model& m = panda();
  Workspace ws(m);
  testing::Rng rng(5);
  const std::vector<double> q = random_configuration(rng, m);
  for (const bool at_end : {false, true}) {
    std::vector<double> a = q, b = q;
    (at_end ? b : a)[2] = std::numeric_limits<double>::quiet_NaN();
    const CycleResult r = run_cycle(m, segment_state(m, a, b), ws);
    EXPECT_EQ(r.verdict, Verdict::Stop);
    EXPECT_NE(r.error, StateError::None);
    EXPECT_GE(r.error_input, 0);
  }
}

TEST(Batch, PandaSegmentsAreConservative) { check_segments_conservative(panda(), 80, 40, 21); }

TEST(Batch, JustinLikeSegmentsAreConservative) { check_segments_conservative(justin(), 40, 40, 22); }

/// Segments per second for 1 and 2 threads (median of 5). Printed only: the machine
/// may be shared, so no speedup is asserted.
void measure(const Model& m, const char* label, std::uint64_t seed) {
  testing::Rng rng(seed);
  std::vector<std::vector<double>> path{random_configuration(rng, m)};
  for (int i = 0; i < 300; ++i) path.push_back(nearby(rng, m, path.back(), 0.05));
  for (int threads : {1, 2}) {
    BatchChecker checker(m, threads);
    checker.check_path(path);  // warm up
    std::vector<double> rates;
    for (int rep = 0; rep < 5; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<CycleResult> r = checker.check_path(path);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ASSERT_EQ(r.size(), path.size() - 1);
      rates.push_back(static_cast<double>(r.size()) / s);
    }
    std::nth_element(rates.begin(), rates.begin() + 2, rates.end());
    std::printf("[ scaling  ] %-12s %zu segments, %d thread(s): %.0f segments/s (median of 5)\n", label,
                path.size() - 1, threads, rates[2]);
  }
}

TEST(Batch, ScalingMeasurement) {
  measure(panda(), "panda", 31);
  measure(justin(), "justin_like", 32);
}

}  // namespace
}  // namespace kinsweep
