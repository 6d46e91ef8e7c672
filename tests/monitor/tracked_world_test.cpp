// Tracked obstacles in the cycle: certified distances against brute force over the
// robot's motion set and every admissible motion of the objects, fail-safe verdicts,
// no allocation.
#include "kinsweep/monitor/tracked_world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "support/allocation_count.hpp"
#include "support/sampling.hpp"
#include "support/scale.hpp"

namespace kinsweep {
namespace {

using testing::Rng;

const Model& justin() {
  static const Model m = load_model(std::string(KINSWEEP_SOURCE_DIR) + "/models/justin_like/justin_like.yaml");
  return m;
}

// The Fig. 8 posture with every 1-DOF input moving at `speed`, the base at rest (v = ω = 0).
State moving(const Model& m, double speed) {
  State s = load_state(std::string(KINSWEEP_TEST_DATA) + "/justin_like_fig8_state.json", m);
  for (std::size_t i = 0; i < m.inputs().size(); ++i) {
    InputState& in = s.inputs[i];
    if (m.inputs()[i].kind == InputKind::Planar) {  // the base at rest where it stands
      const Vec3 xyz = in.xyz, rpy = in.rpy;
      in = InputState{};
      in.mode = InputState::Mode::Pose;
      in.xyz = xyz;
      in.rpy = rpy;
      in.from_velocity = true;
      continue;
    }
    if (m.inputs()[i].kind != InputKind::OneDof) continue;
    const double q = in.mode == InputState::Mode::Interval ? in.interval.mid() : 0.0;
    in = InputState{};
    in.mode = InputState::Mode::PositionVelocity;
    in.position = q;
    in.velocity = (i % 2 ? 1.0 : -1.0) * speed;
  }
  return s;
}

// A person standing `rho` from the base on bearing `th`, walking towards it.
TrackedObject person(double rho, double th, double speed, double error) {
  TrackedObject o;
  o.name = "person";
  const Vec3 c(rho * std::cos(th), rho * std::sin(th), 0.0);
  o.shape = Ssch{{c, c + Vec3(0, 0, 1.7)}, 0.2};
  o.velocity = -speed * Vec3(std::cos(th), std::sin(th), 0.0);
  o.velocity_error = error;
  return o;
}

struct Tracker {
  TrackedWorld world;
  Workspace ws;
  TrackedWorkspace tws;
  explicit Tracker(const Model& m, TrackerSpec spec = {})
      : world(m, std::move(spec)), ws(m), tws(world, ws) {}
  TrackedResult cycle(const Model& m, const State& s, double now, double horizon = std::nan("")) {
    InputIndex error_input;
    EXPECT_EQ(compute_motions(m, s, ws, &error_input), StateError::None);
    sweep(m, ws);
    SensedOptions o;
    o.now = now;
    o.horizon = horizon;
    return update_tracked(m, s, ws, world, tws, o);
  }
};

TEST(TrackedWorld, NoDistanceExceedsTheBruteForceOverBothMotions) {
  const Model& m = justin();
  Tracker setup(m);
  Rng rng(11);
  const State state = moving(m, 0.5);
  const double age = 0.08;
  std::vector<TrackedObject> people;
  for (int k = 0; k < 4; ++k)
    people.push_back(person(0.9 + 0.4 * k, 0.5 + 1.4 * k, k % 2 ? 0.8 : 0.0, k == 2 ? 0.0 : 1.6));
  setup.world.publish(people, 5.0);
  const TrackedResult r = setup.cycle(m, state, 5.0 + age);
  ASSERT_EQ(r.error, SensedError::None);
  ASSERT_GT(r.stop_time, 0.0);
  ASSERT_EQ(setup.tws.pairs().size(), people.size() * setup.world.checked_bodies().size());

  const int samples = testing::scaled(40, 10);
  std::vector<Isometry> joint_samples(m.joints().size(), Isometry::Identity());
  int near = 0, exact = 0;
  double best_gap = std::numeric_limits<double>::infinity();
  for (const TrackedPair& pair : setup.tws.pairs()) {
    if (is_exact(pair.distance.status)) ++exact;
    const double reported = pair.distance.distance;
    if (reported > 0.6) continue;  // far pairs: the sphere bound, certified by construction
    ++near;
    const TrackedObject& o = people[static_cast<std::size_t>(pair.object)];
    const Body& body = m.bodies()[static_cast<std::size_t>(pair.body)];
    const auto path = m.body_path(pair.body);
    double brute = std::numeric_limits<double>::infinity();
    for (int k = 0; k < samples; ++k) {
      for (std::size_t j = 0; j < m.joints().size(); ++j)
        joint_samples[j] = testing::sample_joint(rng, m.joints()[j], setup.ws.motions()[j]);
      std::vector<Vec3> placed;
      for (const Vec3& p : body.shape.points)
        placed.push_back(testing::forward(m, path, static_cast<int>(path.size()) - 1, joint_samples, p));
      // The object at a time in [age, age + T], moved by u·t plus an error within δ·t.
      const double t = age + std::uniform_real_distribution<double>(0.0, r.stop_time)(rng);
      const Vec3 shift = o.velocity * t + testing::in_ball(rng, o.velocity_error * t);
      std::vector<Vec3> obj;
      for (const Vec3& p : o.shape.points) obj.push_back(p + shift);
      const double d = reference_hull_distance(placed, obj).distance - body.shape.radius - o.shape.radius;
      brute = std::min(brute, std::max(0.0, d));
    }
    EXPECT_LE(reported, brute + 1e-9) << body.name << " and object " << pair.object;
    best_gap = std::min(best_gap, brute - reported);
  }
  EXPECT_GT(near, 0);
  EXPECT_GT(exact, 0);
  EXPECT_LT(best_gap, 0.15);  // not vacuous: some reported distance is near what motions reach
}

TEST(TrackedWorld, FailSafeVerdicts) {
  const Model& m = justin();
  TrackerSpec spec;
  spec.max_age = 0.5;
  Tracker setup(m, spec);
  const State state = moving(m, 0.3);
  EXPECT_EQ(setup.cycle(m, state, 1.0).error, SensedError::NoSnapshot);

  const std::vector<TrackedObject> far = {person(6.0, 0.0, 0.0, 1.6)};
  setup.world.publish(far, 1.0);
  const TrackedResult ok = setup.cycle(m, state, 1.1);
  EXPECT_EQ(ok.error, SensedError::None);
  EXPECT_EQ(ok.verdict, Verdict::Safe);
  EXPECT_EQ(ok.bounded, static_cast<int>(setup.world.checked_bodies().size()));  // all cleared by spheres
  const TrackedResult stale = setup.cycle(m, state, 1.6);
  EXPECT_EQ(stale.error, SensedError::Stale);
  EXPECT_EQ(stale.verdict, Verdict::Stop);
  EXPECT_EQ(setup.cycle(m, state, 0.9).error, SensedError::FromFuture);

  // A moving object with an input given as an interval: no stop time without a horizon.
  State interval = load_state(std::string(KINSWEEP_TEST_DATA) + "/justin_like_fig8_state.json", m);
  const TrackedResult no_t = setup.cycle(m, interval, 1.1);
  EXPECT_EQ(no_t.error, SensedError::NoStopTime);
  EXPECT_GE(no_t.error_input, 0);
  EXPECT_EQ(setup.cycle(m, interval, 1.1, 0.3).error, SensedError::None);

  // A person at the robot stops it.
  const std::vector<TrackedObject> close = {person(0.3, 0.0, 0.0, 0.0)};
  setup.world.publish(close, 2.0);
  EXPECT_EQ(setup.cycle(m, state, 2.0).verdict, Verdict::Stop);
}

TEST(TrackedWorld, PublishRefusesBadObjectsByName) {
  const Model& m = justin();
  TrackerSpec spec;
  spec.max_objects = 1;
  spec.max_points = 2;
  TrackedWorld w(m, spec);
  TrackedObject bad = person(1.0, 0.0, 0.0, 1.0);
  bad.velocity_error = -1.0;
  EXPECT_THROW(w.publish(std::vector<TrackedObject>{bad}, 0.0), Error);
  const TrackedObject ok = person(1.0, 0.0, 0.0, 1.0);
  EXPECT_THROW(w.publish(std::vector<TrackedObject>{ok, ok}, 0.0), Error);  // over max_objects
  TrackedObject many = ok;
  many.shape.points.push_back(Vec3(1, 1, 1));
  try {
    w.publish(std::vector<TrackedObject>{many}, 0.0);
    FAIL() << "three points accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'person'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(w.publish(std::vector<TrackedObject>{ok}, std::nan("")), Error);
  EXPECT_THROW(TrackedWorld(m, TrackerSpec{"t", 0, 8}), Error);
}

TEST(TrackedWorld, TheCycleAllocatesNothing) {
  const Model& m = justin();
  Tracker setup(m);
  const State state = moving(m, 0.4);
  const std::vector<TrackedObject> people = {person(0.8, 0.3, 1.0, 1.6), person(2.0, 2.0, 0.0, 1.6)};
  setup.world.publish(people, 3.0);
  setup.cycle(m, state, 3.05);  // warm
  SensedOptions o;
  o.now = 3.05;
  const auto before = testing::allocations.load();
  const TrackedResult r = update_tracked(m, state, setup.ws, setup.world, setup.tws, o);
  EXPECT_EQ(testing::allocations.load() - before, 0);
  EXPECT_EQ(r.error, SensedError::None);
}

}  // namespace
}  // namespace kinsweep
