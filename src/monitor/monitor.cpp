#include "kinsweep/monitor/monitor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include "kinsweep/joints/braking.hpp"
#include "pair_bounds.hpp"

namespace kinsweep {

State State::null(const Model& model) {
  State s;
  s.inputs.assign(model.inputs().size(), InputState{});
  return s;
}

namespace {

bool finite(double x) { return std::isfinite(x); }
bool valid(const Interval& i) { return finite(i.lo) && finite(i.hi) && i.lo <= i.hi; }

// Checks one input's state; the error kind, or None.
StateError validate(const Input& input, const InputState& s) {
  using M = InputState::Mode;
  if (s.mode == M::Null) return StateError::None;
  if (input.kind == InputKind::OneDof) {
    if (s.mode == M::Interval) {
      if (!finite(s.interval.lo) || !finite(s.interval.hi)) return StateError::NonFinite;
      if (s.interval.lo > s.interval.hi) return StateError::InvertedInterval;
      return StateError::None;
    }
    if (s.mode == M::PositionVelocity) {
      if (!finite(s.position) || !finite(s.velocity)) return StateError::NonFinite;
      return StateError::None;
    }
    return StateError::InvalidParameter;
  }
  if (s.mode != M::Pose) return StateError::InvalidParameter;
  if (!s.xyz.allFinite() || !s.rpy.allFinite() || !finite(s.position_error) || !finite(s.angle_error))
    return StateError::NonFinite;
  if (s.position_error < 0 || s.angle_error < 0) return StateError::InvalidParameter;
  if (input.kind == InputKind::Planar) {
    if (s.from_velocity) {
      if (!finite(s.linear_velocity) || !finite(s.angular_velocity)) return StateError::NonFinite;
    } else {
      for (const Interval* i : {&s.s, &s.alpha}) {
        if (!finite(i->lo) || !finite(i->hi)) return StateError::NonFinite;
        if (i->lo > i->hi) return StateError::InvertedInterval;
      }
    }
    if (!finite(s.phi.lo) || !finite(s.phi.hi)) return StateError::NonFinite;
    if (s.phi.lo > s.phi.hi) return StateError::InvertedInterval;
  }
  return StateError::None;
}

Interval map_interval(const Interval& x, double multiplier, double offset) {
  double a = multiplier * x.lo + offset, b = multiplier * x.hi + offset;
  if (a > b) std::swap(a, b);
  return {a, b};
}

}  // namespace

namespace {

// A vehicle's ramp widens the velocity uncertainty by half the range [min(0, λv), max(0, λv)]
// about its centre λv/2, so that the braking box holds every true velocity within μv ± Δv
// for every μ in [0, λ]. The relative 4ε covers the rounding of the centre and the sum.
double ramp_centre(double scale, double v) { return 0.5 * (scale * v); }
double ramp_spread(double scale, double v, double uncertainty) {
  return (uncertainty + 0.5 * std::abs(scale * v)) * (1.0 + 4.0 * std::numeric_limits<double>::epsilon());
}

// Step 1; with `ramp` (a scale λ), for the braking from every fraction μ ∈ [0, λ] of the
// state's velocities at once (compute_ramp_motions).
StateError motions_of(const Model& model, const State& state, const double* ramp, Workspace& ws,
                      InputIndex* error_input) {
  ws.motions_changed();  // even when refused: the motions are partly written
  const auto inputs = model.inputs();
  const auto joints = model.joints();
  auto motions = ws.motions();
  const auto refuse = [&](StateError e, InputIndex input) {
    if (error_input) *error_input = input;
    return e;
  };
  if (state.inputs.size() != inputs.size()) return refuse(StateError::WrongSize, InputIndex());
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const InputIndex index(static_cast<int>(i));
    const Input& input = inputs[i];
    const InputState& s = state.inputs[i];
    const StateError e = validate(input, s);
    if (e != StateError::None) return refuse(e, index);
    if (input.kind == InputKind::OneDof) {
      Interval x{0.0, 0.0};
      if (s.mode == InputState::Mode::Interval) {
        x = s.interval;
      } else if (s.mode == InputState::Mode::PositionVelocity) {
        // The model's braking parameters are valid (ModelBuilder), the state finite (validate).
        // A ramp: both ends of the interval, limits applied, are monotone in the velocity
        // (docs/speed-scaling.md#the-ramp), so the hull of those at 0 and λv holds all between.
        const double v = ramp ? *ramp * s.velocity : s.velocity;
        bool finite_braking = try_braking_interval(s.position, v, input.braking, input.limits, x);
        if (ramp) {
          Interval at_rest;
          finite_braking = finite_braking && try_braking_interval(s.position, 0.0, input.braking, input.limits, at_rest);
          x = {std::min(x.lo, at_rest.lo), std::max(x.hi, at_rest.hi)};
        }
        if (!finite_braking) return refuse(StateError::InvalidParameter, index);  // a velocity too large for a finite braking distance
      }
      for (const JointIndex j : input.joints) {
        JointMotion& m = motions[j.index()];
        m = JointMotion{};
        m.q = map_interval(x, joints[j].multiplier, joints[j].offset);
        if (!valid(m.q)) return refuse(StateError::NonFinite, index);
      }
      continue;
    }
    // Planar (x, y, yaw) or floating (xyz, rpy) pose, expanded into abstract joints.
    const bool null = s.mode == InputState::Mode::Null;
    const bool planar = input.kind == InputKind::Planar;
    Vec3 t = null ? Vec3::Zero() : s.xyz;
    Vec3 rpy = null ? Vec3::Zero() : s.rpy;
    if (planar) t.z() = 0.0, rpy.x() = 0.0, rpy.y() = 0.0;
    Interval sv{0, 0}, av{0, 0}, phi{0, 0};
    PathDeviation deviation;
    if (!null && planar) {
      phi = s.phi;
      if (s.from_velocity) {
        VehicleBrakingIntervals vb;
        bool finite_braking = false;
        if (ramp) {
          VehicleBraking b = input.vehicle_braking;
          b.linear_velocity_uncertainty = ramp_spread(*ramp, s.linear_velocity, b.linear_velocity_uncertainty);
          b.angular_velocity_uncertainty = ramp_spread(*ramp, s.angular_velocity, b.angular_velocity_uncertainty);
          finite_braking = try_vehicle_braking_intervals(ramp_centre(*ramp, s.linear_velocity),
                                                         ramp_centre(*ramp, s.angular_velocity), b, vb);
        } else {
          finite_braking = try_vehicle_braking_intervals(s.linear_velocity, s.angular_velocity, input.vehicle_braking, vb);
        }
        if (!finite_braking) return refuse(StateError::InvalidParameter, index);
        sv = vb.s;
        av = vb.alpha;
        deviation = vb.deviation;
      } else {
        sv = s.s;
        av = s.alpha;
      }
    }
    for (const JointIndex j : input.joints) {
      JointMotion& m = motions[j.index()];
      m = JointMotion{};
      switch (joints[j].kind) {
        case JointKind::Location:
          m.translation = t;
          m.position_error = null ? 0.0 : s.position_error;
          break;
        case JointKind::Orientation:
          m.rotation = rotation_rpy(rpy);
          m.angle_error = null ? 0.0 : s.angle_error;
          break;
        case JointKind::Vehicle:
          if (!joints[j].op->covers_travel(phi)) return refuse(StateError::UnsupportedMotion, index);
          m.s = sv;
          m.alpha = av;
          m.phi = phi;
          m.deviation = deviation;
          break;
        default:
          break;
      }
    }
  }
  return refuse(StateError::None, InputIndex());
}

}  // namespace

