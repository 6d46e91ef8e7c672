#include "support/random_state.hpp"

#include <algorithm>
#include <cmath>

namespace kinsweep::testing {
namespace {

// The coordinate a posture gives a 1-DOF input: its interval's midpoint or position.
double coordinate(const InputState& x) {
  switch (x.mode) {
    case InputState::Mode::Interval: return 0.5 * (x.interval.lo + x.interval.hi);
    case InputState::Mode::PositionVelocity: return x.position;
    default: return 0.0;
  }
}

}  // namespace

State random_state(Rng& rng, const Model& model, const State* posture) {
  State s = State::null(model);
  const bool near = rng() % 2;
  for (std::size_t i = 0; i < s.inputs.size(); ++i) {
    const Input& input = model.inputs()[i];
    const InputState base = posture ? posture->inputs[i] : InputState{};
    InputState& x = s.inputs[i];
    const int pick = static_cast<int>(rng() % 3);
    if (input.kind == InputKind::OneDof) {
      const Interval limits = input.limits.value_or(Interval{-M_PI, M_PI});
      const double c = coordinate(base);
      const Interval range = near ? Interval{std::clamp(c - 0.03, limits.lo, limits.hi),
                                             std::clamp(c + 0.03, limits.lo, limits.hi)}
                                  : limits;
      const double max_width = near ? 0.03 : 0.3, max_velocity = near ? 0.2 : 2.0;
      if (pick == 0 && !near) continue;  // Null
      if (pick == 1 || (pick == 0 && near)) {
        x.mode = InputState::Mode::Interval;
        const double lo = uniform(rng, range.lo, range.hi);
        x.interval = {lo, std::min(limits.hi, lo + ((rng() % 4 == 0) ? 0.0 : uniform(rng, 0, max_width)))};
      } else {
        x.mode = InputState::Mode::PositionVelocity;
        x.position = uniform(rng, range.lo, range.hi);
        x.velocity = uniform(rng, -max_velocity, max_velocity);
      }
      continue;
    }
    x.mode = InputState::Mode::Pose;
    const bool floating = input.kind == InputKind::Floating;
    const double reach = near ? 0.05 : 2.0, turn = near ? 0.05 : M_PI, scale = near ? 0.2 : 1.0;
    const Vec3 xyz0 = near ? base.xyz : Vec3::Zero(), rpy0 = near ? base.rpy : Vec3::Zero();
    x.xyz = xyz0 + Vec3(uniform(rng, -reach, reach), uniform(rng, -reach, reach),
                        floating ? uniform(rng, -reach, reach) : 0.0);
    x.rpy = rpy0 + Vec3(0, 0, uniform(rng, -turn, turn));
    x.position_error = uniform(rng, 0, 0.05 * scale);
    x.angle_error = uniform(rng, 0, 0.05 * scale);
    if (pick == 0) {
      x.from_velocity = true;
      x.linear_velocity = uniform(rng, -scale, scale);
      x.angular_velocity = uniform(rng, -scale, scale);
    } else {
      const double s0 = uniform(rng, -0.3, 0.3) * scale, a0 = uniform(rng, -0.3, 0.3) * scale;
      x.s = {s0, s0 + uniform(rng, 0, 0.2) * scale};
      x.alpha = {a0, a0 + uniform(rng, 0, 0.2) * scale};
    }
    const double phi = uniform(rng, -M_PI, M_PI);
    x.phi = {phi, phi + ((rng() % 2) ? 0.0 : uniform(rng, 0, 0.5))};
    // Sideways travel only where the vehicle's operation sweeps it (the cycle refuses it
    // elsewhere); drawn anyway, so the draws after it stay as they were.
    x.phi = swept_travel(model, input, x.phi);
  }
  return s;
}

Interval swept_travel(const Model& model, const Input& input, const Interval& phi) {
  for (const JointIndex v : input.joints)
    if (model.joint(v).kind == JointKind::Vehicle && !model.joint(v).op->covers_travel(phi)) return {0.0, 0.0};
  return phi;
}

}  // namespace kinsweep::testing
