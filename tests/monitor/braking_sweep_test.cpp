// Scene C of the paper's video, simulated: joints brake from measured positions and
// velocities (constant velocity through the latency, then at least the worst-case
// deceleration to standstill, within the measurement uncertainties). Every simulated
// configuration must lie in the computed intervals, and every body in its swept volume.
#include <gtest/gtest.h>

#include <cmath>

#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "support/sampling.hpp"
#include "support/scale.hpp"

namespace kinsweep {
namespace {

using namespace kinsweep::testing;

// Position of one braking motion at time t after the measurement.
double braking_position(double q0, double v0, double latency, double decel, double t) {
  if (t <= latency) return q0 + v0 * t;
  const double q1 = q0 + v0 * latency;
  const double t_stop = std::abs(v0) / decel;
  const double tb = std::min(t - latency, t_stop);
  return q1 + v0 * tb - std::copysign(0.5 * decel * tb * tb, v0);
}

// Measured shares (full sample counts): of the body points within 1 cm of their volume's
// boundary, and of the weak-brake configurations that leave the intervals. The guards
// ask for half of each.
constexpr double kNearShare = 0.207;
constexpr double kWeakOutsideShare = 1.0;

TEST(BrakingSweep, SimulatedBrakingStaysInsideEveryVolume) {
  const std::string data = KINSWEEP_TEST_DATA;
  LoadOptions options;
  options.urdf.revolute_braking = {.latency = 0.02, .deceleration = 6.0, .safety_factor = 2.0,
                                   .position_uncertainty = 0.002, .velocity_uncertainty = 0.05};
  options.urdf.prismatic_braking = {.latency = 0.02, .deceleration = 0.5, .safety_factor = 2.0,
                                    .position_uncertainty = 0.0005, .velocity_uncertainty = 0.01};
  const Model model = load_model(data + "/panda/panda_primitives.urdf", options);
  Workspace ws(model, WorkspaceOptions{.volumes = VolumeSet::Every});  // every root volume is checked
  Rng rng(2026);
  long configurations = 0, point_checks = 0, near = 0, weak = 0, weak_outside = 0;
  const int per_trial = scaled(40, 4);  // configurations per braking state; KINSWEEP_TEST_SCALE
  constexpr int kTrials = 25;
  for (int trial = 0; trial < kTrials; ++trial) {
    State state = State::null(model);
    for (std::size_t i = 0; i < model.inputs().size(); ++i) {
      const Input& in = model.inputs()[i];
      const Interval lim = in.limits.value_or(Interval{-2, 2});
      InputState& s = state.inputs[i];
      s.mode = InputState::Mode::PositionVelocity;
      s.position = uniform(rng, lim.lo + 0.3 * lim.width(), lim.hi - 0.3 * lim.width());
      s.velocity = uniform(rng, -1.5, 1.5) * (in.limits && in.limits->width() < 0.1 ? 0.05 : 1.0);
    }
    ASSERT_EQ(run_cycle(model, state, ws).error, StateError::None);
    const auto joints = model.joints();
    for (int k = 0; k < per_trial; ++k) {
      // One simulated braking configuration: every input brakes from a true state within
      // its uncertainty, with a deceleration at least the assumed one, seen at time t.
      std::vector<double> x(model.inputs().size());
      for (std::size_t i = 0; i < model.inputs().size(); ++i) {
        const JointBraking& b = model.inputs()[i].braking;
        const InputState& s = state.inputs[i];
        const auto edge = [&](double u) { return (rng() % 3 == 0) ? ((rng() % 2) ? u : -u) : uniform(rng, -u, u); };
        const double q0 = s.position + edge(b.position_uncertainty);
        const double v0 = s.velocity + edge(b.velocity_uncertainty);
        // Every 4th configuration brakes weaker than assumed (a third of the deceleration):
        // the negative control, whose positions must leave the intervals.
        const double decel = b.deceleration / b.safety_factor * (k % 4 == 3 ? 1.0 / 3.0 : (rng() % 2) ? 1.0 : uniform(rng, 1, 3));
        const double t = uniform(rng, 0, b.latency + std::abs(v0) / decel + 0.01);
        x[i] = braking_position(q0, v0, b.latency, decel, t);
        if (model.inputs()[i].limits) x[i] = std::clamp(x[i], model.inputs()[i].limits->lo, model.inputs()[i].limits->hi);
      }
      std::vector<Isometry> config(joints.size(), Isometry::Identity());
      if (k % 4 == 3) {
        ++weak;
        bool outside = false;
        for (std::size_t j = 0; j < joints.size(); ++j) {
          if (joints[j].input < 0) continue;
          const double q = joints[j].multiplier * x[static_cast<std::size_t>(joints[j].input)] + joints[j].offset;
          outside |= q < ws.motions()[j].q.lo - 1e-12 || q > ws.motions()[j].q.hi + 1e-12;
        }
        weak_outside += outside;
        continue;
      }
      for (std::size_t j = 0; j < joints.size(); ++j) {
        if (joints[j].input < 0) continue;
        const double q = joints[j].multiplier * x[static_cast<std::size_t>(joints[j].input)] + joints[j].offset;
        const Interval& allowed = ws.motions()[j].q;
        ASSERT_GE(q, allowed.lo - 1e-12) << joints[j].name;
        ASSERT_LE(q, allowed.hi + 1e-12) << joints[j].name;
        if (joints[j].kind == JointKind::Revolute) config[j].linear() = Eigen::AngleAxisd(q, joints[j].axis).toRotationMatrix();
        if (joints[j].kind == JointKind::Prismatic) config[j].translation() = q * joints[j].axis;
      }
      ++configurations;
      for (const BodyIndex b : indices<BodyIndex>(model.bodies().size())) {
        const auto path = model.body_path(b);
        const int level = static_cast<int>(path.size()) - 1;
        const SschView v = ws.volume(b, level);
        const Vec3 p = forward(model, path, level, config, sample_body_point(rng, model.bodies()[b].shape));
        const double excess = reference_point_hull_distance(v.points, p).distance - v.radius;
        ASSERT_LE(excess, 1e-9) << model.bodies()[b].name;
        near += excess > -0.01;  // within 1 cm of the volume's boundary
        ++point_checks;
      }
    }
  }
  std::printf("simulated braking: %ld configurations, %ld body points inside their root volumes, %.1f %% within "
              "1 cm of the boundary; weaker brakes left the intervals in %ld of %ld configurations\n",
              configurations, point_checks, 100.0 * double(near) / double(point_checks), weak_outside, weak);
  // Not vacuous: every configuration was checked, points reach the boundary, and brakes a
  // third as strong as assumed leave the intervals (the check can fail).
  EXPECT_EQ(configurations + weak, long(kTrials) * per_trial);
  EXPECT_GE(configurations, 2 * weak);
  EXPECT_GE(point_checks, configurations * long(model.bodies().size()));
  EXPECT_GE(double(near), 0.5 * kNearShare * double(point_checks));
  EXPECT_GE(double(weak_outside), 0.5 * kWeakOutsideShare * double(weak));
}

}  // namespace
}  // namespace kinsweep
