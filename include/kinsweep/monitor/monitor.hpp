// One monitor cycle (Sec. III-B): intervals -> swept volumes -> pair distances -> verdict.
#pragma once

#include <limits>
#include <string>

#include "kinsweep/monitor/state.hpp"
#include "kinsweep/monitor/subdivision.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/monitor/workspace.hpp"

namespace kinsweep {

enum class Verdict { Safe, Stop };

/// Why the state could not be used; the verdict is then Stop. UnsupportedMotion: a motion the
/// joint's operation cannot sweep, such as sideways travel (phi) of a vehicle whose
/// operation moves along its heading only (JointOperation::sweeps_travel_direction).
enum class StateError { None, NonFinite, InvertedInterval, InvalidParameter, WrongSize, UnsupportedMotion };

struct CycleResult {
  Verdict verdict = Verdict::Stop;
  StateError error = StateError::None;
  InputIndex error_input;        ///< input index the error refers to
  int closest_pair = -1;         ///< pair with the smallest distance, -1 if none
  double min_distance = 0.0;     ///< smallest pair distance (infinity when no pair)
  int pairs_converged = 0;       ///< pairs with an exact distance
  int pairs_bounded = 0;         ///< pairs with only a certified lower bound
  int pairs_subdivided = 0;      ///< stopping pairs refined by subdivision (CycleOptions::subdivision)
  int subdivision_boxes = 0;     ///< sub-boxes swept for them
};

/// How step 3 (pair distances) spends its time. Every pair first gets a cheap certified
/// lower bound (bounding spheres, and the support gap along the pair's last separating
/// direction); pairs are then refined to their exact distance by warm-started GJK in
/// order of increasing lower bound, until a limit below is reached. Unrefined pairs keep
/// their lower bound (status LowerBoundOnly). The verdict is STOP when any pair's exact
/// distance or lower bound is at most the safety distance. Proof: docs/realtime.md.
struct CycleOptions {
  /// Wall-clock budget for refinement [µs]; 0: none. Which pairs are refined then
  /// depends on timing (the verdict stays conservative); use max_refinements for a
  /// deterministic bound on the work.
  double budget_us = 0.0;
  /// Most pairs refined per cycle; -1: all.
  int max_refinements = -1;
  /// Pairs whose lower bound exceeds this [m] are not refined: their distance is not
  /// needed for the verdict. Infinity (the default) refines every pair.
  double refine_below = std::numeric_limits<double>::infinity();
  /// The clock the budget is read from [µs, any origin]; null: std::chrono::steady_clock.
  /// Tests substitute a scripted clock to check where refinement stops.
  double (*clock_us)() = nullptr;
  /// Where pairs still stop the robot after refinement: split their joint intervals
  /// into sub-boxes (monitor/subdivision.hpp), nearest-to-clear pair first, within the
  /// same budget. Off when max_boxes is 0.
  SubdivisionOptions subdivision = {};
  /// A lifted pair at or below the safety distance is also checked in its common frame,
  /// keeping the larger certified bound (docs/realtime.md#lifted-pairs). False: only until
  /// some pair confirms STOP, all the verdict needs. True: every such pair, so that no
  /// reported distance is the loose lifted bound where the other is tighter (reports and
  /// planners; each costs a sweep of the moving body down to the common frame).
  bool recheck_every_lifted_pair = false;
  /// With subdivision on: false (the verdict's need) stops subdividing at the first pair
  /// the boxes cannot clear, since it keeps the verdict at STOP; true goes on to the other
  /// stopping pairs, within the same box and time budget, so that each reported distance
  /// is as tight as its boxes make it (reports and planners).
  bool subdivide_every_stopping_pair = false;
  /// Only the verdict is needed (a speed-scaling probe, a planner's yes/no): refinement
  /// ends at the first pair whose exact bound stops the robot and that no later step can
  /// raise (not lifted, and no subdivision), and the pairs after it keep their cheap
  /// bounds (LowerBoundOnly). The verdict is the same as without; a STOP cycle costs less.
  /// Candidates are refined smallest bound first, as under a budget, so that pair comes early.
  bool verdict_only = false;
};

/// Human-readable description of a cycle error, naming the input.
std::string describe_error(const Model& model, const CycleResult& result);

/// Step 1: fills ws.motions() from the state, and marks the volumes computed on demand as
/// stale (SweptVolumes::motions_changed()). Returns the error (None on success); never
/// throws, never allocates.
StateError compute_motions(const Model& model, const State& state, Workspace& ws, InputIndex* error_input);

/// Step 1 for braking from every fraction μ ∈ [0, scale] of the state's velocities at once
/// (speed scaling's ramp, docs/speed-scaling.md#the-ramp): a 1-DOF input given by position
/// and velocity v gets the braking interval of every true velocity in
/// [min(0, λv), max(0, λv)] ± its velocity uncertainty, which contains its interval at every
/// such μ; a vehicle given from_velocity the box of every (μv, μω) likewise. Other inputs
/// are as compute_motions(). The motion sets grow with `scale`: a pair certified at one
/// scale is certified at every smaller one. A scale outside [0, 1] or NaN: InvalidParameter
/// (no input named). Never throws, never allocates.
StateError compute_ramp_motions(const Model& model, const State& state, double scale, Workspace& ws,
                                InputIndex* error_input);

/// Step 3 and 4 on the volumes in `ws` (after sweep()): pair distances in their common
/// frames and the verdict. Never throws, never allocates.
CycleResult update_distances(const Model& model, Workspace& ws, const CycleOptions& options = {});

/// A full cycle: compute_motions, sweep, update_distances. Never throws, never
/// allocates. Any invalid state gives Stop.
CycleResult run_cycle(const Model& model, const State& state, Workspace& ws, const CycleOptions& options = {});

}  // namespace kinsweep
