// Random states in normal operation, for the soak and thread-safety tests.
#pragma once

#include "kinsweep/monitor/state.hpp"
#include "kinsweep/tree/model.hpp"
#include "support/sampling.hpp"

namespace kinsweep::testing {

/// A valid state. Half the states range widely: each 1-DOF input at Null, an interval
/// of width <= 0.3 within its limits ([-π, π] without), or a position within its
/// limits with a velocity of <= 2 units/s; poses within 2 m, errors <= 0.05, braking
/// from s/alpha intervals or from <= 1 m/s, 1 rad/s. The other half stay close to
/// `posture` (the null state when null): 1-DOF coordinates within ±0.03 of it
/// (intervals of width <= 0.03, velocities <= 0.2), poses within 5 cm and 0.05 rad
/// with small errors and braking motions, so that safe verdicts are common too.
State random_state(Rng& rng, const Model& model, const State* posture = nullptr);

/// phi where every vehicle joint of `input` covers travel in it, else [0, 0]: the random
/// states give sideways travel only where it is swept (the cycle refuses it elsewhere).
Interval swept_travel(const Model& model, const Input& input, const Interval& phi);

}  // namespace kinsweep::testing
