// Speed scaling by certified bisection. Only λ that a full cycle certified is ever
// returned, so the answer is safe whatever the shape of the verdict over λ (it need not
// be monotone: the braking interval's far end grows with λ while its near end shrinks,
// and the SSCH bounds are not monotone either). Proof and cost: docs/speed-scaling.md.
#include "kinsweep/monitor/speed_scaling.hpp"

#include <algorithm>
#include <chrono>

namespace kinsweep {

SpeedScalingWorkspace::SpeedScalingWorkspace(const Model& model) : scaled_(State::null(model)) {}

void scale_state(const State& state, double scale, State& out) {
  out.inputs.resize(state.inputs.size());
  for (std::size_t i = 0; i < state.inputs.size(); ++i) {
    const InputState& s = state.inputs[i];
    InputState& o = out.inputs[i];
    o = s;
    if (s.mode == InputState::Mode::PositionVelocity) o.velocity = scale * s.velocity;
    if (s.mode == InputState::Mode::Pose && s.from_velocity) {
      o.linear_velocity = scale * s.linear_velocity;
      o.angular_velocity = scale * s.angular_velocity;
    }
  }
}

namespace {

// True when some velocity scale_state scales is not zero (NaN counts: its cycle fails).
bool has_velocity(const State& state) {
  for (const InputState& s : state.inputs) {
    if (s.mode == InputState::Mode::PositionVelocity && s.velocity != 0.0) return true;
    if (s.mode == InputState::Mode::Pose && s.from_velocity && (s.linear_velocity != 0.0 || s.angular_velocity != 0.0))
      return true;
  }
  return false;
}

}  // namespace

SpeedScalingResult speed_scale(const Model& model, const State& state, Workspace& ws, SpeedScalingWorkspace& sws,
                               const SpeedScalingOptions& options) {
  SpeedScalingResult r;
  if (state.inputs.size() != sws.scaled_.inputs.size() || state.inputs.size() != model.inputs().size()) {
    r.error = r.cycle.error = StateError::WrongSize;  // scaling would allocate; the cycle refuses it anyway
    sws.warm_scale_ = 0.0;
    return r;
  }
  const auto now_us = [&options]() {
    if (options.clock_us) return options.clock_us();
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now().time_since_epoch()).count();
  };
  const double start_us = options.budget_us > 0 ? now_us() : 0.0;
  double last_us = start_us, longest_us = 0.0;  // the clock's last read; the longest cycle so far
  const int max_cycles = std::max(1, options.max_cycles);
  const bool scalable = has_velocity(state);
  CycleOptions cycle = options.cycle;  // a plain copy: no allocation
  cycle.verdict_only = cycle.verdict_only || options.verdict_only;

  bool found = false;              // some λ certified: r.scale, r.cycle
  double smallest = 2.0;           // smallest λ evaluated, and its cycle while none is certified
  double lo = 0.0, hi = 1.0;       // largest certified λ (0: none yet) and smallest uncertified above it
  bool invalid = false;
  // Whether another cycle fits in the budget: the time spent plus the longest cycle so far
  // (the span between two reads, each taken just before a cycle), so that the query ends
  // within budget_us unless a cycle takes longer than every one before it.
  const auto fits = [&] {
    if (!(options.budget_us > 0) || r.cycles == 0) return true;  // 0 or NaN: no budget, as start_us
    const double now = now_us();
    longest_us = std::max(longest_us, now - last_us);
    last_us = now;
    return now - start_us + longest_us <= options.budget_us;
  };
  // One cycle at λ; false when no budget was left for it.
  const auto evaluate = [&](double scale) {
    if (r.cycles >= max_cycles || !fits()) {
      r.out_of_budget = true;
      return false;
    }
    scale_state(state, scale, sws.scaled_);
    const CycleResult c = run_cycle(model, sws.scaled_, ws, cycle);
    ++r.cycles;
    r.workspace_scale = scale;
    if (c.error != StateError::None) {
      invalid = true;
      r.cycle = c;
      r.error = c.error;
      r.error_input = c.error_input;
    } else if (c.verdict == Verdict::Safe) {
      if (!found || scale > r.scale) r.scale = scale, r.cycle = c;
      found = true;
      lo = std::max(lo, scale);
    } else {
      if (scale > lo) hi = std::min(hi, scale);
      if (!found && scale < smallest) smallest = scale, r.cycle = c;
    }
    return true;
  };
  const auto bracketed = [&] { return hi - lo <= options.tolerance; };  // false for NaN: halve on

  evaluate(1.0);
  bool zero_done = false;  // λ = 0 evaluated
  if (!invalid && !found && scalable) {
    // One cycle stays kept for λ = 0 while nothing is certified.
    const auto room = [&] { return found ? r.cycles < max_cycles : r.cycles < max_cycles - 1; };
    // Warm start: the last query's λ (λ = 1 was just evaluated), then its neighbour above
    // when it held. When it failed, halving from it comes next (its neighbour below only
    // when it was 1): under a time budget a certified λ first, then the edge.
    const double warm = sws.warm_scale_, step = 2.0 * std::max(options.tolerance, 0.0);
    if (warm > 0.0 && warm <= 1.0 && room()) {
      if (warm < 1.0) evaluate(warm);
      const double next = found ? warm + step : warm - step;
      if (!invalid && (found || warm == 1.0) && next > lo && next < hi && !bracketed() && room()) evaluate(next);
    }
    while (!invalid && !bracketed() && room())
      if (!evaluate(lo + 0.5 * (hi - lo))) break;
    if (!invalid && !found) zero_done = evaluate(0.0);
  }
  // Complete: an invalid state, λ = 1, a state without velocity, a bracket within the
  // tolerance, or nothing certified down to λ = 0.
  r.out_of_budget = !(invalid || r.scale == 1.0 || !scalable || (found ? bracketed() : zero_done));
  if (invalid || !found) {
    r.verdict = Verdict::Stop;
    r.scale = 0.0;
    sws.warm_scale_ = 0.0;
    return r;
  }
  r.verdict = Verdict::Safe;
  sws.warm_scale_ = r.scale;
  return r;
}

}  // namespace kinsweep
