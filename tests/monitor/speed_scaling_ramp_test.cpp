// Speed scaling's ramp (SpeedScalingOptions::ramp): the ramp's motions at λ contain the
// motions of every braking from μ·q̇, μ ∈ [0, λ], and reach their hull; a λ the ramp
// certifies holds for every slower speed, judged by exact distances at sampled
// configurations; the ramp costs fewer full cycles, allocates nothing and is
// deterministic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/joints/operation_registry.hpp"
#include "kinsweep/monitor/speed_scaling.hpp"
#include "support/allocation_count.hpp"
#include "support/models.hpp"
#include "support/sampling.hpp"

namespace kinsweep {
namespace {

using testing::Rng;
using testing::uniform;

constexpr double kEps = std::numeric_limits<double>::epsilon();

// One revolute joint with `braking` and `limits`, and a planar base braking by `vb`.
Model joint_and_base(const JointBraking& braking, const std::optional<Interval>& limits, const VehicleBraking& vb) {
  ModelBuilder b("world", "joint and base");
  testing::add_planar_base(b, "world", "vehicle_circ:2", vb);
  b.add_joint({"j1", JointKind::Revolute, "base", "link1", Isometry::Identity(), Vec3::UnitZ(), limits,
               make_operation(OperationSpec{"circ2"}, Vec3::UnitZ(), limits)});
  b.add_input("j1", InputKind::OneDof, {{"j1"}}, limits, braking);
  b.add_body("base", "base", testing::cube(0.2));
  Ssch arm = testing::cube(0.05);
  for (Vec3& p : arm.points) p += Vec3(1.0, 0.0, 0.0);
  b.add_body("arm", "link1", arm);
  b.set_safety_distance(0.01);
  return b.build();
}

double pick(Rng& rng, double lo, double hi) {
  switch (rng() % 5) {
    case 0: return 0.0;
    case 1: return hi;
    default: return uniform(rng, lo, hi);
  }
}

// Seeded braking models and states, λ at 0, 1, tiny and random: every μ's motions lie in
// the ramp's. Its 1-DOF interval is the hull of those at μ = 0 and μ = λ, which the test
// checks too, so that it cannot pass with a ramp wider than needed either.
TEST(RampMotions, ContainEveryBrakingFromASlowerSpeed) {
  Rng rng(20261221);
  long checked = 0, tight = 0, vehicle_checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    JointBraking jb;
    jb.latency = pick(rng, 0.0, 0.1);
    jb.deceleration = uniform(rng, 0.2, 20.0);
    jb.safety_factor = uniform(rng, 1.0, 3.0);
    jb.position_uncertainty = pick(rng, 0.0, 0.01);
    jb.velocity_uncertainty = pick(rng, 0.0, 0.5);
    jb.latency_acceleration = pick(rng, 0.0, 5.0);
    std::optional<Interval> limits;
    if (rng() % 2) limits = Interval{uniform(rng, -3.0, -0.5), uniform(rng, 0.5, 3.0)};
    VehicleBraking vb;
    vb.latency = pick(rng, 0.0, 0.2);
    vb.linear_deceleration = uniform(rng, 0.2, 5.0);
    vb.angular_deceleration = uniform(rng, 0.2, 5.0);
    vb.safety_factor = uniform(rng, 1.0, 2.0);
    vb.linear_velocity_uncertainty = pick(rng, 0.0, 0.2);
    vb.angular_velocity_uncertainty = pick(rng, 0.0, 0.2);
    vb.latency_linear_acceleration = pick(rng, 0.0, 2.0);
    vb.latency_angular_acceleration = pick(rng, 0.0, 2.0);
    const Model model = joint_and_base(jb, limits, vb);
    Workspace ramp_ws(model), plain_ws(model);
    State state = State::null(model);
    InputState& joint = state.inputs[static_cast<std::size_t>(model.find_input("j1"))];
    joint.mode = InputState::Mode::PositionVelocity;
    joint.position = uniform(rng, -3.5, 3.5);  // beyond the limits too
    joint.velocity = (rng() % 2 ? 1.0 : -1.0) * pick(rng, 0.0, 6.0);
    InputState& base = state.inputs[static_cast<std::size_t>(model.find_input("base"))];
    base.mode = InputState::Mode::Pose;
    base.from_velocity = true;
    base.linear_velocity = (rng() % 2 ? 1.0 : -1.0) * pick(rng, 0.0, 2.0);
    base.angular_velocity = (rng() % 2 ? 1.0 : -1.0) * pick(rng, 0.0, 1.5);
    const double lambda = trial % 4 == 0 ? 1.0 : trial % 4 == 1 ? 0.0 : trial % 8 == 2 ? 1e-9 : uniform(rng, 0.0, 1.0);

    InputIndex bad;
    ASSERT_EQ(compute_ramp_motions(model, state, lambda, ramp_ws, &bad), StateError::None);
    const JointIndex j1 = model.find_joint("j1"), veh = model.find_joint("base/vehicle");
    const JointMotion ramp_q = ramp_ws.motions()[j1.index()], ramp_v = ramp_ws.motions()[veh.index()];
    Interval hull{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    State scaled;
    for (int k = 0; k < 24; ++k) {
      const double mu = k == 0 ? 0.0 : k == 1 ? lambda : uniform(rng, 0.0, lambda);
      scale_state(state, mu, scaled);
      ASSERT_EQ(compute_motions(model, scaled, plain_ws, &bad), StateError::None);
      const JointMotion& q = plain_ws.motions()[j1.index()];
      const JointMotion& v = plain_ws.motions()[veh.index()];
      ASSERT_LE(ramp_q.q.lo, q.q.lo) << "trial " << trial << " mu " << mu;
      ASSERT_GE(ramp_q.q.hi, q.q.hi) << "trial " << trial << " mu " << mu;
      // Each vehicle box is its exact box widened by at most 8ε of its ends for rounding
      // (braking.cpp); where the ramp's exact end equals μ's, μ's widening may show.
      const auto slack = [](const Interval& i) { return 16.0 * kEps * std::max(std::abs(i.lo), std::abs(i.hi)); };
      ASSERT_LE(ramp_v.s.lo, v.s.lo + slack(v.s)) << "trial " << trial << " mu " << mu;
      ASSERT_GE(ramp_v.s.hi, v.s.hi - slack(v.s)) << "trial " << trial << " mu " << mu;
      ASSERT_LE(ramp_v.alpha.lo, v.alpha.lo + slack(v.alpha)) << "trial " << trial << " mu " << mu;
      ASSERT_GE(ramp_v.alpha.hi, v.alpha.hi - slack(v.alpha)) << "trial " << trial << " mu " << mu;
      ASSERT_GE(ramp_v.deviation.path, v.deviation.path * (1.0 - 16.0 * kEps)) << "trial " << trial << " mu " << mu;
      ASSERT_GE(ramp_v.deviation.heading, v.deviation.heading * (1.0 - 16.0 * kEps)) << "trial " << trial << " mu " << mu;
      if (k < 2) hull = {std::min(hull.lo, q.q.lo), std::max(hull.hi, q.q.hi)};
      ++checked;
      ++vehicle_checked;
    }
    // The braking ends are monotone in the velocity, so the ramp's interval is the hull
    // of its ends, up to the rounding the ramp widens by.
    const double tol = 1e-12 * (1.0 + std::abs(hull.lo) + std::abs(hull.hi));
    EXPECT_NEAR(ramp_q.q.lo, hull.lo, tol) << "trial " << trial;
    EXPECT_NEAR(ramp_q.q.hi, hull.hi, tol) << "trial " << trial;
    tight += std::abs(ramp_q.q.lo - hull.lo) <= tol && std::abs(ramp_q.q.hi - hull.hi) <= tol;
  }
  std::printf("ramp motions: %ld joint and %ld vehicle motions checked; %ld of 400 joint ramps equal the hull of their ends\n",
              checked, vehicle_checked, tight);
  EXPECT_EQ(tight, 400);
}

TEST(RampMotions, ScaleOutsideZeroToOneIsRefused) {
  const Model model = joint_and_base(JointBraking{}, std::nullopt, VehicleBraking{});
  Workspace ws(model);
  const State state = State::null(model);
  for (const double bad : {-0.1, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    InputIndex input(3);
    EXPECT_EQ(compute_ramp_motions(model, state, bad, ws, &input), StateError::InvalidParameter) << bad;
    EXPECT_FALSE(input.is_valid());
  }
}

// The Fig. 8 model in the Fig. 8 posture, every joint and the base moving at random.
struct Justin {
  Justin() : model(load_model(std::string(KINSWEEP_SOURCE_DIR) + "/models/justin_like/justin_like.yaml")) {
    posture = load_state(std::string(KINSWEEP_TEST_DATA) + "/justin_like_fig8_state.json", model);
  }
  State moving(Rng& rng, double speed) const {
    State s = posture;
    for (std::size_t i = 0; i < s.inputs.size(); ++i) {
      InputState& in = s.inputs[i];
      if (model.inputs()[i].kind == InputKind::OneDof && in.mode == InputState::Mode::Interval) {
        in.mode = InputState::Mode::PositionVelocity;
        in.position = 0.5 * (in.interval.lo + in.interval.hi);
        in.velocity = speed * uniform(rng, -1.0, 1.0);
      } else if (model.inputs()[i].kind == InputKind::Planar && in.mode == InputState::Mode::Pose) {
        in.from_velocity = true;
        in.linear_velocity = speed * uniform(rng, -0.3, 0.3);
        in.angular_velocity = speed * uniform(rng, -0.3, 0.3);
      }
    }
    return s;
  }
  Model model;
  State posture;
};

SpeedScalingOptions verdict_query(const Model& model) {
  SpeedScalingOptions o;
  o.cycle.refine_below = model.safety_distance();
  return o;
}

// The least exact distance over the pairs at `samples` configurations drawn from the
// motions in `ws`, each pair in its common frame.
double least_sampled_distance(Rng& rng, const Model& model, const Workspace& ws, int samples) {
  const auto joints = model.joints();
  std::vector<Isometry> config(joints.size());
  double least = std::numeric_limits<double>::infinity();
  std::vector<Vec3> a, b;
  for (int k = 0; k < samples; ++k) {
    for (std::size_t j = 0; j < joints.size(); ++j) config[j] = testing::sample_joint(rng, joints[j], ws.motions()[j]);
    for (const PairIndex p : indices<PairIndex>(model.pairs().size())) {
      const BodyPair& bp = model.pair(p);
      const FrameIndex common = ws.pair_common_frame(p);
      const auto place = [&](BodyIndex body, std::vector<Vec3>& out) {
        out.clear();
        const int level = model.path_level(body, common);
        for (const Vec3& x : model.body(body).shape.points)
          out.push_back(testing::forward(model, model.body_path(body), level, config, x));
      };
      place(bp.a, a);
      place(bp.b, b);
      const double d = ssch_distance(SschView{a, model.body(bp.a).shape.radius}, SschView{b, model.body(bp.b).shape.radius})
                           .lower_bound;
      least = std::min(least, d);
    }
  }
  return least;
}

// Every λ the ramp certifies holds for every slower speed: configurations sampled from
// the braking at μ·q̇ for μ = 0, λ and between keep every pair farther apart than the
// safety distance, by the exact distance. The counts keep the test from passing on
// states where λ is trivially 0 or 1, or where no pair is checked alone.
TEST(SpeedScalingRamp, CertifiedScaleHoldsForEverySlowerSpeed) {
  const Justin justin;
  const Model& model = justin.model;
  Workspace ws(model), sample_ws(model);
  SpeedScalingWorkspace sws(model);
  const SpeedScalingOptions o = verdict_query(model);
  Rng rng(14);
  int partial = 0, by_pair_checks = 0, configurations = 0;
  double closest = std::numeric_limits<double>::infinity();
  State scaled;
  for (int k = 0; k < 24; ++k) {
    const State state = justin.moving(rng, k % 3 == 0 ? 0.5 : k % 3 == 1 ? 1.5 : 4.0);
    const SpeedScalingResult r = speed_scale(model, state, ws, sws, o);
    ASSERT_EQ(r.error, StateError::None) << describe_error(model, r.cycle);
    if (r.verdict != Verdict::Safe || !(r.scale < 1.0)) continue;
    EXPECT_TRUE(r.ramp);
    ++partial;
    by_pair_checks += r.full_cycles == 1 && r.pair_checks > 0;
    for (const double mu : {0.0, r.scale, uniform(rng, 0.0, r.scale)}) {
      scale_state(state, mu, scaled);
      ASSERT_EQ(compute_motions(model, scaled, sample_ws, nullptr), StateError::None);
      const double d = least_sampled_distance(rng, model, sample_ws, 8);
      ASSERT_GT(d, model.safety_distance()) << "state " << k << " lambda " << r.scale << " mu " << mu;
      closest = std::min(closest, d);
      configurations += 8;
    }
  }
  std::printf("ramp: %d states slowed, %d of them certified after one full cycle; %d configurations, least distance %.4f m\n",
              partial, by_pair_checks, configurations, closest);
  EXPECT_GE(partial, 6);
  EXPECT_GE(by_pair_checks, 3);
}

// On the same states the ramp runs fewer full cycles than a search that runs one per λ,
// and finds a certified λ wherever that search does, within a few tolerances of it.
TEST(SpeedScalingRamp, FewerFullCyclesThanOnePerScale) {
  const Justin justin;
  const Model& model = justin.model;
  Workspace ws_ramp(model), ws_full(model);
  SpeedScalingWorkspace ramp_sws(model), full_sws(model);
  SpeedScalingOptions ramp = verdict_query(model), full = ramp, full_ramp = ramp;
  full.ramp = false;
  full_ramp.pair_checks = -1;
  SpeedScalingWorkspace full_ramp_sws(model);
  int same = 0, same_on_full_ramp = 0;
  Rng rng(15);
  int ramp_cycles = 0, full_cycles = 0, slowed = 0;
  double worst_gap = 0.0;
  for (int k = 0; k < 30; ++k) {
    const State state = justin.moving(rng, 1.0 + 0.2 * k);
    ramp_sws.reset();
    full_sws.reset();
    const SpeedScalingResult a = speed_scale(model, state, ws_ramp, ramp_sws, ramp);
    const SpeedScalingResult b = speed_scale(model, state, ws_full, full_sws, full);
    if (b.scale == 1.0) continue;
    ++slowed;
    ramp_cycles += a.full_cycles;
    full_cycles += b.full_cycles;
    EXPECT_EQ(b.full_cycles, b.cycles);
    if (b.verdict == Verdict::Safe) EXPECT_EQ(a.verdict, Verdict::Safe) << "state " << k;
    worst_gap = std::max(worst_gap, b.scale - a.scale);
    same += a.scale == b.scale;
    // The ramp on full cycles only: what the ramp itself costs in λ, apart from the pair checks.
    full_ramp_sws.reset();
    same_on_full_ramp += speed_scale(model, state, ws_ramp, full_ramp_sws, full_ramp).scale == b.scale;
  }
  std::printf("ramp: %d slowed states, %d full cycles with the ramp against %d; the ramp's λ at most %.4f below, the "
              "same on %d (on full ramp cycles: %d)\n",
              slowed, ramp_cycles, full_cycles, worst_gap, same, same_on_full_ramp);
  EXPECT_GE(slowed, 10);
  EXPECT_LT(2 * ramp_cycles, full_cycles);
  EXPECT_LE(worst_gap, 4.0 * SpeedScalingOptions{}.tolerance);
}

// The pair checks set the ramp's motions without sweeping. The volumes computed on demand
// (a lifted body's pieces) must then follow those motions, not stay those of an earlier,
// smaller motion, which would not cover them.
TEST(SpeedScalingRamp, LiftedPiecesFollowTheMotionsWithoutASweep) {
  const Justin justin;
  const Model& model = justin.model;
  Workspace ws(model), fresh(model);
  PairIndex pair;
  for (const PairIndex p : indices<PairIndex>(model.pairs().size()))
    if (ws.pair_pieces(p) > 0) pair = p;
  ASSERT_TRUE(pair.is_valid()) << "no lifted body split into pieces";
  const auto driving = [&](double v) {
    State s = justin.posture;
    for (std::size_t i = 0; i < s.inputs.size(); ++i)
      if (model.inputs()[i].kind == InputKind::Planar) {
        s.inputs[i].from_velocity = true;
        s.inputs[i].linear_velocity = v;
        s.inputs[i].angular_velocity = v;
      }
    return s;
  };
  const auto points = [](std::span<const SweptVolumes::LiftedPiece> pieces) {
    std::vector<Vec3> out;
    for (const auto& piece : pieces) out.insert(out.end(), piece.volume.points.begin(), piece.volume.points.end());
    return out;
  };
  ASSERT_EQ(compute_motions(model, driving(0.05), ws, nullptr), StateError::None);
  sweep(model, ws);
  const std::vector<Vec3> slow = points(lifted_pieces(model, ws, pair));
  ASSERT_EQ(compute_motions(model, driving(0.5), ws, nullptr), StateError::None);  // no sweep
  const std::vector<Vec3> after = points(lifted_pieces(model, ws, pair));
  ASSERT_EQ(compute_motions(model, driving(0.5), fresh, nullptr), StateError::None);
  sweep(model, fresh);
  const std::vector<Vec3> expected = points(lifted_pieces(model, fresh, pair));
  ASSERT_EQ(after.size(), expected.size());
  for (std::size_t k = 0; k < after.size(); ++k) EXPECT_EQ(after[k], expected[k]) << k;
  EXPECT_NE(slow, expected);  // not vacuous: the faster base lifts the pieces elsewhere
}

TEST(SpeedScalingRamp, AllocatesNothingAndIsDeterministic) {
  const Justin justin;
  const Model& model = justin.model;
  Workspace ws_a(model), ws_b(model);
  SpeedScalingWorkspace a(model), b(model);
  SpeedScalingOptions o = verdict_query(model);
  o.cycle.subdivision.max_boxes = SubdivisionOptions::kDefaultBoxes;  // pair checks that split too
  Rng rng(16);
  std::vector<State> states;
  for (int k = 0; k < 12; ++k) states.push_back(justin.moving(rng, 1.0 + 0.5 * k));
  for (const State& s : states) speed_scale(model, s, ws_a, a, o);  // warm-up
  int checks = 0;
  const long before = testing::allocations.load();
  for (const State& s : states) {
    const SpeedScalingResult ra = speed_scale(model, s, ws_a, a, o);
    checks += ra.pair_checks;
  }
  EXPECT_EQ(testing::allocations.load() - before, 0);
  EXPECT_GT(checks, 0);
  Workspace ws_c(model);
  SpeedScalingWorkspace c(model);
  for (const State& s : states) {
    const SpeedScalingResult ra = speed_scale(model, s, ws_c, c, o), rb = speed_scale(model, s, ws_b, b, o);
    EXPECT_EQ(std::memcmp(&ra.scale, &rb.scale, sizeof(double)), 0);
    EXPECT_EQ(ra.cycles, rb.cycles);
    EXPECT_EQ(ra.pair_checks, rb.pair_checks);
    EXPECT_EQ(std::memcmp(&ra.cycle.min_distance, &rb.cycle.min_distance, sizeof(double)), 0);
  }
}

}  // namespace
}  // namespace kinsweep