StateError compute_motions(const Model& model, const State& state, Workspace& ws, InputIndex* error_input) {
  return motions_of(model, state, nullptr, ws, error_input);
}

StateError compute_ramp_motions(const Model& model, const State& state, double scale, Workspace& ws,
                                InputIndex* error_input) {
  if (!(scale >= 0.0 && scale <= 1.0)) {  // NaN too
    if (error_input) *error_input = InputIndex();
    return StateError::InvalidParameter;
  }
  return motions_of(model, state, &scale, ws, error_input);
}

CycleResult run_cycle(const Model& model, const State& state, Workspace& ws, const CycleOptions& options) {
  CycleResult r;
  r.verdict = Verdict::Stop;
  r.error = compute_motions(model, state, ws, &r.error_input);
  if (r.error != StateError::None) return r;
  sweep(model, ws);
  return update_distances(model, ws, options);
}

namespace {

// Support gap along the last separating direction: a certified lower bound for any
// direction (docs/realtime.md), O(points). Used where no exact distance is computed.
double support_lower_bound(SschView a, SschView b, const Vec3& direction) {
  const double n = direction.norm();
  if (!(n > 0.0)) return 0.0;
  const Vec3 d = direction / n;
  double max_a = -std::numeric_limits<double>::infinity(), min_b = std::numeric_limits<double>::infinity();
  for (const Vec3& p : a.points) max_a = std::max(max_a, d.dot(p));
  for (const Vec3& p : b.points) min_b = std::min(min_b, d.dot(p));
  // Rounding of the dot products: shave a relative margin off the gap.
  const double scale = std::max({std::abs(max_a), std::abs(min_b), 1.0});
  const double lb = min_b - max_a - a.radius - b.radius - 1e-12 * scale;
  return lb > 0.0 ? lb : 0.0;
}

}  // namespace

