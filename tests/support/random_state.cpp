#include "support/random_state.hpp"

#include <algorithm>
#include <cmath>

namespace kinsweep::testing {

State random_state(Rng& rng, const Model& model) {
  State s = State::null(model);
  // Half the states stay near the null configuration, where robots are usually clear of
  // themselves, so that safe verdicts are common too.
  const bool near_null = rng() % 2;
  for (std::size_t i = 0; i < s.inputs.size(); ++i) {
    const Input& input = model.inputs()[i];
    InputState& x = s.inputs[i];
    const int pick = static_cast<int>(rng() % 3);
    if (input.kind == InputKind::OneDof) {
      Interval range = input.limits.value_or(Interval{-M_PI, M_PI});
      if (near_null) range = {std::clamp(-0.3, range.lo, range.hi), std::clamp(0.3, range.lo, range.hi)};
      if (pick == 0) continue;  // Null
      if (pick == 1) {
        x.mode = InputState::Mode::Interval;
        const double lo = uniform(rng, range.lo, range.hi);
        x.interval = {lo, std::min(range.hi, lo + ((rng() % 4 == 0) ? 0.0 : uniform(rng, 0, 0.3)))};
      } else {
        x.mode = InputState::Mode::PositionVelocity;
        x.position = uniform(rng, range.lo, range.hi);
        x.velocity = uniform(rng, -2, 2);
      }
      continue;
    }
    x.mode = InputState::Mode::Pose;
    const bool floating = input.kind == InputKind::Floating;
    const double reach = near_null ? 0.2 : 2.0;
    x.xyz = Vec3(uniform(rng, -reach, reach), uniform(rng, -reach, reach), floating ? uniform(rng, -1, 1) : 0.0);
    x.rpy = Vec3(0, 0, near_null ? uniform(rng, -0.3, 0.3) : uniform(rng, -M_PI, M_PI));
    x.position_error = uniform(rng, 0, 0.05);
    x.angle_error = uniform(rng, 0, 0.05);
    if (pick == 0) {
      x.from_velocity = true;
      x.linear_velocity = uniform(rng, -1, 1);
      x.angular_velocity = uniform(rng, -1, 1);
    } else {
      const double s0 = uniform(rng, -0.3, 0.3), a0 = uniform(rng, -0.3, 0.3);
      x.s = {s0, s0 + uniform(rng, 0, 0.2)};
      x.alpha = {a0, a0 + uniform(rng, 0, 0.2)};
    }
    const double phi = uniform(rng, -M_PI, M_PI);
    x.phi = {phi, phi + ((rng() % 2) ? 0.0 : uniform(rng, 0, 0.5))};
  }
  return s;
}

}  // namespace kinsweep::testing
