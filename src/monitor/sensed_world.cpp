// The sensed world: set-up, snapshot building beside the cycle, and the cycle step.
// Proofs of the inflation and the stop time: docs/sensed-world.md.
#include "kinsweep/monitor/sensed_world.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <utility>

#include "kinsweep/core/error.hpp"
#include "kinsweep/joints/braking.hpp"
#include "kinsweep/monitor/frame_poses.hpp"

namespace kinsweep {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// X(a, q) of one joint at the state's nominal configuration (frame_poses' rule), without
// allocating: vehicle joints at the braking start, intervals at their midpoint.
Isometry nominal_joint(const Model& model, const State& state, const Joint& joint) {
  Isometry X = Isometry::Identity();
  if (joint.input < 0 || static_cast<std::size_t>(joint.input) >= state.inputs.size()) return X;
  const Input& input = model.input(joint.input);
  const InputState& s = state.inputs[static_cast<std::size_t>(joint.input)];
  using M = InputState::Mode;
  if (input.kind == InputKind::OneDof) {
    const double x = s.mode == M::PositionVelocity ? s.position : s.mode == M::Interval ? s.interval.mid() : 0.0;
    const double q = joint.multiplier * x + joint.offset;
    if (joint.kind == JointKind::Revolute) X = Eigen::AngleAxisd(q, joint.axis);
    if (joint.kind == JointKind::Prismatic) X = Eigen::Translation3d(q * joint.axis);
    return X;
  }
  const bool pose = s.mode == M::Pose;
  Vec3 t = pose ? s.xyz : Vec3::Zero();
  Vec3 rpy = pose ? s.rpy : Vec3::Zero();
  if (input.kind == InputKind::Planar) t.z() = 0.0, rpy.x() = 0.0, rpy.y() = 0.0;
  if (joint.kind == JointKind::Location) X = Eigen::Translation3d(t);
  if (joint.kind == JointKind::Orientation) X.linear() = rotation_rpy(rpy);
  return X;
}

// X_root_frame at the state's nominal configuration, walking the frame's path only.
Isometry nominal_pose(const Model& model, const State& state, FrameIndex frame) {
  Isometry X = Isometry::Identity();
  for (FrameIndex f = frame; f > 0; f = model.frame(f).parent) {
    const Joint& joint = model.joint(model.joint_below(f));
    X = joint.X_parent_joint * nominal_joint(model, state, joint) * X;
  }
  return X;
}

bool is_rigid(const Isometry& X) {
  if (!X.matrix().allFinite()) return false;
  const Mat3 R = X.linear();
  return (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-6 && R.determinant() > 0.0 &&
         X.matrix().row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1));
}

double now_us(const CycleOptions& o) {
  if (o.clock_us) return o.clock_us();
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Distance from a sphere to an axis-aligned box, 0 inside: a lower bound for the query.
double sphere_box_gap(const Vec3& c, double r, const Vec3& lo, const Vec3& hi) {
  const Vec3 d = (lo - c).cwiseMax(c - hi).cwiseMax(Vec3::Zero());
  const double gap = d.norm() * (1.0 - 1e-12) - r;
  return gap > 0.0 ? gap : 0.0;  // NaN becomes 0
}

}  // namespace