CycleResult update_distances(const Model& model, Workspace& ws, const CycleOptions& options) {
  const auto now_us = [&options]() {
    if (options.clock_us) return options.clock_us();
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now().time_since_epoch()).count();
  };
  const double start_us = options.budget_us > 0 ? now_us() : 0.0;
  CycleResult r;
  const auto pairs = model.pairs();
  auto results = ws.pairs();
  auto order = ws.pair_order();
  auto lower = ws.pair_lower_bounds();
  const double safety = model.safety_distance();
  const auto volume = [&](PairIndex p, bool a) { return a ? ws.pair_volume_a(p) : ws.pair_volume_b(p); };

  // Broadphase: every pair gets the O(1) sphere bound; only pairs it cannot clear of
  // refine_below are candidates for refinement.
  int candidates = 0;
  for (const PairIndex pi : indices<PairIndex>(pairs.size())) {
    const std::size_t p = pi.index();
    results[p].lifted_pieces = 0;
    lower[p] = std::max(sphere_lower_bound(ws.pair_bounds_a(pi), ws.pair_bounds_b(pi)),
                        box_lower_bound(ws.pair_box_a(pi), ws.pair_box_b(pi)));
    // A finite refine_below: the last separating direction often clears the pair for the
    // cost of one support scan, well below a GJK run.
    if (lower[p] <= options.refine_below && options.refine_below < std::numeric_limits<double>::infinity())
      lower[p] = std::max(lower[p], support_lower_bound(volume(pi, true), volume(pi, false), results[p].cache.direction));
    if (lower[p] <= options.refine_below) {
      order[static_cast<std::size_t>(candidates++)] = pi;
    } else {
      // Witnesses and direction stay from the last refinement; the status says they are stale.
      PairResult& pr = results[p];
      pr.in_common_frame = false;
      pr.distance.status = DistanceStatus::LowerBoundOnly;
      pr.distance.distance = pr.distance.lower_bound = lower[p];
    }
  }
  const bool limited = options.budget_us > 0 || options.max_refinements >= 0;
  if (limited || options.verdict_only) {
    // Refinement may stop early: refine the smallest bound first. Ties go by index, so
    // the order is deterministic.
    std::sort(order.begin(), order.begin() + candidates,
              [&](PairIndex x, PairIndex y) { return lower[x] < lower[y] || (lower[x] == lower[y] && x < y); });
  }

  int refined = 0;
  bool out_of_budget = false;  // latched: no clock reads once the budget is spent
  const auto budget_spent = [&]() {
    if (limited && !out_of_budget)
      out_of_budget = (options.max_refinements >= 0 && refined >= options.max_refinements) ||
                      (options.budget_us > 0 && now_us() - start_us >= options.budget_us);
    return out_of_budget;
  };
  // verdict_only: a pair that stops the robot and that neither the lifted re-check nor a
  // subdivision can raise settles the verdict (STOP); the rest keep their cheap bounds.
  const bool subdividing = options.subdivision.max_boxes > 0 && ws.subdivision().max_boxes > 0;
  const bool may_settle = options.verdict_only && !subdividing;
  bool settled = false;
  for (int c = 0; c < candidates; ++c) {
    const PairIndex p = order[static_cast<std::size_t>(c)];
    PairResult& pr = results[p.index()];
    // The budget is read before each refinement: a cycle overruns it by at most one GJK run.
    const bool budget_left = !settled && !budget_spent();
    pr.in_common_frame = false;
    if (budget_left) {
      pr.distance = ssch_distance(volume(p, true), volume(p, false), DistanceOptions{}, &pr.cache);
      ++refined;
      if (!is_exact(pr.distance.status)) pr.distance.distance = pr.distance.lower_bound = std::max(pr.distance.lower_bound, lower[p]);
      settled = may_settle && !ws.pair_lifted(p) && !(pr.distance.lower_bound > safety);
    } else if (settled) {
      pr.distance.status = DistanceStatus::LowerBoundOnly;
      pr.distance.distance = pr.distance.lower_bound = lower[p];
    } else {
      // Out of budget. Where the sphere bound cannot clear the safety distance, one
      // support scan along the last direction often can: O(points), no iteration.
      if (!(lower[p] > safety))
        lower[p] = std::max(lower[p], support_lower_bound(volume(p, true), volume(p, false), pr.cache.direction));
      pr.distance.status = DistanceStatus::LowerBoundOnly;
      pr.distance.distance = pr.distance.lower_bound = lower[p];
    }
  }

  // Where only lifted pairs would stop the robot: a lifted volume can be looser than the
  // forward one (docs/realtime.md#lifted-pairs), so check those pairs in their common frame
  // too and keep the larger bound (both are certified), until one still stops (or every
  // one, on request). Each check reads the budget first, as a refinement does.
  bool other_stop = false;
  const bool every = options.recheck_every_lifted_pair;
  for (PairIndex p(0); p < static_cast<int>(pairs.size()) && !other_stop && !every; ++p)
    other_stop = !ws.pair_lifted(p) && !(results[p.index()].distance.lower_bound > safety);
  for (PairIndex pi(0); pi < static_cast<int>(pairs.size()) && (every || !other_stop); ++pi) {
    PairResult& pr = results[pi.index()];
    if (!ws.pair_lifted(pi) || pr.distance.lower_bound > safety) continue;
    if (budget_spent()) break;
    const auto [a, b] = common_frame_volumes(model, ws, pi);
    const DistanceResult common = ssch_distance(a, b, DistanceOptions{}, &pr.common_cache);
    ++refined;
    if (common.lower_bound > pr.distance.lower_bound) {
      pr.distance = common;
      pr.in_common_frame = true;
    }
    // Still stopping: the lifted body as pieces, each lifted with its own radius.
    DistanceResult by_pieces;
    const bool lifted_a = ws.pair_lifted_body(pi) == pairs[pi.index()].a;
    if (!(pr.distance.lower_bound > safety) && ws.pair_pieces(pi) > 0 && !budget_spent() &&
        piece_distance(lifted_pieces(model, ws, pi), lifted_a ? ws.pair_volume_b(pi) : ws.pair_volume_a(pi),
                       lifted_a ? ws.pair_bounds_b(pi) : ws.pair_bounds_a(pi),
                       lifted_a ? ws.pair_box_b(pi) : ws.pair_box_a(pi), lifted_a, pr.distance.lower_bound, by_pieces,
                       refined)) {
      pr.distance = by_pieces;
      pr.in_common_frame = false;
      pr.lifted_pieces = ws.pair_pieces(pi);
    }
    other_stop = !(pr.distance.lower_bound > safety);  // confirmed: the verdict is STOP
  }

  // Pairs that still stop: subdivide their joint intervals, the pair nearest to clearing
  // first. One pair that cannot be cleared keeps the verdict at STOP, so the rest stops
  // (unless a report asks for every pair).
  for (PairResult& pr : results) pr.subdivision_boxes = pr.subdivision_depth = 0;
  if (subdividing) {
    int stopping = 0;
    for (const PairIndex p : indices<PairIndex>(pairs.size()))
      if (!(results[p].distance.lower_bound > safety)) order[static_cast<std::size_t>(stopping++)] = p;
    std::sort(order.begin(), order.begin() + stopping, [&](PairIndex x, PairIndex y) {
      const double bx = results[x.index()].distance.lower_bound;
      const double by = results[y.index()].distance.lower_bound;
      return bx > by || (bx == by && x < y);
    });
    int boxes_left = options.subdivision.max_boxes_per_cycle < 0 ? std::numeric_limits<int>::max()
                                                                 : options.subdivision.max_boxes_per_cycle;
    const double deadline = options.budget_us > 0 ? start_us + options.budget_us : std::numeric_limits<double>::infinity();
    for (int i = 0; i < stopping && boxes_left > 0; ++i) {
      const PairIndex p = order[static_cast<std::size_t>(i)];
      PairResult& pr = results[p.index()];
      const SubdivisionResult sub =
          subdivide_pair(model, ws, p, safety, options.subdivision, boxes_left, deadline, options.clock_us);
      if (sub.boxes == 0) break;
      boxes_left -= sub.boxes;
      ++r.pairs_subdivided;
      r.subdivision_boxes += sub.boxes;
      pr.subdivision_boxes = sub.boxes;
      pr.subdivision_depth = sub.depth;
      if (sub.lower_bound > pr.distance.lower_bound) {  // both certified: keep the larger
        pr.distance = sub.distance;
        if (pr.distance.lower_bound < sub.lower_bound) {  // an enclosing box's bound: only a bound
          pr.distance.lower_bound = pr.distance.distance = sub.lower_bound;
          pr.distance.status = DistanceStatus::LowerBoundOnly;
        }
        pr.in_common_frame = !sub.in_pair_frame;
        pr.lifted_pieces = 0;
      }
      if (!sub.certified && !options.subdivide_every_stopping_pair) break;
    }
  }

  bool stop = false;
  double min_d = std::numeric_limits<double>::infinity();
  for (const PairIndex p : indices<PairIndex>(pairs.size())) {
    const DistanceResult& d = results[p].distance;
    if (is_exact(d.status))
      ++r.pairs_converged;
    else
      ++r.pairs_bounded;
    // The verdict reads the certified bound, which GJK's rounding cannot push above the
    // true distance; `!(x > safety)` is also true for NaN: an undefined distance stops.
    if (!(d.lower_bound > safety)) stop = true;
    if (d.distance < min_d || r.closest_pair < 0) {
      min_d = d.distance;
      r.closest_pair = p;
    }
  }
  r.min_distance = min_d;
  r.verdict = stop ? Verdict::Stop : Verdict::Safe;
  return r;
}

std::string describe_error(const Model& model, const CycleResult& result) {
  const bool known = result.error_input.is_valid() && result.error_input < static_cast<int>(model.inputs().size());
  const std::string name = known ? "joint '" + model.input(result.error_input).name + "'" : std::string("state");
  switch (result.error) {
    case StateError::None: return "";
    case StateError::NonFinite: return name + ": NaN or infinite value";
    case StateError::InvertedInterval: return name + ": inverted interval (lo > hi)";
    case StateError::InvalidParameter: return name + ": invalid value for this joint type";
    case StateError::WrongSize: return "state: has a different number of joints than the model";
    case StateError::UnsupportedMotion: {
      std::string op = "its operation";
      if (known)
        for (const JointIndex j : model.input(result.error_input).joints)
          if (model.joint(j).kind == JointKind::Vehicle && model.joint(j).op) op = "its operation '" + model.joint(j).op->name() + "'";
      return name + ": travels in direction phi != 0, which " + op +
             " does not sweep (it moves along the heading only); give it phi = 0 or an omnidirectional operation "
             "(vehicle_circ_omni, vehicle_x_omni)";
    }
  }
  return name + ": invalid state";
}

}  // namespace kinsweep
