// Speed scaling by certified bisection. Only λ that every pair was certified at (by a
// cycle, or alone on a ramp at least as large) is ever returned, so the answer is safe
// whatever the shape of the verdict over λ (it need not be monotone: the braking
// interval's far end grows with λ while its near end shrinks, and the SSCH bounds are not
// monotone either; only the ramp's motion sets are nested). Proof and cost:
// docs/speed-scaling.md.
#include "kinsweep/monitor/speed_scaling.hpp"

#include <algorithm>
#include <chrono>
#include <limits>

#include "kinsweep/monitor/subdivision.hpp"

namespace kinsweep {

SpeedScalingWorkspace::SpeedScalingWorkspace(const Model& model)
    : scaled_(State::null(model)), certified_(model.pairs().size(), -1.0), bound_(model.pairs().size(), 0.0) {}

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
  if (state.inputs.size() != sws.scaled_.inputs.size() || state.inputs.size() != model.inputs().size() ||
      sws.certified_.size() != model.pairs().size()) {
    r.error = r.cycle.error = StateError::WrongSize;  // scaling would allocate; the cycle refuses it anyway
    sws.warm_scale_ = 0.0;
    return r;
  }
  const auto now_us = [&options]() {
    if (options.clock_us) return options.clock_us();
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now().time_since_epoch()).count();
  };
  const double start_us = options.budget_us > 0 ? now_us() : 0.0;
  double last_us = start_us;  // the clock's last read
  // The longest full cycle and the longest pair-check λ so far: the next λ starts only
  // when the longest of its own kind fits.
  double longest_us[2] = {0.0, 0.0};
  int last_kind = 0;
  const int max_cycles = std::max(1, options.max_cycles);
  const bool scalable = has_velocity(state);
  CycleOptions cycle = options.cycle;  // a plain copy: no allocation
  cycle.verdict_only = cycle.verdict_only || options.verdict_only;
  const double safety = model.safety_distance();
  const auto pairs = model.pairs();
  // Pair checks sweep the pair's chains with the subdivision's buffers.
  const bool ramp = options.ramp && ws.subdivision().max_boxes > 0 && !pairs.empty();
  std::fill(sws.certified_.begin(), sws.certified_.end(), -1.0);
  double swept_ramp = -1.0;  // λ of the last full ramp cycle (the lifted volumes ws holds); < 0: none
  PairIndex failed;          // the pair that stopped the last ramp λ: checked first at the next
  double failed_bound = 0.0;

  bool found = false;              // some λ certified: r.scale, r.cycle
  double smallest = 2.0;           // smallest λ evaluated, and its cycle while none is certified
  double lo = 0.0, hi = 1.0;       // largest certified λ (0: none yet) and smallest uncertified above it
  bool invalid = false;
  // Whether a λ of this kind (0: full cycle, 1: pair checks) fits in the budget: the time
  // spent plus the longest of that kind so far (the span between two reads, each taken
  // just before a λ), so that the query ends within budget_us unless a λ takes longer
  // than every one of its kind before it.
  const auto fits = [&](int kind) {
    if (!(options.budget_us > 0) || r.cycles == 0) return true;  // 0 or NaN: no budget, as start_us
    const double now = now_us();
    longest_us[last_kind] = std::max(longest_us[last_kind], now - last_us);
    last_us = now;
    last_kind = kind;
    return now - start_us + longest_us[kind] <= options.budget_us;
  };
  // The least certified bound that holds at λ (every pair certified at λ or above).
  const auto certified_result = [&] {
    CycleResult c;
    c.verdict = Verdict::Safe;
    c.min_distance = std::numeric_limits<double>::infinity();
    for (const PairIndex p : indices<PairIndex>(pairs.size())) {
      if (sws.bound_[p.index()] < c.min_distance || c.closest_pair < 0) {
        c.min_distance = sws.bound_[p.index()];
        c.closest_pair = p;
      }
    }
    c.pairs_bounded = static_cast<int>(pairs.size());
    return c;
  };
  // The outcome of one λ.
  const auto record = [&](double scale, const CycleResult& c, bool on_ramp) {
    if (c.error != StateError::None) {
      invalid = true;
      r.cycle = c;
      r.error = c.error;
      r.error_input = c.error_input;
    } else if (c.verdict == Verdict::Safe) {
      if (!found || scale > r.scale) r.scale = scale, r.cycle = c, r.ramp = on_ramp;
      found = true;
      lo = std::max(lo, scale);
    } else {
      if (scale > lo) hi = std::min(hi, scale);
      if (!found && scale < smallest) smallest = scale, r.cycle = c;
    }
  };
  // A full cycle's verdict; on the ramp, the pairs it certifies are kept.
  const auto full_cycle = [&](double scale, bool on_ramp) {
    CycleResult c;
    if (on_ramp) {
      c.error = compute_ramp_motions(model, state, scale, ws, &c.error_input);
      if (c.error != StateError::None) return c;
      sweep(model, ws);
      c = update_distances(model, ws, cycle);
      swept_ramp = scale;
      const auto results = ws.pairs();
      double least = std::numeric_limits<double>::infinity();
      for (const PairIndex p : indices<PairIndex>(pairs.size())) {
        const double b = results[p].distance.lower_bound;
        if (b > safety) {
          if (scale > sws.certified_[p.index()]) sws.certified_[p.index()] = scale, sws.bound_[p.index()] = b;
        } else if (!(b >= least)) {  // NaN first
          least = b;
          failed = p;
        }
      }
    } else {
      scale_state(state, scale, sws.scaled_);
      c = run_cycle(model, sws.scaled_, ws, cycle);
    }
    ++r.full_cycles;
    r.workspace_scale = scale;
    return c;
  };
  // The pairs no ramp at or above λ certified, each alone, the last one that stopped
  // first: Safe when every one is certified, Stop at the first that is not. On the ramp
  // the pairs it certifies are kept; `plain` judges scale_state(λ) instead (λ = 1 after
  // its ramp stopped), which a ramp certificate at λ covers but which certifies no ramp.
  const auto pair_checks = [&](double scale, bool plain) {
    CycleResult c;
    if (plain) {
      scale_state(state, scale, sws.scaled_);
      c.error = compute_motions(model, sws.scaled_, ws, &c.error_input);
    } else {
      c.error = compute_ramp_motions(model, state, scale, ws, &c.error_input);
    }
    if (c.error != StateError::None) return c;
    SubdivisionOptions sub = cycle.subdivision;
    const bool splitting = sub.max_boxes > 0;
    sub.max_boxes = std::max(sub.max_boxes, 1);
    // The lifted obstacles ws holds are of the last full ramp cycle: they cover this λ only below it.
    sub.lifted_frame = sub.lifted_frame && scale <= swept_ramp;
    sub.lifted_root = sub.lifted_frame;
    int splits_left = !splitting ? 0
                      : sub.max_boxes_per_cycle < 0 ? std::numeric_limits<int>::max() - 1
                                                    : sub.max_boxes_per_cycle;
    const double deadline = cycle.budget_us > 0 ? now_us() + cycle.budget_us : std::numeric_limits<double>::infinity();
    const auto check = [&](PairIndex p) {
      ++r.pair_checks;
      const SubdivisionResult s =
          subdivide_pair(model, ws, p, safety, sub, 1 + splits_left, deadline, options.clock_us);
      if (s.boxes > 1) splits_left -= s.boxes - 1;
      if (s.boxes > 0 && s.certified) {
        // A plain check's bound holds at λ alone: kept for the result, not as a certificate.
        if (!plain) sws.certified_[p.index()] = scale;
        sws.bound_[p.index()] = s.lower_bound;
        return true;
      }
      failed = p;
      failed_bound = s.lower_bound;
      return false;
    };
    c.verdict = Verdict::Safe;
    const PairIndex first = failed;
    if (first.is_valid() && sws.certified_[first.index()] < scale && !check(first)) c.verdict = Verdict::Stop;
    for (PairIndex p(0); p < static_cast<int>(pairs.size()) && c.verdict == Verdict::Safe; ++p)
      if (p != first && sws.certified_[p.index()] < scale && !check(p)) c.verdict = Verdict::Stop;
    if (c.verdict == Verdict::Safe) return certified_result();
    CycleResult stop;  // the pair that stops, and its bound
    stop.closest_pair = failed;
    stop.min_distance = failed_bound;
    stop.pairs_bounded = 1;
    return stop;
  };
  const auto uncertified = [&](double scale) {
    int n = 0;
    for (const double c : sws.certified_) n += c < scale;
    return n;
  };
  // One λ (on the ramp after the first); false when no budget was left for it.
  const auto evaluate = [&](double scale) {
    const bool on_ramp = ramp && r.cycles > 0;
    const bool alone = on_ramp && swept_ramp >= 0.0 && uncertified(scale) <= options.pair_checks;
    if (r.cycles >= max_cycles || !fits(alone ? 1 : 0)) {
      r.out_of_budget = true;
      return false;
    }
    const CycleResult c = alone ? pair_checks(scale, false) : full_cycle(scale, on_ramp);
    ++r.cycles;
    record(scale, c, on_ramp);
    return true;
  };
  const auto bracketed = [&] { return hi - lo <= options.tolerance; };  // false for NaN: halve on

  // λ = 1: on the ramp when ramp, a full cycle either way.
  if (ramp) {
    if (r.cycles < max_cycles) {
      const CycleResult c = full_cycle(1.0, true);
      ++r.cycles;
      record(1.0, c, true);
    }
    // The ramp at 1 also holds the drift back under velocity noise, which full speed may
    // rule out (docs/speed-scaling.md): λ = 1 itself, from the pairs the ramp left, when
    // few are left. Part of λ = 1's evaluation.
    if (!invalid && !found && scalable && uncertified(1.0) <= options.pair_checks && fits(1))
      record(1.0, pair_checks(1.0, true), false);
  } else {
    evaluate(1.0);
  }
  bool zero_done = false;  // λ = 0 evaluated
  if (!invalid && !found && scalable) {
    // One cycle stays kept for λ = 0 while nothing is certified.
    const auto room = [&] { return found ? r.cycles < max_cycles : r.cycles < max_cycles - 1; };
    // Warm start: the last query's λ (λ = 1 was just evaluated), then its neighbour above
    // when it held. When it failed, halving from it comes next (its neighbour below only
    // when it was 1): under a time budget a certified λ first, then the edge.
    const double warm = sws.warm_scale_, step = 2.0 * std::max(options.tolerance, 0.0);
    if (ramp && warm > 0.0 && warm < 1.0 && room()) {
      // On the ramp from above: the neighbour's certificates hold for the warm start, which
      // then checks only the pairs the neighbour left.
      const double next = warm + step;
      if (next < hi && !bracketed()) evaluate(next);
      if (!invalid && !found && warm > lo && warm < hi && !bracketed() && room()) evaluate(warm);
    } else if (warm > 0.0 && warm <= 1.0 && room()) {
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