double sensed_now(const SensedOptions& o) {
  if (std::isfinite(o.now)) return o.now;
  if (o.clock_s) return o.clock_s();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

FrameIndex sensor_check_frame(const Model& model, FrameIndex frame) {
  FrameIndex check(0);
  for (FrameIndex f = frame; f > 0; f = model.frame(f).parent) {
    const Joint& joint = model.joint(model.joint_below(f));
    if (joint.kind == JointKind::Vehicle) check = joint.parent_frame;  // the last one found is nearest the root
  }
  return check;
}

SensedWorld::SensedWorld(const Model& model, std::vector<SensorSpec> specs) : model_(&model), specs_(std::move(specs)) {
  for (std::size_t s = 0; s < specs_.size(); ++s) {
    SensorSpec& spec = specs_[s];
    const std::string where = "sensor '" + spec.name + "'";
    const auto frame_of = [&](const std::string& name, const char* field) {
      const auto f = model.find_frame(name);
      require(f >= 0, where + ": " + field + ": unknown frame '" + name + "' in model '" + model.name() + "'");
      return f;
    };
    const auto nonnegative = [&](double x, const char* field) {
      require(std::isfinite(x) && x >= 0.0, where + ": " + field + " must be finite and >= 0 (got " + std::to_string(x) + ")");
    };
    attached_.push_back(frame_of(spec.frame, "frame"));
    require(is_rigid(spec.X_frame_sensor), where + ": pose (X_frame_sensor) is not a finite rigid transform");
    require(std::isfinite(spec.cells.resolution) && spec.cells.resolution > 0.0,
            where + ": resolution must be finite and > 0 (got " + std::to_string(spec.cells.resolution) + ")");
    nonnegative(spec.cells.point_radius, "point_radius");
    nonnegative(spec.obstacle_speed, "obstacle_speed");
    nonnegative(spec.self_padding, "self_padding");
    nonnegative(spec.capture_position_error, "capture_position_error");
    nonnegative(spec.capture_angle_error, "capture_angle_error");
    require(spec.max_age > 0.0, where + ": max_age must be > 0 (got " + std::to_string(spec.max_age) + ")");
    FrameIndex region_frame, ground_frame;
    if (spec.region) {
      region_frame = spec.region->frame.empty() ? attached_.back() : frame_of(spec.region->frame, "region.frame");
      require(is_rigid(spec.region->X_frame_box), where + ": region pose is not a finite rigid transform");
      require(spec.region->half_extents.allFinite() && spec.region->half_extents.minCoeff() >= 0.0,
              where + ": region half extents must be finite and >= 0");
    }
    if (spec.ground) {
      ground_frame = spec.ground->frame.empty() ? attached_.back() : frame_of(spec.ground->frame, "ground.frame");
      const double n = spec.ground->normal.norm();
      require(spec.ground->normal.allFinite() && n > 0.0, where + ": ground normal must be finite and non-zero");
      require(std::isfinite(spec.ground->offset) && std::isfinite(spec.ground->height),
              where + ": ground offset and height must be finite");
      spec.ground->offset /= n;
      spec.ground->normal /= n;
    }
    region_frame_.push_back(region_frame);
    ground_frame_.push_back(ground_frame);

    const FrameIndex check = sensor_check_frame(model, attached_.back());
    check_.push_back(check);
    std::vector<BodyIndex> bodies;
    std::vector<int> levels;
    for (const BodyIndex b : indices<BodyIndex>(model.bodies().size())) {
      const int level = model.path_level(b, check);
      if (level == static_cast<int>(model.body_path(b).size())) continue;
      bool moving = false;
      for (int l = 0; l < level && !moving; ++l) moving = model.joint(model.path_joint(b, l)).kind != JointKind::Fixed;
      if (!moving) continue;  // fixed in the check frame: it is the sensed world itself
      bodies.push_back(b);
      levels.push_back(level);
    }
    checked_.push_back(std::move(bodies));
    levels_.push_back(std::move(levels));
  }
  for (int s = 0; s < sensors(); ++s) feeds_.push_back(std::make_unique<SensorFeed>(*this, s));
}

SensedWorld::~SensedWorld() = default;

std::span<const BodyIndex> SensedWorld::checked_bodies(int sensor) const { return checked_[static_cast<std::size_t>(sensor)]; }
std::span<const int> SensedWorld::check_levels(int sensor) const { return levels_[static_cast<std::size_t>(sensor)]; }

SensorFeed::SensorFeed(const SensedWorld& world, int sensor) : world_(&world), sensor_(sensor) {}

IngestReport SensorFeed::ingest(std::span<const Vec3> p_sensor, const State& capture_state, double capture_time) {
  const SensedWorld& w = *world_;
  const Model& model = w.model();
  const SensorSpec& spec = w.spec(sensor_);
  require(std::isfinite(capture_time), "sensor '" + spec.name + "': capture_time must be finite");
  const std::vector<Isometry> X_root_frame = frame_poses(model, capture_state);  // throws naming the input
  const FrameIndex check = w.check_frame(sensor_);
  const Isometry X_check_root = X_root_frame[check.index()].inverse();
  const Isometry X_check_sensor = X_check_root * X_root_frame[w.attached_frame(sensor_).index()] * spec.X_frame_sensor;

  CloudFilter filter;
  if (spec.region) {
    const Isometry X_check_box = X_check_root * X_root_frame[w.region_frame_[static_cast<std::size_t>(sensor_)].index()] *
                                 spec.region->X_frame_box;
    filter.region = RegionBox{X_check_box, spec.region->half_extents};
  }
  if (spec.ground) {
    const Isometry X_check_frame = X_check_root * X_root_frame[w.ground_frame_[static_cast<std::size_t>(sensor_)].index()];
    GroundFilter g;
    g.normal = X_check_frame.linear() * spec.ground->normal;
    g.offset = g.normal.dot(X_check_frame * (spec.ground->offset * spec.ground->normal));
    g.height = spec.ground->height;
    filter.ground = g;
  }
  self_bodies_.clear();
  if (spec.self_filter) {
    for (const BodyIndex b : w.checked_bodies(sensor_)) {
      const Body& body = model.body(b);
      const Isometry X_check_link = X_check_root * X_root_frame[static_cast<std::size_t>(body.frame)];
      Ssch placed = body.shape;
      for (Vec3& p : placed.points) p = X_check_link * p;
      self_bodies_.push_back(std::move(placed));
    }
  }
  filter.self_bodies = self_bodies_;
  filter.self_padding = spec.self_padding;

  CloudSnapshot& slot = buffer_.back();
  // Transformed into the check frame while filtered: one pass over the frame.
  slot.stats = filter_cloud(p_sensor, X_check_sensor, filter, kept_);
  slot.cloud.rebuild(kept_, spec.cells);
  const double range = slot.stats.input_range;  // farthest finite point from the sensor origin
  // Rot3D1's bound: a point at distance r from the sensor moves by at most 2 sin(β/2)·r
  // when the sensor turns by β (2r for β >= π); plus the position error Δ. The rounding of
  // the transform adds a relative 1e-12.
  const double beta = spec.capture_angle_error;
  const double chord = beta >= std::numbers::pi ? 2.0 : 2.0 * std::sin(0.5 * beta);
  slot.capture_inflation = (spec.capture_position_error + chord * range) * (1.0 + 1e-12) +
                           1e-12 * (range + X_check_sensor.translation().norm());
  slot.capture_time = capture_time;
  slot.X_root_check = X_root_frame[check.index()];
  slot.valid = true;
  IngestReport report{slot.stats, slot.capture_inflation, slot.cloud.cells().size()};
  buffer_.publish();
  return report;
}

SensedWorkspace::SensedWorkspace(const SensedWorld& world, const Workspace& ws) {
  const Model& model = world.model();
  std::vector<FrameVolumes::Entry> entries;
  for (int s = 0; s < world.sensors(); ++s) {
    const auto bodies = world.checked_bodies(s);
    const auto levels = world.check_levels(s);
    for (std::size_t k = 0; k < bodies.size(); ++k) {
      entries.push_back(FrameVolumes::Entry{bodies[k], levels[k], s});
      SensedPair p;
      p.sensor = s;
      p.body = bodies[k];
      p.level = levels[k];
      p.frame = world.check_frame(s);
      p.distance.distance = 0.0;
      p.distance.exact = false;
      pairs_.push_back(p);
    }
  }
  snapshots_.assign(static_cast<std::size_t>(world.sensors()), nullptr);
  order_.assign(pairs_.size(), 0);
  lower_.assign(pairs_.size(), 0.0);
  cleared_.assign(pairs_.size(), 0);
  volumes_ = FrameVolumes(model, ws, entries);
  stack_.reserve(volumes_.clusters().size());
  moved_.assign(volumes_.largest(), Vec3::Zero());
  X_capture_now_.assign(static_cast<std::size_t>(world.sensors()), Isometry::Identity());
  moved_frame_.assign(static_cast<std::size_t>(world.sensors()), 0);
  usable_.assign(static_cast<std::size_t>(world.sensors()), 0);
  inflation_.assign(static_cast<std::size_t>(world.sensors()), 0.0);
}

double cycle_stop_time(const Model& model, const State& state, double horizon, InputIndex* missing_input) {
  if (missing_input) *missing_input = InputIndex();
  const auto inputs = model.inputs();
  if (state.inputs.size() != inputs.size()) return kNaN;
  const bool has_horizon = std::isfinite(horizon) && horizon >= 0.0;
  double t = 0.0;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const Input& input = inputs[i];
    const InputState& s = state.inputs[i];
    using M = InputState::Mode;
    double ti = 0.0;
    bool needs_horizon = false;
    try {
      if (input.kind == InputKind::OneDof) {
        if (s.mode == M::PositionVelocity) ti = stop_time(s.velocity, input.braking);
        if (s.mode == M::Interval) needs_horizon = !(s.interval.lo == s.interval.hi);
      } else if (input.kind == InputKind::Planar && s.mode == M::Pose) {
        if (s.from_velocity)
          ti = vehicle_stop_time(s.linear_velocity, s.angular_velocity, input.vehicle_braking);
        else
          needs_horizon = !(s.s.lo == 0.0 && s.s.hi == 0.0 && s.alpha.lo == 0.0 && s.alpha.hi == 0.0);
      }
      // Floating inputs have no motion of their own (pose errors only): 0.
    } catch (...) {  // parameters compute_motions also refuses: never reached after it
      if (missing_input) *missing_input = InputIndex(static_cast<int>(i));
      return kNaN;
    }
    if (needs_horizon) {
      if (!has_horizon) {
        if (missing_input) *missing_input = InputIndex(static_cast<int>(i));
        return kNaN;
      }
      ti = horizon;
    }
    if (!(ti <= t)) t = ti;  // NaN propagates
  }
  return t;
}

