// Swept-distance Jacobians (docs/jacobians.md#swept-distances): each pair's two bodies
// swept again down to the common frame, every point recording how it came from the level
// before; then from the witness features back down those records (reverse mode), with the
// envelope theorem at the witnesses and the braking intervals' derivatives.
#include "kinsweep/monitor/swept_jacobian.hpp"

#include <algorithm>
#include <cmath>

#include "kinsweep/tree/chain_sweep.hpp"
#include "witness_geometry.hpp"

namespace kinsweep {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using Side = SweptJacobianWorkspace::Side;

// Writes one joint's outputs and their records into level `level` of a side, and keeps
// the inputs whose radius is the largest (within rounding) as that level's terms.
class SideSink final : public SweepDerivativeSink {
 public:
  SideSink(Side& side, int level, std::size_t capacity, bool inputs_move)
      : side_(side), level_(level), capacity_(capacity), moves_(inputs_move) {}

  void point(std::size_t input, const Vec3& x, const Mat3& d_p, const Vec3& d_lo, const Vec3& d_hi) override {
    if (count_ == capacity_) {
      overflow_ = true;
      return;
    }
    const std::size_t at = side_.offset[static_cast<std::size_t>(level_) + 1] + count_++;
    side_.points[at] = x;
    side_.records[at] = {d_p, d_lo, d_hi, static_cast<int>(input)};
  }
  void radius(std::size_t input, double r, const Vec3& d_p, double d_lo, double d_hi, bool smooth_in_p) override {
    const double tol = 1e-12 * best_;  // relative: radii of narrow intervals are tiny
    int& n = side_.terms_count[static_cast<std::size_t>(level_)];
    SweptJacobianWorkspace::RadiusTerm* terms = side_.terms.data() + static_cast<std::size_t>(level_) * SweptJacobianWorkspace::kTies;
    if (n == 0 || r > best_ + tol) {
      best_ = r, n = 0, ties_overflow_ = false, kink_ = false;
    } else if (r < best_ - tol) {
      return;
    }
    // ρ has a kink at 0: it matters for a point that moves, where it sets the radius.
    if (!smooth_in_p && moves_) kink_ = true;
    // Points that do not move tie with the same gradient (the joint's own ends, through
    // the same factor): one term is enough.
    if (n == 1 && !moves_) return;
    if (n == SweptJacobianWorkspace::kTies) {
      ties_overflow_ = true;
      return;
    }
    terms[n++] = {static_cast<int>(input), d_p, d_lo, d_hi};
  }

  std::size_t count() const { return count_; }
  double best() const { return best_; }
  bool overflow() const { return overflow_; }
  bool kink() const { return kink_ || ties_overflow_; }

 private:
  Side& side_;
  int level_;
  std::size_t capacity_;
  bool moves_;
  std::size_t count_ = 0;
  double best_ = 0.0;
  bool overflow_ = false, kink_ = false, ties_overflow_ = false;
};

}  // namespace

std::string describe_error(const Model& model, const SweptJacobianResult& result) {
  CycleResult c;
  c.error = result.error;
  c.error_input = result.error_input;
  return describe_error(model, c);
}

