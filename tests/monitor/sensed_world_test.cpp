// The sensed world in the cycle: check frames, checked bodies, certified cloud distances
// against brute force over the motion set, stop times, fail-safe verdicts, no allocation,
// determinism.
#include "kinsweep/monitor/sensed_world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <thread>

#include "kinsweep/core/error.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/joints/braking.hpp"
#include "kinsweep/monitor/frame_poses.hpp"
#include "support/allocation_count.hpp"
#include "support/containment.hpp"
#include "support/sampling.hpp"
#include "support/scratch.hpp"
#include "support/scale.hpp"

namespace kinsweep {
namespace {

using testing::Rng;

const Model& justin() {
  static const Model m = load_model(std::string(KINSWEEP_SOURCE_DIR) + "/models/justin_like/justin_like.yaml");
  return m;
}

State fig8_posture(const Model& m) {
  return load_state(std::string(KINSWEEP_TEST_DATA) + "/justin_like_fig8_state.json", m);
}

// The Fig. 8 posture with every 1-DOF input moving (position at the interval midpoint,
// velocity `speed`) and the base driving at (v, ω).
State moving_state(const Model& m, double speed, double v, double omega) {
  State s = fig8_posture(m);
  for (std::size_t i = 0; i < m.inputs().size(); ++i) {
    InputState& in = s.inputs[i];
    if (m.inputs()[i].kind == InputKind::OneDof) {
      const double q = in.mode == InputState::Mode::Interval ? in.interval.mid() : 0.0;
      in = InputState{};
      in.mode = InputState::Mode::PositionVelocity;
      in.position = q;
      in.velocity = (i % 2 ? 1.0 : -1.0) * speed;
    } else if (m.inputs()[i].kind == InputKind::Planar) {
      const Vec3 xyz = in.mode == InputState::Mode::Pose ? in.xyz : Vec3::Zero();
      const Vec3 rpy = in.mode == InputState::Mode::Pose ? in.rpy : Vec3::Zero();
      in = InputState{};
      in.mode = InputState::Mode::Pose;
      in.xyz = xyz;
      in.rpy = rpy;
      in.position_error = 0.01;
      in.angle_error = 0.01;
      in.from_velocity = true;
      in.linear_velocity = v;
      in.angular_velocity = omega;
    }
  }
  return s;
}

SensorSpec sensor(const std::string& name, const std::string& frame, const Isometry& X = Isometry::Identity()) {
  SensorSpec s;
  s.name = name;
  s.frame = frame;
  s.X_frame_sensor = X;
  return s;
}

std::vector<std::string> names(const Model& m, std::span<const BodyIndex> bodies) {
  std::vector<std::string> out;
  for (int b : bodies) out.push_back(m.bodies()[static_cast<std::size_t>(b)].name);
  return out;
}

bool contains(const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); }

TEST(SensedWorld, CheckFramesOfRoomBaseAndHeadSensors) {
  const Model& m = justin();
  const SensedWorld w(m, {sensor("room", "world"), sensor("lidar", "base_link"), sensor("head", "head")});
  const int vehicle_pose = m.find_frame("vehicle/orientation");
  ASSERT_GE(vehicle_pose, 0);
  EXPECT_EQ(w.check_frame(0), 0);
  EXPECT_EQ(w.check_frame(1), vehicle_pose);
  EXPECT_EQ(w.check_frame(2), vehicle_pose);
  EXPECT_EQ(sensor_check_frame(m, m.find_frame("table")), 0);

  const auto room = names(m, w.checked_bodies(0));
  const auto head = names(m, w.checked_bodies(2));
  // The environment is the sensed world itself: fixed in the root, never checked.
  for (const char* env : {"table", "shelf", "wall", "door_frame", "lamp"}) {
    EXPECT_FALSE(contains(room, env)) << env;
    EXPECT_FALSE(contains(head, env)) << env;
  }
  for (const char* robot : {"base_link", "head", "left_hand", "camera"}) {
    EXPECT_TRUE(contains(room, robot)) << robot;
    EXPECT_TRUE(contains(head, robot)) << robot;  // behind the vehicle joint: moving in VehiclePose
  }
  EXPECT_EQ(w.checked_bodies(1).size(), w.checked_bodies(2).size());
  for (std::size_t k = 0; k < w.checked_bodies(2).size(); ++k)
    EXPECT_EQ(m.body_path(w.checked_bodies(2)[k])[static_cast<std::size_t>(w.check_levels(2)[k])], vehicle_pose);

  // Any workspace will do: the check-frame volumes are swept on demand.
  const Workspace plain(m);
  EXPECT_NO_THROW(SensedWorkspace(w, plain));
}

TEST(SensedWorld, RefusesUnknownFramesAndBadPoses) {
  const Model& m = justin();
  std::string msg = testing::error_of([&] { SensedWorld w(m, {sensor("cam", "no_such_link")}); });
  EXPECT_NE(msg.find("no_such_link"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cam"), std::string::npos) << msg;
  Isometry bad = Isometry::Identity();
  bad.translation().x() = std::nan("");
  msg = testing::error_of([&] { SensedWorld w(m, {sensor("cam", "head", bad)}); });
  EXPECT_NE(msg.find("pose"), std::string::npos) << msg;
  SensorSpec s = sensor("cam", "head");
  s.obstacle_speed = -1;
  msg = testing::error_of([&] { SensedWorld w(m, {s}); });
  EXPECT_NE(msg.find("obstacle_speed"), std::string::npos) << msg;
  s = sensor("cam", "head");
  s.region = SensorSpec::Region{"nowhere", Isometry::Identity(), Vec3::Ones()};
  msg = testing::error_of([&] { SensedWorld w(m, {s}); });
  EXPECT_NE(msg.find("nowhere"), std::string::npos) << msg;
}

TEST(StopTime, OneDofMatchesTheBrakingIntervalAndBoundsSimulatedStops) {
  Rng rng(7);
  for (int trial = 0; trial < 2000; ++trial) {
    JointBraking b;
    b.latency = testing::uniform(rng, 0, 0.05);
    b.deceleration = testing::uniform(rng, 0.5, 10);
    b.safety_factor = testing::uniform(rng, 1, 3);
    b.velocity_uncertainty = testing::uniform(rng, 0, 0.1);
    b.latency_acceleration = trial % 2 ? testing::uniform(rng, 0, 5) : 0.0;
    const double v = testing::uniform(rng, -2, 2);
    const double T = stop_time(v, b);
    const double a = b.deceleration / b.safety_factor;
    // The extreme trajectory of braking_interval: fastest true velocity, accelerating
    // through the latency, then braking at exactly a. It stops at L + V/a.
    const double U = std::abs(v) + b.velocity_uncertainty;
    const double V = U + b.latency_acceleration * b.latency;
    EXPECT_GE(T, b.latency + V / a);
    EXPECT_LE(T, (b.latency + V / a) * (1 + 1e-13));
    // Its displacement at T is the end of the braking interval (no position error).
    const double travelled = U * b.latency + 0.5 * b.latency_acceleration * b.latency * b.latency + V * V / (2 * a);
    const Interval x = braking_interval(0.0, v >= 0 ? std::abs(v) : -std::abs(v), b);
    EXPECT_NEAR(v >= 0 ? x.hi : -x.lo, travelled, 1e-12 * (1 + travelled));
    // Simulated stops of random trajectories in the model: every one ends by T.
    double u = (v + testing::uniform(rng, -1, 1) * b.velocity_uncertainty), t = 0.0;
    const double acc = testing::uniform(rng, -1, 1) * b.latency_acceleration;
    u += acc * b.latency;
    t = b.latency;
    const double decel = testing::uniform(rng, a, 2 * a);
    t += std::abs(u) / decel;
    EXPECT_LE(t, T);
  }
  EXPECT_EQ(stop_time(0.0, JointBraking{}), 0.0);
  EXPECT_THROW(stop_time(std::nan(""), JointBraking{}), Error);
}

TEST(StopTime, VehicleMatchesTheBrakingIntervals) {
  Rng rng(8);
  for (int trial = 0; trial < 2000; ++trial) {
    VehicleBraking b;
    b.latency = testing::uniform(rng, 0, 0.05);
    b.linear_deceleration = testing::uniform(rng, 0.5, 3);
    b.angular_deceleration = testing::uniform(rng, 0.5, 3);
    b.safety_factor = testing::uniform(rng, 1, 3);
    b.linear_velocity_uncertainty = testing::uniform(rng, 0, 0.1);
    b.angular_velocity_uncertainty = testing::uniform(rng, 0, 0.1);
    const double v = testing::uniform(rng, -1.5, 1.5), w = testing::uniform(rng, -1.5, 1.5);
    const double T = vehicle_stop_time(v, w, b);
    // For the corner of the box with the largest speeds, vehicle_braking_intervals uses
    // s = v'·(L + t_b/2): t_b from there, and the stop at L + t_b.
    VehicleBraking exact = b;
    exact.linear_velocity_uncertainty = exact.angular_velocity_uncertainty = 0.0;
    const double vc = v >= 0 ? v + b.linear_velocity_uncertainty : v - b.linear_velocity_uncertainty;
    const double wc = w >= 0 ? w + b.angular_velocity_uncertainty : w - b.angular_velocity_uncertainty;
    const VehicleBrakingIntervals iv = vehicle_braking_intervals(vc, wc, exact);
    const double s_end = std::abs(vc) > 1e-3 ? std::max(std::abs(iv.s.lo), std::abs(iv.s.hi)) / std::abs(vc)
                                             : std::max(std::abs(iv.alpha.lo), std::abs(iv.alpha.hi)) / std::abs(wc);
    const double t_b = 2 * (s_end - b.latency);
    EXPECT_NEAR(T, b.latency + t_b, 1e-9 * (1 + T));
    EXPECT_GE(T, b.latency + t_b - 1e-12);
    // Every velocity of the box stops by T.
    for (int k = 0; k < 4; ++k) {
      const double vv = v + testing::uniform(rng, -1, 1) * b.linear_velocity_uncertainty;
      const double ww = w + testing::uniform(rng, -1, 1) * b.angular_velocity_uncertainty;
      const double t = b.latency + std::max(std::abs(vv) * b.safety_factor / b.linear_deceleration,
                                            std::abs(ww) * b.safety_factor / b.angular_deceleration);
      EXPECT_LE(t, T);
    }
  }
}

TEST(StopTime, IntervalsNeedAHorizon) {
  const Model& m = justin();
  const State posture = fig8_posture(m);
  InputIndex missing(-2);
  EXPECT_TRUE(std::isnan(cycle_stop_time(m, posture, std::nan(""), &missing)));
  ASSERT_GE(missing, 0);
  EXPECT_EQ(m.inputs()[static_cast<std::size_t>(missing)].kind, InputKind::OneDof);
  EXPECT_EQ(cycle_stop_time(m, posture, 0.4, &missing), 0.4);
  EXPECT_EQ(missing, -1);
  const State moving = moving_state(m, 0.5, 0.3, 0.2);
  const double t = cycle_stop_time(m, moving, std::nan(""), &missing);
  EXPECT_GT(t, 0.004);
  EXPECT_EQ(missing, -1);
  EXPECT_EQ(cycle_stop_time(m, State::null(m), std::nan(""), &missing), 0.0);
}

// A scene of points around the robot at `state` in the check frame of `frame`: points
// near sampled body surfaces (0.03 to 0.4 m out) and a few far ones, in the sensor frame.
// With `near_bodies` > 0 only the first that many checked bodies get points, so the others'
// clusters can clear them.
std::vector<Vec3> scene_points(Rng& rng, const Model& m, const State& state, const SensedWorld& w, int s, int n,
                               std::size_t near_bodies = 0) {
  const auto X_root = frame_poses(m, state);
  const SensorSpec& spec = w.spec(s);
  const Isometry X_root_sensor = X_root[static_cast<std::size_t>(w.attached_frame(s))] * spec.X_frame_sensor;
  const auto bodies = w.checked_bodies(s);
  const std::size_t pool = near_bodies > 0 ? std::min(near_bodies, bodies.size()) : bodies.size();
  std::vector<Vec3> p_sensor;
  for (int i = 0; i < n; ++i) {
    const Body& b = m.bodies()[static_cast<std::size_t>(bodies[static_cast<std::size_t>(rng() % pool)])];
    const Vec3 on = X_root[static_cast<std::size_t>(b.frame)] * testing::sample_body_point(rng, b.shape);
    const Vec3 p_root = on + testing::random_unit(rng) * testing::uniform(rng, b.shape.radius + 0.03, b.shape.radius + 0.4);
    p_sensor.push_back(X_root_sensor.inverse() * p_root);
  }
  p_sensor.push_back(Vec3(std::nan(""), 0, 0));  // dropped, counted
  return p_sensor;
}

// Monte Carlo: no reported cloud distance exceeds the brute-force distance from sampled
// configurations of the motion set (forward kinematics, exact point-to-SSCH distance of
// the body's static shape) to any sensed point displaced within its motion, the capture
// pose error and the point radius.
// How many bodies verdict mode cleared by a cluster's volume, and how many got another
// bound when the budget ran out.
struct Limited {
  int cluster_cleared = 0, cut = 0;
};
Limited monte_carlo(const std::string& frame, const Isometry& X_frame_sensor, double speed, double age, double dpos,
                double dang, std::uint64_t seed, std::size_t near_bodies = 0) {
  const Model& m = justin();
  SensorSpec spec = sensor("cam", frame, X_frame_sensor);
  spec.self_filter = false;  // every point is an obstacle: the brute force sees them all
  spec.obstacle_speed = speed;
  spec.capture_position_error = dpos;
  spec.capture_angle_error = dang;
  spec.cells.resolution = 0.05;
  spec.cells.point_radius = 0.01;
  SensedWorld w(m, {spec});
  Workspace ws(m);
  SensedWorkspace sws(w, ws);
  Rng rng(seed);
  const State state = moving_state(m, 0.4, 0.3, 0.25);
  const std::vector<Vec3> p_sensor = scene_points(rng, m, state, w, 0, testing::scaled(300, 60), near_bodies);
  w.feed(0).ingest(p_sensor, state, 10.0);
  SensedOptions o;
  o.now = 10.0 + age;
  // Verdict mode first (coarse check-frame volumes, queries stopping at the safety
  // distance), then exact: both are checked against the brute force below.
  CycleOptions verdict;
  verdict.refine_below = m.safety_distance();
  EXPECT_EQ(run_cycle(m, state, ws, w, sws, verdict, o).error, StateError::None);
  const int cluster_cleared = sws.result().cluster_cleared;
  std::vector<double> limited;
  for (const SensedPair& pair : sws.pairs()) limited.push_back(pair.distance.distance);
  // Verdict mode out of budget after a few queries (a clock that ticks 1 µs per reading):
  // the bodies past it keep the bounds the order was sorted by.
  CycleOptions ticking = verdict;
  ticking.clock_us = [] {
    static double t = 0.0;
    return t += 1.0;
  };
  SensedOptions budget = o;
  budget.budget_us = 4;
  EXPECT_EQ(run_cycle(m, state, ws, w, sws, ticking, budget).error, StateError::None);
  std::vector<double> budgeted;
  int cut = 0;  // bodies whose bound the budget changed
  for (const SensedPair& pair : sws.pairs()) {
    budgeted.push_back(pair.distance.distance);
    cut += budgeted.back() != limited[budgeted.size() - 1];
  }

  const CycleResult r = run_cycle(m, state, ws, w, sws, {}, o);
  EXPECT_EQ(r.error, StateError::None);
  EXPECT_EQ(sws.result().error, SensedError::None);

  // Independent of the code under test: the stop time by its formula, the obstacle's and
  // the capture error's growth by sampling.
  double T = 0.0;
  for (std::size_t i = 0; i < m.inputs().size(); ++i) {
    const Input& in = m.inputs()[i];
    const InputState& st = state.inputs[i];
    if (in.kind == InputKind::OneDof && st.mode == InputState::Mode::PositionVelocity) {
      const JointBraking& b = in.braking;
      T = std::max(T, b.latency + (std::abs(st.velocity) + b.velocity_uncertainty + b.latency_acceleration * b.latency) /
                                      (b.deceleration / b.safety_factor));
    }
    if (in.kind == InputKind::Planar && st.from_velocity) {
      const VehicleBraking& b = in.vehicle_braking;
      T = std::max(T, b.latency + b.safety_factor * std::max((std::abs(st.linear_velocity) + b.linear_velocity_uncertainty) /
                                                                  b.linear_deceleration,
                                                              (std::abs(st.angular_velocity) + b.angular_velocity_uncertainty) /
                                                                  b.angular_deceleration));
    }
  }
  if (speed > 0) EXPECT_GE(sws.result().stop_time, T * (1 - 1e-12));

  const auto X_root = frame_poses(m, state);
  const int check = w.check_frame(0);
  const Isometry X_check_sensor = X_root[static_cast<std::size_t>(check)].inverse() *
                                  X_root[static_cast<std::size_t>(w.attached_frame(0))] * spec.X_frame_sensor;
  const double grow = speed * (age + T);
  const int samples = testing::scaled(80, 20);
  std::vector<Isometry> joint_samples(m.joints().size(), Isometry::Identity());
  int checked = 0;
  double best_gap = std::numeric_limits<double>::infinity();  // not vacuous: some pair is near its brute force
  for (std::size_t pi = 0; pi < sws.pairs().size(); ++pi) {
    const SensedPair& pair = sws.pairs()[pi];
    // The nearer pairs are the interesting ones; the rest are checked on a few samples.
    const int n = pair.distance.distance < 0.3 ? samples : samples / 10 + 1;
    const Body& body = m.bodies()[static_cast<std::size_t>(pair.body)];
    const auto path = m.body_path(pair.body);
    double brute = std::numeric_limits<double>::infinity();
    for (int k = 0; k < n; ++k) {
      for (std::size_t j = 0; j < m.joints().size(); ++j)
        joint_samples[j] = testing::sample_joint(rng, m.joints()[j], ws.motions()[j]);
      Ssch placed = body.shape;
      for (Vec3& p : placed.points) p = testing::forward(m, path, pair.level, joint_samples, p);
      const Mat3 R_err = testing::random_rotation(rng, dang);
      const Vec3 t_err = testing::in_ball(rng, dpos);
      for (const Vec3& p : p_sensor) {
        if (!p.allFinite()) continue;
        const Vec3 x = X_check_sensor * (R_err * p + t_err) + testing::in_ball(rng, grow);
        const double d = testing::ssch_excess(SschView{placed.points, placed.radius}, x) - spec.cells.point_radius;
        brute = std::min(brute, std::max(0.0, d));
      }
    }
    EXPECT_LE(pair.distance.distance, brute + 1e-9) << body.name << " in " << m.frames()[static_cast<std::size_t>(pair.frame)].name;
    EXPECT_LE(limited[pi], brute + 1e-9) << "verdict mode, " << body.name;
    EXPECT_LE(budgeted[pi], brute + 1e-9) << "out of budget, " << body.name;
    if (pair.distance.distance < 0.3) ++checked;
    if (pair.distance.distance > 0) best_gap = std::min(best_gap, brute - pair.distance.distance);
  }
  EXPECT_GT(checked, 0);
  if (std::isfinite(best_gap)) EXPECT_LT(best_gap, 0.1);  // (all 0 when the inflation swallows the robot)
  return {cluster_cleared, cut};
}

TEST(SensedWorld, MonteCarloHeadCameraInVehiclePose) {
  const Isometry X_head_camera = Isometry(Eigen::Translation3d(0.1, 0, 0.05)) *
                                 Isometry(Eigen::AngleAxisd(-std::numbers::pi / 2, Vec3::UnitY()));
  monte_carlo("head", X_head_camera, 0.0, 0.0, 0.0, 0.0, 11);
  monte_carlo("head", X_head_camera, 1.6, 0.05, 0.01, 0.02, 12);
}

TEST(SensedWorld, MonteCarloRoomCameraInTheRoot) {
  const Isometry X_world_camera = Isometry(Eigen::Translation3d(2.5, 0.5, 2.0));
  monte_carlo("world", X_world_camera, 0.0, 0.0, 0.0, 0.0, 21);
  monte_carlo("world", X_world_camera, 2.0, 0.1, 0.02, 0.01, 22);
}

TEST(SensedWorld, MonteCarloLidarOnTheBase) {
  monte_carlo("base_link", Isometry(Eigen::Translation3d(0.3, 0, 0.3)), 1.6, 0.02, 0.005, 0.005, 31);
}

// Points near the first few bodies only: the other bodies' clusters clear them (one ball
// around several bodies, swept once), and those bounds are checked like the rest, as are
// those of a cycle whose budget runs out.
TEST(SensedWorld, MonteCarloClustersClearFarBodies) {
  const Isometry X_world_camera = Isometry(Eigen::Translation3d(2.5, 0.5, 2.0));
  int cleared = 0, cut = 0;
  for (const Limited& r : {monte_carlo("world", X_world_camera, 0.0, 0.0, 0.0, 0.0, 41, 3),
                           monte_carlo("world", X_world_camera, 1.6, 0.05, 0.01, 0.01, 42, 3),
                           monte_carlo("base_link", Isometry(Eigen::Translation3d(0.3, 0, 0.3)), 0.0, 0.0, 0.0, 0.0, 43, 3)}) {
    cleared += r.cluster_cleared;
    cut += r.cut;
  }
  std::printf("bodies cleared by clusters under sampled truth: %d; bounds changed by the budget: %d\n", cleared, cut);
  EXPECT_GT(cleared, 0);
  EXPECT_GT(cut, 0);  // not vacuous: the budget ran out before some bodies
}

struct Scene : ::testing::Test {
  const Model& m = justin();
  SensedWorld w{m, {sensor("head", "head")}};
  Workspace ws{m};
  SensedWorkspace sws{w, ws};
  State state = moving_state(m, 0.3, 0.2, 0.1);
  // A point `gap` [m] out of the head body at the state, in the head sensor's frame.
  Vec3 near_head(double gap) {
    const auto X = frame_poses(m, state);
    const Body& head = m.bodies()[static_cast<std::size_t>(m.find_body("head"))];
    const Vec3 c = X[static_cast<std::size_t>(head.frame)] * head.shape.points[0];
    return X[static_cast<std::size_t>(m.find_frame("head"))].inverse() * (c + Vec3(0, 0, head.shape.radius + gap));
  }
};

TEST_F(Scene, NearPointStopsFarPointIsSafe) {
  SensedOptions o;
  o.now = 0.0;
  const std::vector<Vec3> far{Vec3(3, 0, 0)};
  // The robot's own point is dropped by the self filter, and counted.
  const std::vector<Vec3> own{near_head(-0.05), Vec3(3, 0, 0)};
  IngestReport rep = w.feed(0).ingest(own, state, 0.0);
  EXPECT_EQ(rep.stats.self_filtered, 1u);
  EXPECT_EQ(rep.stats.points_used, 1u);
  CycleResult r = run_cycle(m, state, ws, w, sws, {}, o);
  EXPECT_EQ(sws.result().error, SensedError::None);
  w.feed(0).ingest(far, state, 0.0);
  r = run_cycle(m, state, ws, w, sws, {}, o);
  EXPECT_EQ(sws.result().verdict, Verdict::Safe) << sws.result().min_distance;
  const std::vector<Vec3> near{near_head(0.04)};
  w.feed(0).ingest(near, state, 0.0);
  r = run_cycle(m, state, ws, w, sws, {}, o);
  EXPECT_EQ(r.verdict, Verdict::Stop);
  EXPECT_EQ(sws.result().verdict, Verdict::Stop);
  ASSERT_GE(sws.result().closest, 0);
  EXPECT_LE(sws.result().min_distance, m.safety_distance());
  // An empty cloud: nothing to hit.
  w.feed(0).ingest({}, state, 0.0);
  run_cycle(m, state, ws, w, sws, {}, o);
  EXPECT_EQ(sws.result().error, SensedError::None);
  EXPECT_TRUE(std::isinf(sws.result().min_distance));
}

TEST_F(Scene, FailSafe) {
  SensedOptions o;
  o.now = 1.0;
  // Nothing published yet.
  CycleResult r = run_cycle(m, state, ws, w, sws, {}, o);
  EXPECT_EQ(r.verdict, Verdict::Stop);
  EXPECT_EQ(sws.result().error, SensedError::NoSnapshot);
  EXPECT_NE(describe_error(m, w, sws.result()).find("head"), std::string::npos);
  // Too old, from the future, and an undefined clock.
  SensorSpec spec = sensor("head", "head");
  spec.max_age = 0.1;
  spec.obstacle_speed = 1.6;
  SensedWorld w2(m, {spec});
  SensedWorkspace sws2(w2, ws);
  const std::vector<Vec3> far{Vec3(3, 0, 0)};
  w2.feed(0).ingest(far, state, 0.0);
  o.now = 0.05;
  EXPECT_EQ(run_cycle(m, state, ws, w2, sws2, {}, o).verdict, Verdict::Safe) << describe_error(m, w2, sws2.result());
  o.now = 0.5;
  EXPECT_EQ(run_cycle(m, state, ws, w2, sws2, {}, o).verdict, Verdict::Stop);
  EXPECT_EQ(sws2.result().error, SensedError::Stale);
  o.now = -1.0;
  run_cycle(m, state, ws, w2, sws2, {}, o);
  EXPECT_EQ(sws2.result().error, SensedError::FromFuture);
  o.now = std::nan("");
  o.clock_s = [] { return std::numeric_limits<double>::quiet_NaN(); };
  EXPECT_EQ(run_cycle(m, state, ws, w2, sws2, {}, o).verdict, Verdict::Stop);
  EXPECT_EQ(sws2.result().error, SensedError::NonFinite);
  // Intervals with a moving obstacle and no horizon: STOP naming the input; a horizon fixes it.
  o = SensedOptions{};
  o.now = 0.05;
  const State posture = fig8_posture(m);
  EXPECT_EQ(run_cycle(m, posture, ws, w2, sws2, {}, o).verdict, Verdict::Stop);
  EXPECT_EQ(sws2.result().error, SensedError::NoStopTime);
  const std::string msg = describe_error(m, w2, sws2.result());
  EXPECT_NE(msg.find("joint '"), std::string::npos) << msg;
  EXPECT_NE(msg.find("horizon"), std::string::npos) << msg;
  o.horizon = 0.3;
  run_cycle(m, posture, ws, w2, sws2, {}, o);
  EXPECT_EQ(sws2.result().error, SensedError::None);
  EXPECT_EQ(sws2.result().stop_time, 0.3);
  // An invalid state stops before the sensed step.
  State bad = state;
  bad.inputs[0].velocity = std::nan("");
  EXPECT_EQ(run_cycle(m, bad, ws, w2, sws2, {}, o).verdict, Verdict::Stop);
  // A bad capture state is refused at ingest, naming the input; nothing is published.
  const std::uint64_t before = w2.feed(0).published();
  EXPECT_THROW(w2.feed(0).ingest(far, State{}, 0.0), Error);
  State nan_position = state;
  nan_position.inputs[0].position = std::nan("");
  const std::string msg2 = testing::error_of([&] { w2.feed(0).ingest(far, nan_position, 0.0); });
  EXPECT_NE(msg2.find(m.inputs()[0].name), std::string::npos) << msg2;
  EXPECT_THROW(w2.feed(0).ingest(far, state, std::nan("")), Error);
  EXPECT_EQ(w2.feed(0).published(), before);
}

TEST_F(Scene, BudgetedQueriesStayConservative) {
  Rng rng(5);
  const std::vector<Vec3> pts = scene_points(rng, m, state, w, 0, 400);
  w.feed(0).ingest(pts, state, 0.0);
  SensedOptions o;
  o.now = 0.0;
  run_cycle(m, state, ws, w, sws, {}, o);
  std::vector<double> exact;
  for (const SensedPair& p : sws.pairs()) exact.push_back(p.distance.distance);
  const double safety = m.safety_distance();
  for (const int max_exact : {0, 1, 4}) {
    o.max_exact = max_exact;
    run_cycle(m, state, ws, w, sws, {}, o);
    // At most the exact distance of the full volume, unless the coarse volume cleared the
    // body above the safety distance: that bound is of the true swept set, which the
    // Monte-Carlo tests check against sampled configurations.
    for (std::size_t k = 0; k < exact.size(); ++k) {
      const double d = sws.pairs()[k].distance.distance;
      EXPECT_TRUE(d <= exact[k] + 1e-12 || d > safety) << k << ": " << d << " against " << exact[k];
    }
  }
}

TEST_F(Scene, NoAllocationAndDeterministic) {
  Rng rng(3);
  const std::vector<Vec3> pts = scene_points(rng, m, state, w, 0, 2000);
  w.feed(0).ingest(pts, state, 0.0);
  SensedOptions o;
  o.now = 0.01;
  run_cycle(m, state, ws, w, sws, {}, o);  // warm-up
  State bad = state;
  bad.inputs[0].velocity = std::nan("");
  const long before = testing::allocations.load();
  for (int i = 0; i < 50; ++i) run_cycle(m, state, ws, w, sws, {}, o);
  SensedOptions budget = o;
  budget.max_exact = 2;
  budget.budget_us = 5;
  run_cycle(m, state, ws, w, sws, {}, budget);
  run_cycle(m, bad, ws, w, sws, {}, o);  // error paths allocate nothing either
  SensedOptions stale = o;
  stale.now = -1;
  run_cycle(m, state, ws, w, sws, {}, stale);
  EXPECT_EQ(testing::allocations.load() - before, 0);

  // A second, independent set-up gives bit-identical results.
  SensedWorld w2(m, {sensor("head", "head")});
  Workspace ws2(m);
  SensedWorkspace sws2(w2, ws2);
  w2.feed(0).ingest(pts, state, 0.0);
  run_cycle(m, state, ws, w, sws, {}, o);
  run_cycle(m, state, ws2, w2, sws2, {}, o);
  ASSERT_EQ(sws.pairs().size(), sws2.pairs().size());
  for (std::size_t k = 0; k < sws.pairs().size(); ++k) {
    const CloudDistance& a = sws.pairs()[k].distance;
    const CloudDistance& b = sws2.pairs()[k].distance;
    EXPECT_EQ(std::memcmp(&a.distance, &b.distance, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(a.witness_body.data(), b.witness_body.data(), 3 * sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(a.witness_cloud.data(), b.witness_cloud.data(), 3 * sizeof(double)), 0);
    EXPECT_EQ(a.cell, b.cell);
  }

  // Verdict mode, with clusters clearing the bodies far from a cloud near three of them.
  const std::vector<Vec3> few = scene_points(rng, m, state, w, 0, 2000, 3);
  w.feed(0).ingest(few, state, 0.0);
  w2.feed(0).ingest(few, state, 0.0);
  CycleOptions verdict;
  verdict.refine_below = m.safety_distance();
  run_cycle(m, state, ws, w, sws, verdict, o);  // warm-up
  const long start = testing::allocations.load();
  for (int i = 0; i < 50; ++i) run_cycle(m, state, ws, w, sws, verdict, o);
  EXPECT_EQ(testing::allocations.load() - start, 0);
  EXPECT_GT(sws.result().cluster_cleared, 0);
  run_cycle(m, state, ws2, w2, sws2, verdict, o);
  for (std::size_t k = 0; k < sws.pairs().size(); ++k)
    EXPECT_EQ(std::memcmp(&sws.pairs()[k].distance.distance, &sws2.pairs()[k].distance.distance, sizeof(double)), 0);
}

TEST_F(Scene, WriterThreadBesideTheCycle) {
  Rng rng(9);
  const std::vector<Vec3> pts = scene_points(rng, m, state, w, 0, 300);
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (int i = 0; i < 40; ++i) w.feed(0).ingest(pts, state, 0.001 * i);
    done = true;
  });
  SensedOptions o;
  o.now = 1.0;
  int cycles = 0;
  while (!done || cycles < 5) {
    run_cycle(m, state, ws, w, sws, {}, o);
    const SensedError e = sws.result().error;
    EXPECT_TRUE(e == SensedError::None || e == SensedError::NoSnapshot);
    ++cycles;
  }
  writer.join();
  run_cycle(m, state, ws, w, sws, {}, o);
  EXPECT_EQ(sws.result().error, SensedError::None);
  EXPECT_EQ(sws.snapshot(0)->capture_time, 0.001 * 39);
}

}  // namespace
}  // namespace kinsweep