SensedResult update_sensed(const Model& model, const State& state, const Workspace& ws, SensedWorld& world,
                           SensedWorkspace& sws, const CycleOptions& cycle, const SensedOptions& options) {
  SensedResult r;
  r.verdict = Verdict::Safe;
  const double safety = model.safety_distance();
  const auto fail = [&](SensedError e, int sensor, InputIndex input = InputIndex()) {
    r.verdict = Verdict::Stop;
    if (r.error == SensedError::None) {
      r.error = e;
      r.error_sensor = sensor;
      r.error_input = input;
    }
  };
  const double now = sensed_now(options);
  bool moving = false;
  for (int s = 0; s < world.sensors(); ++s) moving = moving || world.spec(s).obstacle_speed > 0.0;
  InputIndex missing;
  const double t_stop = moving ? cycle_stop_time(model, state, options.horizon, &missing) : 0.0;
  r.stop_time = t_stop;

  const bool state_ok = state.inputs.size() == model.inputs().size();
  for (int s = 0; s < world.sensors(); ++s) {
    const auto su = static_cast<std::size_t>(s);
    const SensorSpec& spec = world.spec(s);
    const CloudSnapshot& snap = world.feed(s).latest();
    sws.snapshots_[su] = &snap;
    sws.usable_[su] = 0;
    if (!snap.valid) {
      fail(SensedError::NoSnapshot, s);
      continue;
    }
    const double age = now - snap.capture_time;
    if (!std::isfinite(age) || !state_ok) {
      fail(SensedError::NonFinite, s);
      continue;
    }
    if (age < 0.0) {
      fail(SensedError::FromFuture, s);
      continue;
    }
    if (age > spec.max_age) {
      fail(SensedError::Stale, s);
      continue;
    }
    double inflation = snap.capture_inflation;
    if (spec.obstacle_speed > 0.0) {
      if (!std::isfinite(t_stop)) {
        fail(SensedError::NoStopTime, s, missing);
        continue;
      }
      // v·(age + T_stop), rounded up by a relative margin.
      inflation += spec.obstacle_speed * (age + t_stop) * (1.0 + 1e-12);
    }
    if (!std::isfinite(inflation)) {
      fail(SensedError::NonFinite, s);
      continue;
    }
    // Ego-motion between capture and now: the robot's volumes, in the check frame at the
    // braking start, are mapped into the check frame at capture, where the cloud is.
    const Isometry X_root_check_now = nominal_pose(model, state, world.check_frame(s));
    const bool same = X_root_check_now.matrix() == snap.X_root_check.matrix();
    sws.moved_frame_[su] = same ? 0 : 1;
    sws.X_capture_now_[su] = same ? Isometry::Identity() : Isometry(snap.X_root_check.inverse() * X_root_check_now);
    if (!same && !sws.X_capture_now_[su].matrix().allFinite()) {
      fail(SensedError::NonFinite, s);
      continue;
    }
    sws.inflation_[su] = inflation;
    sws.usable_[su] = 1;
  }

  // Limited: distances above `needed` are not wanted (the verdict's safety distance, or the
  // cycle's refine_below when larger), and bounds may stand for them.
  const bool limited = cycle.budget_us > 0 || cycle.max_refinements >= 0 || std::isfinite(cycle.refine_below) ||
                       options.budget_us > 0 || options.max_exact >= 0;
  const double needed = std::isfinite(cycle.refine_below) ? std::max(safety, cycle.refine_below) : safety;
  auto& pairs = sws.pairs_;
  const std::size_t n = pairs.size();
  sws.volumes_.update();
  const double start_us = options.budget_us > 0 ? now_us(cycle) : 0.0;
  bool out_of_budget = false;
  const auto spent = [&] {
    if (!out_of_budget && options.budget_us > 0) out_of_budget = now_us(cycle) - start_us >= options.budget_us;
    return out_of_budget;
  };
  // One query of volume `v` (the check frame now), mapped into the check frame at capture.
  const auto query = [&](SschView v, std::size_t su, const CloudQueryOptions& q) {
    if (v.points.empty()) {  // unbounded (FrameVolumes without buffers): contact
      CloudDistance d;
      d.distance = 0.0;
      d.exact = false;
      return d;
    }
    const Isometry& X = sws.X_capture_now_[su];
    if (sws.moved_frame_[su]) {
      for (std::size_t i = 0; i < v.points.size(); ++i) sws.moved_[i] = X * v.points[i];
      // The rigid map rounds by a few ulps of the coordinates: grow the radius by a margin.
      double scale = 1.0 + X.translation().norm();
      for (const Vec3& x : v.points) scale = std::max(scale, x.norm());
      v = SschView{std::span<const Vec3>(sws.moved_).first(v.points.size()), v.radius + 1e-12 * scale};
    }
    CloudDistance d = cloud_distance(v, sws.snapshots_[su]->cloud, q, sws.scratch_);
    if (sws.moved_frame_[su]) {
      const Isometry X_now_capture = X.inverse();
      d.witness_body = X_now_capture * d.witness_body;
      d.witness_cloud = X_now_capture * d.witness_cloud;
    }
    return d;
  };
  const auto queryable = [&](std::size_t su) { return sws.usable_[su] && !sws.snapshots_[su]->cloud.empty(); };
  // A coarse volume can only clear bodies, not stop them: its query ends at `needed`.
  const auto coarse_options = [&](std::size_t su) {
    CloudQueryOptions q;
    q.inflation = sws.inflation_[su];
    q.stop_above = needed;
    q.stop_at_or_below = needed;
    q.max_exact = out_of_budget ? 0 : options.max_exact;
    return q;
  };

  // Limited, clusters first: a ball around several bodies' volumes, swept and queried
  // once, clears them all when it is farther than `needed`; else its sub-clusters are
  // tried. Unlimited (exact distances) every body is queried with its full volume.
  std::fill(sws.cleared_.begin(), sws.cleared_.end(), 0);
  if (limited && options.clusters) {
    const auto clusters = sws.volumes_.clusters();
    const auto members = sws.volumes_.members();
    sws.stack_.clear();
    for (int c = static_cast<int>(clusters.size()) - 1; c >= 0; --c)
      if (clusters[static_cast<std::size_t>(c)].root) sws.stack_.push_back(c);
    while (!sws.stack_.empty() && !spent()) {
      const int c = sws.stack_.back();
      sws.stack_.pop_back();
      const FrameVolumes::Cluster& cl = clusters[static_cast<std::size_t>(c)];
      const auto su = static_cast<std::size_t>(pairs[static_cast<std::size_t>(members[static_cast<std::size_t>(cl.first)])].sensor);
      if (!queryable(su)) continue;
      CloudDistance d = query(sws.volumes_.cluster_coarse(model, ws, c), su, coarse_options(su));
      d.exact = false;  // a bound of each member's distance
      if (d.distance > needed) {
        for (int i = cl.first; i < cl.first + cl.count; ++i) {
          const auto k = static_cast<std::size_t>(members[static_cast<std::size_t>(i)]);
          sws.cleared_[k] = 1;
          pairs[k].distance = d;
          pairs[k].inflation = sws.inflation_[su];
          ++r.cluster_cleared;
        }
        continue;
      }
      for (int child = cl.child_first + cl.child_count - 1; child >= cl.child_first; --child) sws.stack_.push_back(child);
    }
  }

  // Limited, each remaining body's coarse check-frame volume is queried first (its bounding
  // ball swept through the joints sweep() stops above): it clears most bodies at a
  // fraction of the cost. Smallest lower bound first, for the budget.
  for (std::size_t k = 0; k < n; ++k) {
    sws.order_[k] = static_cast<int>(k);
    const SensedPair& p = pairs[k];
    const auto su = static_cast<std::size_t>(p.sensor);
    sws.lower_[k] = 0.0;
    if (sws.cleared_[k]) {
      sws.lower_[k] = p.distance.distance;
    } else if (limited && sws.usable_[su] && sws.snapshots_[su]->cloud.empty()) {
      sws.lower_[k] = std::numeric_limits<double>::infinity();  // nothing to come near
    } else if (limited && queryable(su)) {
      const BoundingSphere& b = sws.volumes_.coarse_bounds(model, ws, static_cast<int>(k));
      const auto& root = sws.snapshots_[su]->cloud.nodes()[0];
      sws.lower_[k] = sphere_box_gap(sws.X_capture_now_[su] * b.center, b.radius + sws.inflation_[su], root.lo, root.hi);
    }
  }
  if (limited)
    std::sort(sws.order_.begin(), sws.order_.end(), [&](int x, int y) {
      return sws.lower_[static_cast<std::size_t>(x)] < sws.lower_[static_cast<std::size_t>(y)] ||
             (sws.lower_[static_cast<std::size_t>(x)] == sws.lower_[static_cast<std::size_t>(y)] && x < y);
    });

  for (std::size_t c = 0; c < n; ++c) {
    const int k = sws.order_[c];
    SensedPair& p = pairs[static_cast<std::size_t>(k)];
    const auto su = static_cast<std::size_t>(p.sensor);
    if (sws.cleared_[static_cast<std::size_t>(k)]) continue;
    if (!sws.usable_[su]) {
      p.inflation = 0.0;
      p.distance = CloudDistance{};
      p.distance.distance = 0.0;  // fail safe: nothing is known
      p.distance.exact = false;
      continue;
    }
    if (limited && spent()) {  // out of budget: the bound the order was sorted by, no more sweeps
      p.inflation = sws.inflation_[su];
      p.distance = CloudDistance{};
      p.distance.distance = sws.lower_[static_cast<std::size_t>(k)];
      p.distance.exact = false;
      continue;
    }
    CloudQueryOptions q;
    q.inflation = sws.inflation_[su];
    if (limited) {
      q.stop_above = needed;
      q.max_exact = options.max_exact;
      // Within the safety distance the verdict is STOP: no need to find the nearest cell.
      q.stop_at_or_below = safety;
    }
    p.inflation = q.inflation;
    if (limited && sws.volumes_.from_level(k) != p.level) {
      p.distance = query(sws.volumes_.coarse(model, ws, k), su, coarse_options(su));
      p.distance.exact = false;  // a bound of the body's distance, whatever it is of the ball's
      if (p.distance.distance > needed) continue;  // certified clear
    }
    p.distance = query(sws.volumes_.full(model, ws, k), su, q);
    r.full_volumes += sws.volumes_.from_level(k) != p.level;
  }

  for (std::size_t k = 0; k < n; ++k) {
    const CloudDistance& d = pairs[k].distance;
    if (d.exact)
      ++r.exact;
    else
      ++r.bounded;
    if (!(d.distance > safety)) r.verdict = Verdict::Stop;  // NaN stops too
    if (r.closest < 0 || d.distance < r.min_distance) {
      r.closest = static_cast<int>(k);
      r.min_distance = d.distance;
    }
  }
  sws.result_ = r;
  return r;
}

