// Random states in normal operation, for the soak and thread-safety tests.
#pragma once

#include "kinsweep/monitor/state.hpp"
#include "kinsweep/tree/model.hpp"
#include "support/sampling.hpp"

namespace kinsweep::testing {

/// A valid state: each 1-DOF input at Null, an interval of width <= 0.3 within its
/// limits ([-π, π] without), or a position within its limits with a velocity of
/// <= 2 units/s; each pose within a few metres, small errors, and a braking motion from
/// s/alpha intervals or from a velocity of <= 1 m/s, 1 rad/s. In half the states the
/// coordinates stay near the null configuration (1-DOF within ±0.3, poses within 0.2 m
/// and 0.3 rad).
State random_state(Rng& rng, const Model& model);

}  // namespace kinsweep::testing