SweptJacobianWorkspace::SweptJacobianWorkspace(const Model& model, const Workspace& ws)
    : inputs_(model.inputs().size()),
      driven_(model.joints().size()),
      lo_(model.joints().size()),
      hi_(model.joints().size()),
      lo_a_(model.joints().size()),
      hi_a_(model.joints().size()),
      lo_b_(model.joints().size()),
      hi_b_(model.joints().size()),
      d_lo_(model.inputs().size()),
      d_hi_(model.inputs().size()),
      braking_(model.inputs().size()),
      braking_kink_(model.inputs().size()),
      pairs_(model.pairs().size()),
      d_position_(model.pairs().size() * model.inputs().size(), kNaN),
      d_velocity_(model.pairs().size() * model.inputs().size(), kNaN),
      written_(model.pairs().size()) {
  // Per body, the first level whose joint gives no derivatives: sweeps stop there. Below
  // it every level fits in what the cycle keeps there, and the point cap; a joint that
  // writes more (the cycle would reduce) overflows the sink, which reports it.
  std::size_t volume = ws.point_cap();
  for (const BodyIndex body : indices<BodyIndex>(model.bodies().size())) {
    depth_ = std::max(depth_, ws.levels(body));
    int l = 0;
    for (; l < ws.levels(body) - 1; ++l) {
      const Joint& joint = model.joint(model.path_joint(body, l));
      if (joint.op && joint.kind != JointKind::Revolute && joint.kind != JointKind::Prismatic) break;
    }
    first_unsupported_.push_back(l);
    for (int level = 0; level <= l; ++level) volume = std::max(volume, ws.volume_capacity(body, level));
  }
  capacity_ = volume;
  // Lifted volumes are reduced to the cap: they fit as well (a larger one, without a cap,
  // is reported Unsupported).
  const auto levels = static_cast<std::size_t>(depth_) + 1;
  for (int k = 0; k <= kSides; ++k) {
    Side& s = k < kSides ? sides_[k] : held_;
    s.offset.resize(levels + 1);
    for (std::size_t l = 0; l <= levels; ++l) s.offset[l] = l * capacity_;
    s.count.resize(levels);
    s.kink.resize(levels);
    s.radius.resize(levels);
    s.joint.resize(levels);
    s.points.resize(levels * capacity_);
    s.records.resize(levels * capacity_);
    s.terms.resize(levels * kTies);
    s.terms_count.resize(levels);
  }
  touched_.reserve(2 * levels);
  for (auto& f : feature_) f.resize(capacity_);
}

void SweptJacobianWorkspace::sweep_side(const Model& model, const Workspace& ws, BodyIndex body, int level, Side& side) {
  const SschView shape = ws.shape_volume(body);
  side.body = body;
  side.swept = 0;
  side.unsupported = shape.points.empty() || shape.points.size() > capacity_;  // neither: the buffers fit every shape
  side.count[0] = side.unsupported ? 0 : shape.points.size();
  if (side.unsupported) return;
  side.radius[0] = shape.radius;
  side.kink[0] = 0;
  std::copy(shape.points.begin(), shape.points.end(), side.points.begin());
  const std::size_t cap = ws.point_cap();
  const auto motions = ws.motions();
  bool moved = false;  // a driven joint lies below
  for (int l = 0; l < level; ++l) {
    const auto L = static_cast<std::size_t>(l);
    const JointIndex j = model.path_joint(body, l);
    const Joint& joint = model.joint(j);
    side.joint[L] = j.index();
    side.terms_count[L] = 0;
    const std::span<const Vec3> in(side.points.data() + side.offset[L], side.count[L]);
    bool kink = side.kink[L] != 0;
    double level_radius = 0.0;
    std::size_t count = 0;
    if (!joint.op) {
      const Mat3 R = joint.X_parent_joint.linear();
      for (std::size_t k = 0; k < in.size(); ++k) {
        side.points[side.offset[L + 1] + k] = joint.X_parent_joint * in[k];
        side.records[side.offset[L + 1] + k] = {R, Vec3::Zero(), Vec3::Zero(), static_cast<int>(k)};
      }
      count = in.size();
    } else {
      const JointOperation& op = swept_operation(*joint.op, in.size(), cap);
      const bool drives = driven_[static_cast<std::size_t>(j.index())] != 0;
      SideSink sink(side, l, capacity_, moved);
      // Only revolute and prismatic joints are reached (first_unsupported_); an operation
      // on them without derivatives (a user's) answers Unsupported.
      const SweepDerivative d =
          op.differentiate(motions[static_cast<std::size_t>(j.index())], &joint.X_parent_joint, in, sink);
      // Unsupported; more points than the buffers hold; or more than the cap: the cycle
      // reduces this volume, which has no derivative here.
      if (d == SweepDerivative::Unsupported || sink.overflow() || (cap != 0 && sink.count() > cap)) {
        side.unsupported = true;
        return;
      }
      kink = kink || sink.kink() || (d == SweepDerivative::Kink && drives);
      count = sink.count();
      level_radius = sink.best();
      moved = moved || drives;
    }
    side.count[L + 1] = count;
    side.radius[L + 1] = side.radius[L] + level_radius;  // summed as the sweep sums it
    side.kink[L + 1] = kink;
    side.swept = l + 1;
  }
}