CycleResult run_cycle(const Model& model, const State& state, Workspace& ws, SensedWorld& world, SensedWorkspace& sws,
                      const CycleOptions& cycle, const SensedOptions& options) {
  CycleResult r = run_cycle(model, state, ws, cycle);
  if (r.error != StateError::None) {
    sws.result_ = SensedResult{};  // Stop, with the state's error in r
    return r;
  }
  if (update_sensed(model, state, ws, world, sws, cycle, options).verdict == Verdict::Stop) r.verdict = Verdict::Stop;
  return r;
}

std::string describe_error(const Model& model, const SensedWorld& world, const SensedResult& result) {
  if (result.error == SensedError::None) return "";
  const std::string sensor = result.error_sensor >= 0 && result.error_sensor < world.sensors()
                                 ? "sensor '" + world.spec(result.error_sensor).name + "'"
                                 : std::string("sensed world");
  switch (result.error) {
    case SensedError::None: return "";
    case SensedError::NoSnapshot: return sensor + ": no cloud received yet";
    case SensedError::Stale: return sensor + ": cloud older than max_age";
    case SensedError::FromFuture: return sensor + ": cloud captured after the current time (clocks disagree)";
    case SensedError::NonFinite: return sensor + ": the current time, cloud age or inflation is not finite";
    case SensedError::NoStopTime: {
      const std::string input = result.error_input >= 0 && result.error_input < static_cast<int>(model.inputs().size())
                                    ? "joint '" + model.input(result.error_input).name + "'"
                                    : std::string("an input");
      return sensor + ": obstacle speed > 0 but " + input +
             " is given without a velocity, so its time to standstill is unknown: give a horizon (--horizon)";
    }
  }
  return sensor + ": error";
}

}  // namespace kinsweep
