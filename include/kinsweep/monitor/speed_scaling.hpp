// Speed scaling: the largest fraction λ ∈ [0, 1] of the commanded velocity from which
// braking is certified safe, for a controller that slows down instead of stopping
// (speed and separation monitoring). Each λ is judged by the cycle's sweep and pair
// distances on its ramp, braking from every fraction of λ at once (compute_ramp_motions),
// so that pairs certified at a larger λ are not checked again; or, with the ramp off, by
// a full cycle on the state with every velocity scaled by λ. Proof, worst-case cost and
// use: docs/speed-scaling.md.
#pragma once

#include <vector>

#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/monitor/state.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/monitor/workspace.hpp"

namespace kinsweep {

struct SpeedScalingOptions {
  /// Most cycles evaluated by one query (values below 1 count as 1). The default is the
  /// cold worst case of the default tolerance: λ = 1, six halvings, and λ = 0.
  int max_cycles = 8;
  /// The search stops once the certified λ and the smallest uncertified λ above it are
  /// at most this far apart. NaN or <= 0: halve until max_cycles.
  double tolerance = 1.0 / 64.0;
  /// Wall-clock budget of the whole query [µs]; <= 0 or NaN: none. The clock is read before each
  /// cycle after the first, and a cycle starts only when the time spent plus the longest
  /// cycle of this query so far fits: the query overruns the budget only by what one cycle
  /// takes beyond every cycle before it (the first always runs). Which λ is returned then
  /// depends on timing (it stays certified); use max_cycles for deterministic work.
  double budget_us = 0.0;
  /// The clock the budget is read from [µs, any origin]; null: std::chrono::steady_clock.
  double (*clock_us)() = nullptr;
  /// Options of every cycle evaluated (budget, refinement, subdivision).
  CycleOptions cycle = {};
  /// Every cycle of the search runs with CycleOptions::verdict_only: the search reads only
  /// verdicts, and a cycle that stops ends at the first pair that settles it. The verdicts
  /// (so every λ evaluated and returned) are the same; `ws` then holds a STOP cycle's pair
  /// table only as far as it went. false: cycle.verdict_only as given.
  bool verdict_only = true;
  /// After λ = 1, judge every λ by the ramp: braking from every fraction of λ·q̇ at once
  /// (compute_ramp_motions()). Its motion sets grow with λ, so a pair certified at one λ
  /// stays certified at every smaller one, and later λ check only the pairs not yet
  /// certified, each alone (subdivide_pair()). The λ returned then holds for every slower
  /// speed as well. Needs a workspace with subdivision buffers
  /// (WorkspaceOptions::subdivision_boxes > 0); without, or false: every λ is a full cycle.
  bool ramp = true;
  /// A ramp λ with at most this many pairs not yet certified checks them alone; with more,
  /// it runs a full cycle, which certifies all pairs it clears at once.
  int pair_checks = 16;
};

struct SpeedScalingResult {
  /// Safe: `scale` was certified by a cycle. Stop: no λ evaluated was certified, or the
  /// state is invalid (`error`); scale is then 0.
  Verdict verdict = Verdict::Stop;
  double scale = 0.0;               ///< λ: command λ·q̇ (every joint and vehicle velocity)
  int cycles = 0;                   ///< λ evaluated by this query (a full cycle or pair checks each)
  int full_cycles = 0;              ///< of them, full cycles
  int pair_checks = 0;              ///< pairs checked alone, over all λ evaluated (the ramp)
  StateError error = StateError::None;
  InputIndex error_input;             ///< input index the error refers to
  bool out_of_budget = false;       ///< max_cycles or budget_us ended the search early
  /// The cycle at `scale` when Safe; when Stop, the cycle at the smallest λ evaluated
  /// (describe_error(model, cycle) names a bad input). A λ certified by pair checks has no
  /// full cycle: then closest_pair and min_distance are of the certified bounds that hold
  /// at `scale` (each pair's from the largest λ that certified it), all pairs_bounded.
  CycleResult cycle;
  /// The λ of the last full cycle: the volumes and pair table `ws` holds now (of the ramp
  /// at that λ, after λ = 1). ws.motions() may hold a later λ's.
  double workspace_scale = 1.0;
  /// `scale` is certified for the ramp: braking from every fraction of it is safe too.
  bool ramp = false;
};

/// The scratch state of the query and its warm start, sized for one model.
class SpeedScalingWorkspace {
 public:
  explicit SpeedScalingWorkspace(const Model& model);
  /// The λ the last query returned (0 after a Stop, and before the first query): the next
  /// query tries it and a neighbour after λ = 1. 0: no warm start.
  double warm_scale() const { return warm_scale_; }
  /// Forget the warm start: the next query searches cold.
  void reset() { warm_scale_ = 0.0; }

 private:
  friend SpeedScalingResult speed_scale(const Model&, const State&, Workspace&, SpeedScalingWorkspace&,
                                        const SpeedScalingOptions&);
  State scaled_;
  double warm_scale_ = 0.0;
  // Per pair, within one query: the largest ramp λ that certified it (< 0: none), and
  // the certified bound of its distance there.
  std::vector<double> certified_;
  std::vector<double> bound_;
};

/// `state` with every velocity scaled by `scale`: the velocity of each 1-DOF input in
/// Mode::PositionVelocity, and (v, ω) of each planar input given from_velocity. Positions,
/// intervals and explicit vehicle intervals are copied as they are; the braking models'
/// uncertainties and latency are the model's, unscaled. `out` is resized to the state
/// (no allocation when it already has that size). NaN stays NaN.
void scale_state(const State& state, double scale, State& out);

/// The largest λ found in [0, 1] whose scaled state (scale_state) is certified SAFE, by
/// bisection: λ = 1 first (one full cycle; the answer when it is safe); then the warm
/// start (the last query's λ, when positive) and, when it held, its neighbour
/// 2·tolerance above (when the warm start was 1, the neighbour below); then halving of
/// the interval between the largest certified λ and the smallest uncertified one above
/// it; λ = 0 last when nothing else was certified. After λ = 1 each λ is judged by its
/// ramp (SpeedScalingOptions::ramp): the pairs a larger λ certified are not checked
/// again. Monotonicity in λ is not assumed: a larger safe λ may be missed, but the λ
/// returned was itself evaluated and certified. An invalid state ends the search: Stop
/// with the cycle's error. A state with no nonzero velocity is judged by its one cycle.
/// At most max_cycles λ (each a cycle bounded by options.cycle, or at most pair_checks
/// pairs checked alone). Never throws, never allocates.
SpeedScalingResult speed_scale(const Model& model, const State& state, Workspace& ws, SpeedScalingWorkspace& sws,
                               const SpeedScalingOptions& options = {});

}  // namespace kinsweep