SweptJacobianWorkspace::Side& SweptJacobianWorkspace::side(const Model& model, const Workspace& ws, BodyIndex body,
                                                           int level, const Side* keep) {
  // A sweep to a deeper level holds every level above it: the same operations, caps and
  // points in the same order.
  Side* oldest = nullptr;
  for (Side& s : sides_) {
    if (s.swept >= 0 && s.body == body && (s.swept >= level || s.unsupported)) {
      s.used = ++calls_;
      return s;
    }
    if (&s != keep && (!oldest || s.used < oldest->used)) oldest = &s;
  }
  sweep_side(model, ws, body, level, *oldest);
  oldest->used = ++calls_;
  return *oldest;
}

void SweptJacobianWorkspace::pull_back(const Side& side, int level, std::size_t index, Vec3 adj, std::vector<double>& lo,
                                       std::vector<double>& hi) const {
  for (int l = level; l >= 1; --l) {
    const auto L = static_cast<std::size_t>(l);
    const Record& r = side.records[side.offset[L] + index];
    const auto j = static_cast<std::size_t>(side.joint[L - 1]);
    if (driven_[j]) lo[j] += adj.dot(r.d_lo), hi[j] += adj.dot(r.d_hi);
    adj = r.d_p.transpose() * adj;
    index = static_cast<std::size_t>(r.src);
  }
}

SweptJacobianResult swept_distance_jacobians(const Model& model, const State& state, const Workspace& ws,
                                             SweptJacobianWorkspace& sjws, const SweptJacobianOptions& options) {
  using Ws = SweptJacobianWorkspace;
  SweptJacobianResult result;
  const auto inputs = model.inputs();
  const auto joints = model.joints();
  const std::size_t n_inputs = inputs.size();
  // Only the rows the last call wrote differ from "not computed".
  for (std::size_t w = 0; w < sjws.written_count_; ++w) {
    const auto p = static_cast<std::size_t>(sjws.written_[w]);
    sjws.pairs_[p] = SweptPairJacobian{};
    std::fill_n(sjws.d_position_.begin() + static_cast<std::ptrdiff_t>(p * n_inputs), n_inputs, kNaN);
    std::fill_n(sjws.d_velocity_.begin() + static_cast<std::ptrdiff_t>(p * n_inputs), n_inputs, kNaN);
  }
  sjws.written_count_ = 0;
  for (Ws::Side& s : sjws.sides_) s.swept = -1;  // the motions may have changed
  if (state.inputs.size() != n_inputs || ws.pairs().size() != model.pairs().size() ||
      sjws.pairs_.size() != model.pairs().size() || sjws.inputs_ != n_inputs) {
    result.error = StateError::WrongSize;
    result.pairs_skipped = static_cast<int>(model.pairs().size());
    return result;
  }
  for (std::size_t i = 0; i < n_inputs; ++i) {
    const InputState& is = state.inputs[i];
    if (is.mode == InputState::Mode::PositionVelocity && !(std::isfinite(is.position) && std::isfinite(is.velocity))) {
      result.error = StateError::NonFinite;
      result.error_input = InputIndex(static_cast<int>(i));
      result.pairs_skipped = static_cast<int>(model.pairs().size());
      return result;
    }
  }
  // Which joints' intervals have derivatives: those of 1-DOF inputs given by position
  // and velocity. An interval given as such, or a pose, is held.
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const InputIndex i = joints[j].input;
    sjws.driven_[j] = i.is_valid() && inputs[static_cast<std::size_t>(i.index())].kind == InputKind::OneDof &&
                      state.inputs[static_cast<std::size_t>(i.index())].mode == InputState::Mode::PositionVelocity;
  }
  for (std::size_t i = 0; i < n_inputs; ++i) {
    const InputState& is = state.inputs[i];
    if (inputs[i].kind == InputKind::OneDof && is.mode == InputState::Mode::PositionVelocity)
      sjws.braking_kink_[i] = !braking_interval_derivative(is.position, is.velocity, inputs[i].braking, inputs[i].limits,
                                                           sjws.braking_[i]);
  }
  std::fill(sjws.lo_.begin(), sjws.lo_.end(), 0.0);
  std::fill(sjws.hi_.begin(), sjws.hi_.end(), 0.0);
  std::fill(sjws.lo_a_.begin(), sjws.lo_a_.end(), 0.0);
  std::fill(sjws.hi_a_.begin(), sjws.hi_a_.end(), 0.0);
  std::fill(sjws.lo_b_.begin(), sjws.lo_b_.end(), 0.0);
  std::fill(sjws.hi_b_.begin(), sjws.hi_b_.end(), 0.0);

  for (const PairIndex p : indices<PairIndex>(model.pairs().size())) {
    const BodyPair& pair = model.pairs()[p];
    const PairResult& cycle = ws.pairs()[p];
    SweptPairJacobian& out = sjws.pairs_[static_cast<std::size_t>(p)];
    if (!is_exact(cycle.distance.status) || cycle.distance.distance > options.refine_below) {
      ++result.pairs_skipped;
      continue;
    }
    ++result.pairs_undefined;  // until the gradient below is set
    sjws.written_[sjws.written_count_++] = static_cast<int>(p);
    // A lifted pair checked below its lifted joints (pair_frame): the fixed body's lifted
    // volume moves with the base only, which is held; the moving body is swept down to that
    // frame. Otherwise both are swept down to the common frame.
    const bool lifted = ws.pair_lifted(p) && !cycle.in_common_frame;
    const int held = !lifted ? -1 : ws.pair_lifted_body(p) == pair.a ? 0 : 1;
    const BodyIndex body[2] = {pair.a, pair.b};
    int level[2] = {ws.pair_level_a(p), ws.pair_level_b(p)};
    if (lifted) level[held] = 0, level[1 - held] = model.path_level(body[1 - held], ws.pair_frame(p));
    // A joint without derivatives on a path (a vehicle's, say): known before any sweep.
    bool unsupported = false;
    for (int s = 0; s < 2; ++s)
      unsupported = unsupported || (s != held && level[s] > sjws.first_unsupported_[static_cast<std::size_t>(body[s].index())]);
    if (unsupported) {
      out.status = JacobianStatus::Unsupported;
      continue;
    }
    // The cycle's distance is of the same volumes where the pair is checked whole (not as
    // pieces or boxes): at 0 there is no gradient, and nothing to sweep.
    const bool cycles_volumes = cycle.subdivision_boxes == 0 && cycle.lifted_pieces == 0;
    if (cycles_volumes && !(cycle.distance.distance > 0.0)) {
      out.status = JacobianStatus::Penetration;
      out.distance = cycle.distance.distance;
      out.is_cycle_distance = true;
      continue;
    }
    if (lifted) {
      // The lifted volume, as the cycle left it: no joint below it is differentiated.
      const SschView v = held == 0 ? ws.pair_volume_a(p) : ws.pair_volume_b(p);
      Ws::Side& h = sjws.held_;
      h.swept = 0;
      h.count[0] = v.points.size() <= sjws.capacity_ ? v.points.size() : 0;
      h.radius[0] = v.radius;
      std::copy_n(v.points.begin(), h.count[0], h.points.begin());
    }
    const Ws::Side& A = held == 0 ? sjws.held_ : sjws.side(model, ws, pair.a, level[0], nullptr);
    const Ws::Side& B = held == 1 ? sjws.held_ : sjws.side(model, ws, pair.b, level[1], &A);
    const Ws::Side* side[2] = {&A, &B};
    // The joints on the two paths; an input on them given as an interval has no
    // position or velocity.
    sjws.touched_.clear();
    bool held_interval = false;
    for (int s = 0; s < 2; ++s)
      for (int l = 0; l < std::min(level[s], side[s]->swept); ++l) {
        const int j = side[s]->joint[static_cast<std::size_t>(l)];
        const Joint& joint = joints[static_cast<std::size_t>(j)];
        if (!joint.op || !joint.input.is_valid()) continue;
        sjws.touched_.push_back(j);
        held_interval = held_interval ||
                        state.inputs[static_cast<std::size_t>(joint.input.index())].mode == InputState::Mode::Interval;
      }
    if (held_interval || A.swept < level[0] || B.swept < level[1] || A.count[0] == 0 || B.count[0] == 0) {
      out.status = JacobianStatus::Unsupported;
      continue;
    }
    const auto L0 = static_cast<std::size_t>(level[0]), L1 = static_cast<std::size_t>(level[1]);
    const std::span<const Vec3> points[2] = {{A.points.data() + A.offset[L0], A.count[L0]},
                                              {B.points.data() + B.offset[L1], B.count[L1]}};
    const double radius[2] = {A.radius[L0], B.radius[L1]}, radii = radius[0] + radius[1];
    // The cycle's distance where it is of these volumes (not lifted, pieces or boxes);
    // else GJK on them.
    out.is_cycle_distance = cycles_volumes;
    DistanceResult d = cycle.distance;
    // Each hull's support along the direction, towards the other: the separation along it
    // must be the cycle's core distance.
    double top[2];
    const auto supports = [&](const Vec3& n_ab) {
      top[0] = top[1] = -std::numeric_limits<double>::infinity();
      for (const Vec3& x : points[0]) top[0] = std::max(top[0], n_ab.dot(x));
      for (const Vec3& x : points[1]) top[1] = std::max(top[1], -n_ab.dot(x));
      return -top[1] - top[0];
    };
    if (!out.is_cycle_distance || d.status != DistanceStatus::Converged ||
        !(std::abs(supports(d.direction) - d.core_distance) <= 1e-9 * (1.0 + d.core_distance))) {
      d = ssch_distance({points[0], radius[0]}, {points[1], radius[1]}, options.distance);
      out.is_cycle_distance = out.is_cycle_distance && std::abs(d.distance - cycle.distance.distance) <= 1e-9 * (1.0 + d.distance);
      supports(d.direction);
    }
    out.distance = d.distance;
    if (d.status == DistanceStatus::Overlap || !(d.core_distance > radii)) {
      out.status = JacobianStatus::Penetration;
      continue;
    }
    if (d.status != DistanceStatus::Converged) {
      out.status = JacobianStatus::NotConverged;
      continue;
    }
    // Kinks of the operations and radii, and of the braking intervals.
    bool kink = A.kink[L0] || B.kink[L1];
    for (const int j : sjws.touched_)
      if (sjws.driven_[static_cast<std::size_t>(j)] &&
          sjws.braking_kink_[static_cast<std::size_t>(joints[static_cast<std::size_t>(j)].input.index())])
        kink = true;
    const auto clear = [&](std::vector<double>& lo, std::vector<double>& hi) {
      for (const int j : sjws.touched_) lo[static_cast<std::size_t>(j)] = hi[static_cast<std::size_t>(j)] = 0.0;
    };
    const auto same = [&]() {
      for (const int j : sjws.touched_) {
        const auto J = static_cast<std::size_t>(j);
        for (const auto& [x, y] : {std::pair{sjws.lo_a_[J], sjws.lo_b_[J]}, std::pair{sjws.hi_a_[J], sjws.hi_b_[J]}})
          if (std::abs(x - y) > 1e-9 * std::max({1e-3, std::abs(x), std::abs(y)})) return false;
      }
      return true;
    };
    // The radii's gradients: per level, the largest radius's point; tied points whose
    // gradients differ are a kink.
    for (int s = 0; s < 2 && !kink; ++s)
      for (int l = 0; l < level[s] && !kink; ++l) {
        const auto L = static_cast<std::size_t>(l);
        const int n = side[s]->terms_count[L];
        const Ws::RadiusTerm* terms = side[s]->terms.data() + L * Ws::kTies;
        const auto term_gradient = [&](const Ws::RadiusTerm& t, std::vector<double>& lo, std::vector<double>& hi) {
          const auto j = static_cast<std::size_t>(side[s]->joint[L]);
          if (sjws.driven_[j]) lo[j] += t.d_lo, hi[j] += t.d_hi;
          sjws.pull_back(*side[s], l, static_cast<std::size_t>(t.input), t.d_p, lo, hi);
        };
        if (n == 0) continue;
        if (n > 1) {
          clear(sjws.lo_a_, sjws.hi_a_);
          term_gradient(terms[0], sjws.lo_a_, sjws.hi_a_);
          for (int t = 1; t < n && !kink; ++t) {
            clear(sjws.lo_b_, sjws.hi_b_);
            term_gradient(terms[t], sjws.lo_b_, sjws.hi_b_);
            kink = !same();
          }
        }
        // d falls as the radius grows.
        Ws::RadiusTerm negated = terms[0];
        negated.d_p = -negated.d_p, negated.d_lo = -negated.d_lo, negated.d_hi = -negated.d_hi;
        term_gradient(negated, sjws.lo_, sjws.hi_);
      }
    if (kink) {
      clear(sjws.lo_, sjws.hi_);
      out.status = JacobianStatus::Kink;
      continue;
    }

    // The witness features: each hull's points within tol of its supporting plane.
    const Vec3 n_ab = d.direction, n_ba = -d.direction;
    // The pair's size: its volumes' bounding spheres (the cycle's, of the same volumes).
    const double extent = ws.pair_bounds_a(p).radius + ws.pair_bounds_b(p).radius;
    const double tol = options.feature_tolerance * (1.0 + extent + d.core_distance);
    std::size_t size[2] = {0, 0};
    for (int s = 0; s < 2; ++s) {
      const Vec3 normal = s == 0 ? n_ab : n_ba;  // outward, towards the other hull
      for (std::size_t k = 0; k < points[s].size(); ++k)
        if (normal.dot(points[s][k]) >= top[s] - tol) sjws.feature_[s][size[s]++] = static_cast<int>(k);
    }
    const auto feature_point = [&](int s, std::size_t f) { return points[s][static_cast<std::size_t>(sjws.feature_[s][f])]; };
    // Per side: whether its feature points all move alike along n (then any witness on
    // the feature gives the same derivative); else the witness's weights.
    bool agree[2];
    for (int s = 0; s < 2; ++s) {
      agree[s] = true;
      if (size[s] < 2) continue;
      clear(sjws.lo_a_, sjws.hi_a_);
      sjws.pull_back(*side[s], level[s], static_cast<std::size_t>(sjws.feature_[s][0]), n_ba, sjws.lo_a_, sjws.hi_a_);
      for (std::size_t f = 1; f < size[s] && agree[s]; ++f) {
        clear(sjws.lo_b_, sjws.hi_b_);
        sjws.pull_back(*side[s], level[s], static_cast<std::size_t>(sjws.feature_[s][f]), n_ba, sjws.lo_b_, sjws.hi_b_);
        agree[s] = same();
      }
    }
    // Weights where the rates differ: the other side's witness is one point (or any
    // point of a feature that agrees), or both are segments; anything else has no unique
    // witness pair.
    double w[2][3] = {{1, 0, 0}, {1, 0, 0}};
    bool unique = true;
    for (int s = 0; s < 2 && unique; ++s) {
      if (agree[s]) continue;
      const int o = 1 - s;
      if (size[o] == 1 || agree[o]) {
        const Vec3 x = size[o] == 1 ? feature_point(o, 0) : (o == 0 ? d.witness_a : d.witness_b);
        if (size[s] == 2) {
          const double t = detail::segment_parameter(x, feature_point(s, 0), feature_point(s, 1));
          w[s][0] = 1.0 - t, w[s][1] = t;
        } else if (size[s] != 3 ||
                   !detail::triangle_weights(x, feature_point(s, 0), feature_point(s, 1), feature_point(s, 2), w[s])) {
          unique = false;
        }
      } else if (size[0] == 2 && size[1] == 2) {
        double ps = 0.0, pt = 0.0;
        unique = detail::segment_segment_parameters(feature_point(0, 0), feature_point(0, 1), feature_point(1, 0),
                                                    feature_point(1, 1), ps, pt);
        w[0][0] = 1.0 - ps, w[0][1] = ps, w[1][0] = 1.0 - pt, w[1][1] = pt;
        agree[0] = agree[1] = false;
        break;
      } else {
        unique = false;
      }
    }
    if (!unique) {
      clear(sjws.lo_, sjws.hi_);
      out.status = JacobianStatus::NotUnique;
      continue;
    }
    // ∂|a − b| = n_ba·(∂a − ∂b), a = Σ w_f a_f: pulled back from each weighted point.
    for (int s = 0; s < 2; ++s) {
      const double sign = s == 0 ? 1.0 : -1.0;
      const std::size_t used = agree[s] ? 1 : std::min<std::size_t>(size[s], 3);
      for (std::size_t f = 0; f < used; ++f)
        sjws.pull_back(*side[s], level[s], static_cast<std::size_t>(sjws.feature_[s][f]),
                       (agree[s] ? sign : sign * w[s][f]) * n_ba, sjws.lo_, sjws.hi_);
    }
    out.status = JacobianStatus::Defined;
    out.n_ba = n_ba;
    --result.pairs_undefined;
    ++result.pairs_defined;

    // The joints' interval ends onto their inputs' (mimic multipliers: an end of the
    // joint's interval is an end of the input's, the other one for a negative multiplier),
    // then the braking intervals' derivatives.
    // d_lo_ and d_hi_ are 0 here: set below only for the inputs of touched joints, and
    // reset once read.
    for (const int j : sjws.touched_) {
      const auto J = static_cast<std::size_t>(j);
      const Joint& joint = joints[J];
      const auto i = static_cast<std::size_t>(joint.input.index());
      const double m = joint.multiplier;
      (m >= 0.0 ? sjws.d_lo_ : sjws.d_hi_)[i] += m * sjws.lo_[J];
      (m >= 0.0 ? sjws.d_hi_ : sjws.d_lo_)[i] += m * sjws.hi_[J];
      sjws.lo_[J] = sjws.hi_[J] = 0.0;
    }
    double* d_position = sjws.d_position_.data() + static_cast<std::size_t>(p) * n_inputs;
    double* d_velocity = sjws.d_velocity_.data() + static_cast<std::size_t>(p) * n_inputs;
    std::fill_n(d_position, n_inputs, 0.0);
    std::fill_n(d_velocity, n_inputs, 0.0);
    // The base a lifted pair is checked below is held: its inputs (a pose, a vehicle's
    // velocities) move the pair but have no derivative here.
    if (lifted)
      for (int l = level[1 - held]; l < ws.levels(body[1 - held]) - 1; ++l) {
        const FrameIndex f = model.body_path(body[1 - held])[static_cast<std::size_t>(l)];
        if (f == pair.frame) break;
        const Joint& joint = model.joint(model.path_joint(body[1 - held], l));
        if (joint.input.is_valid())
          d_position[joint.input.index()] = d_velocity[joint.input.index()] = kNaN;
      }
    for (const int j : sjws.touched_) {
      const auto i = static_cast<std::size_t>(joints[static_cast<std::size_t>(j)].input.index());
      if (sjws.d_lo_[i] == 0.0 && sjws.d_hi_[i] == 0.0) continue;
      const BrakingIntervalDerivative& bd = sjws.braking_[i];
      d_position[i] = sjws.d_lo_[i] * bd.lo_q + sjws.d_hi_[i] * bd.hi_q;
      d_velocity[i] = sjws.d_lo_[i] * bd.lo_v + sjws.d_hi_[i] * bd.hi_v;
      sjws.d_lo_[i] = sjws.d_hi_[i] = 0.0;  // a mimic's input is met once per joint: set once
    }
  }
  return result;
}

}  // namespace kinsweep
