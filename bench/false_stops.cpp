// How often the monitor's STOP is not needed: seeded random states of every bundled robot,
// the verdict under each operation choice, and for each state a search of its motion set
// for a configuration at or below the safety distance (docs/false-stops.md).
//
//   kinsweep_false_stops [--small] [--states N] [--seed S] [--json FILE] [--refined] [--report] [--robot NAME]
//                        [--search-scale K] [--boxes N] [--cycle-boxes M] [--whole-sweeps] [--verdict]
//
// --small: 8 states per robot (the ctest run); default 300. --refined: every variant also
// in the monitor's refinement mode (cycle_options(true)), in columns of its own. --robot:
// one robot only. --search-scale: K times the samples, corners and optimiser steps of the
// truth search (a larger K finding contact in a "false" stop shows the search missed it).
// --boxes, --cycle-boxes: the refined mode's sub-boxes per pair and per cycle
// (SubdivisionOptions; default 64 and 32). --report: the refined mode re-checks and
// subdivides every stopping pair (CycleOptions::recheck_every_lifted_pair,
// subdivide_every_stopping_pair), as `kinsweep sweep` reports do. --whole-sweeps and
// --verdict: see their flags below.
//
// A state is a collision-free posture at rest plus random velocities; the braking model
// (joints/braking.hpp) turns them into the motion set: a box of input intervals, and for
// a vehicle the circular-braking set {X_veh(λs', λα') : λ ∈ [0,1], s' ∈ s, α' ∈ alpha}.
// The truth is searched with a forward kinematics of its own (from each joint's
// X_parent_joint and axis; the library's sweep is not called) and the exact distance of
// the bodies' static SSCHs: corners and random samples of the box, then a compass search
// from the closest samples, the result confirmed by the reference distance. A STOP with
// no configuration found at or below the safety distance is a false stop (an upper bound:
// the search can miss one). A SAFE verdict, or a pair distance above the safety distance,
// where the search finds contact is a missed stop: the program prints it and exits 1.
// Exit 2 on any input error or when the kinematics disagree with the monitor at rest.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/joints/braking.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/monitor/workspace.hpp"

using namespace kinsweep;

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = 3.14159265358979323846;

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The refined mode's sub-boxes per pair and per cycle (--boxes, --cycle-boxes).
int refined_boxes = SubdivisionOptions::kDefaultBoxes;
int refined_cycle_boxes = SubdivisionOptions{}.max_boxes_per_cycle;

// Every CycleOptions of the benchmark. `refined`: stopping pairs are subdivided
// (CycleOptions::subdivision); one-shot: subdivision off.
// --report: the refined mode re-checks and subdivides every stopping pair, as `sweep`'s
// report does, instead of stopping at the first that confirms STOP (the verdict is the
// same; its loose-pair count then measures the report's table).
bool report_mode = false;
// --whole-sweeps: the refined mode's stopping cycles are timed a second time, interleaved,
// with every sub-box swept whole (SubdivisionOptions::reuse_chains false): the gain of
// re-sweeping only the split joint's chain, side by side.
bool compare_whole_sweeps = false;
// --verdict: the timed cycles refine only the pairs at or below the safety distance
// (CycleOptions::refine_below), the verdict cycle of `kinsweep bench`'s Fig. 8 rows, instead
// of every pair. The verdicts are the same; the stop cycles then show what a stopping
// cycle costs the real-time loop.
bool verdict_cycle = false;

CycleOptions cycle_options(bool refined, double refine_below = std::numeric_limits<double>::infinity()) {
  CycleOptions options;
  options.refine_below = refine_below;
  options.subdivision.max_boxes = refined ? refined_boxes : 0;
  options.subdivision.max_boxes_per_cycle = refined_cycle_boxes;
  options.recheck_every_lifted_pair = options.subdivide_every_stopping_pair = refined && report_mode;
  return options;
}

const char* mode_name(bool refined) { return refined ? "refined" : "one-shot"; }

// ---------------------------------------------------------------------------------------
// The robots and their state distributions.

// Braking of the models whose files give none (the loaders' default has no latency):
// justin_like's file values, for every 1-DOF input.
const JointBraking kRevoluteBraking{.latency = 0.004, .deceleration = 8.0, .safety_factor = 2.0,
                                    .position_uncertainty = 0.001, .velocity_uncertainty = 0.01};
const JointBraking kPrismaticBraking{.latency = 0.004, .deceleration = 2.0, .safety_factor = 2.0,
                                     .position_uncertainty = 0.0005, .velocity_uncertainty = 0.005};

struct Robot {
  std::string name;
  std::string path;
  std::optional<std::string> srdf = std::nullopt;
  bool file_braking = false;  ///< use the model file's braking (else kRevoluteBraking / kPrismaticBraking)
  double revolute_speed = 1.0;   ///< joint velocities uniform in ± this [rad/s]
  double prismatic_speed = 0.2;  ///< [m/s]
  /// Postures whose smallest pair distance at rest is within the safety distance plus
  /// this [m] are always kept; others with probability kFarShare (near-contact states).
  double near_band = 0.05;
  /// 1-DOF postures uniform in this share of the range on either side of the coordinate
  /// nearest 0 (1: the whole range; smaller keeps humanoids out of self-contact).
  double posture_spread = 1.0;
  // Planar inputs: base pose region and velocities; vehicle_moves false holds it still.
  Interval base_x{0, 0}, base_y{0, 0};
  bool vehicle_moves = false;
  double linear_speed = 0.0, angular_speed = 0.0;  ///< v, ω uniform in ± these [m/s, rad/s]
  std::vector<std::string> vehicle_ops = {""};  ///< "" keeps the file's
};

constexpr double kFarShare = 0.25;
const char* const kRevoluteOps[] = {"circ1", "circ2", "circn:4", "circn:8"};

std::vector<Robot> robots() {
  std::vector<Robot> r;
  r.push_back({.name = "panda_primitives", .path = "tests/data/panda/panda_primitives.urdf",
               .srdf = "tests/data/panda/panda.srdf", .revolute_speed = 2.0});
  r.push_back({.name = "panda_fitted", .path = "tests/data/panda/panda.fitted.yaml", .revolute_speed = 2.0});
  r.push_back({.name = "ur5_fitted", .path = "tests/data/ur5/ur5.fitted.yaml", .revolute_speed = 2.5});
  r.push_back({.name = "stretch_fitted", .path = "tests/data/stretch/stretch_re2.fitted.yaml", .revolute_speed = 1.0,
               .prismatic_speed = 0.2});
  r.push_back({.name = "talos_fitted", .path = "tests/data/talos/talos.fitted.yaml", .revolute_speed = 0.3,
               .posture_spread = 0.25});
  Robot justin{.name = "justin_like_vehicle", .path = "models/justin_like/justin_like.yaml", .file_braking = true,
               .revolute_speed = 0.7, .near_band = 0.08, .base_x = {-1.0, 0.6}, .base_y = {-1.3, 1.0},
               .vehicle_moves = true, .linear_speed = 0.4, .angular_speed = 0.6,
               .vehicle_ops = {"vehicle_circ:1", "vehicle_circ:2", "vehicle_circ:4"}};
  r.push_back(justin);
  justin.name = "justin_like_fixed";
  justin.vehicle_moves = false;
  justin.vehicle_ops = {""};
  r.push_back(justin);
  return r;
}

// ---------------------------------------------------------------------------------------
// An independent forward kinematics over the motion set's variables.

// One state: the posture at rest (per input) and the box of the motion set. 1-DOF inputs
// have one variable (the input coordinate); planar inputs three (λ, s', α'), floating none.
struct Sample {
  std::vector<double> q;          ///< 1-DOF position at rest, per input
  std::vector<double> velocity;   ///< 1-DOF velocity, per input
  std::vector<Vec3> xyz;          ///< planar / floating pose, per input
  std::vector<double> yaw;
  std::vector<double> v, omega;   ///< planar velocities
  std::vector<Interval> box;      ///< per variable
};

class Kinematics {
 public:
  explicit Kinematics(const Model& model) : model_(model) {
    for (const Input& in : model.inputs()) {
      var_begin_.push_back(variables_);
      variables_ += in.kind == InputKind::OneDof ? 1 : in.kind == InputKind::Planar ? 3 : 0;
    }
    for (const Joint& j : model.joints())
      if (j.kind == JointKind::Custom) throw Error("false_stops: joint '" + j.name + "' is custom; no kinematics for it");
  }

  int variables() const { return variables_; }
  int var_begin(int input) const { return var_begin_[static_cast<std::size_t>(input)]; }

  /// T_parent_child of joint j at the variables x (1-DOF: X_parent_joint · X(axis, q)).
  Isometry joint_transform(int j, const Sample& s, const std::vector<double>& x) const {
    const Joint& joint = model_.joints()[static_cast<std::size_t>(j)];
    Isometry X = joint.X_parent_joint;
    if (joint.kind == JointKind::Fixed || joint.input < 0) return X;
    const std::size_t in = static_cast<std::size_t>(joint.input);
    const int k = var_begin_[in];
    switch (joint.kind) {
      case JointKind::Revolute:
        return X * Eigen::AngleAxisd(joint.multiplier * x[k] + joint.offset, joint.axis);
      case JointKind::Prismatic:
        return X * Eigen::Translation3d((joint.multiplier * x[k] + joint.offset) * joint.axis);
      case JointKind::Location:
        return X * Eigen::Translation3d(s.xyz[in]);
      case JointKind::Orientation:
        return X * Eigen::AngleAxisd(s.yaw[in], Vec3::UnitZ());
      case JointKind::Vehicle: {
        // Eq. (20): rotate by α about z, translate by s·(sin α / α, (1 − cos α)/α).
        const double lambda = x[k], sv = lambda * x[k + 1], a = lambda * x[k + 2];
        const double gx = std::abs(a) < 1e-9 ? 1.0 - a * a / 6 : std::sin(a) / a;
        const double gy = std::abs(a) < 1e-9 ? a / 2 : (1.0 - std::cos(a)) / a;
        return X * Eigen::Translation3d(sv * gx, sv * gy, 0.0) * Eigen::AngleAxisd(a, Vec3::UnitZ());
      }
      default:
        return X;
    }
  }

  /// X_ancestor_frame: the pose of `frame` in its ancestor frame `ancestor`.
  Isometry pose_in(int frame, int ancestor, const Sample& s, const std::vector<double>& x) const {
    Isometry X = Isometry::Identity();
    while (frame != ancestor) {
      const Frame& f = model_.frames()[static_cast<std::size_t>(frame)];
      X = joint_transform(f.parent_joint, s, x) * X;
      frame = f.parent;
    }
    return X;
  }

  /// The variables whose inputs drive a joint between the pair's bodies and its common
  /// frame, and that move in this state (box width > 0).
  std::vector<int> pair_variables(const BodyPair& pair, const Sample& s) const {
    std::vector<int> vars;
    for (int body : {pair.a, pair.b})
      for (int frame = model_.bodies()[static_cast<std::size_t>(body)].frame; frame != pair.frame;) {
        const Frame& f = model_.frames()[static_cast<std::size_t>(frame)];
        const int input = model_.joints()[static_cast<std::size_t>(f.parent_joint)].input;
        if (input >= 0) {
          const int count = model_.inputs()[static_cast<std::size_t>(input)].kind == InputKind::OneDof ? 1 : 3;
          for (int k = var_begin_[static_cast<std::size_t>(input)]; k < var_begin_[static_cast<std::size_t>(input)] + count; ++k)
            if (s.box[static_cast<std::size_t>(k)].width() > 0 && std::find(vars.begin(), vars.end(), k) == vars.end())
              vars.push_back(k);
        }
        frame = f.parent;
      }
    return vars;
  }

 private:
  const Model& model_;
  std::vector<int> var_begin_;
  int variables_ = 0;
};

// Pair distances of the static SSCHs at a configuration, in the pair's common frame.
class PairDistance {
 public:
  PairDistance(const Model& model, const Kinematics& kin) : model_(model), kin_(kin) {}

  double operator()(int p, const Sample& s, const std::vector<double>& x, bool reference = false) {
    const BodyPair& pair = model_.pairs()[static_cast<std::size_t>(p)];
    const Body& a = model_.bodies()[static_cast<std::size_t>(pair.a)];
    const Body& b = model_.bodies()[static_cast<std::size_t>(pair.b)];
    place(a, kin_.pose_in(a.frame, pair.frame, s, x), pa_);
    place(b, kin_.pose_in(b.frame, pair.frame, s, x), pb_);
    if (reference) {
      const double core = reference_hull_distance(pa_, pb_).distance;
      return std::max(0.0, core - a.shape.radius - b.shape.radius);
    }
    return ssch_distance({pa_, a.shape.radius}, {pb_, b.shape.radius}).distance;
  }

 private:
  static void place(const Body& body, const Isometry& X_common_body, std::vector<Vec3>& out) {
    out.clear();
    for (const Vec3& p_body : body.shape.points) out.push_back(X_common_body * p_body);
  }
  const Model& model_;
  const Kinematics& kin_;
  std::vector<Vec3> pa_, pb_;
};

// ---------------------------------------------------------------------------------------
// States.

bool is_prismatic(const Model& model, const Input& in) {
  return !in.joints.empty() && model.joints()[static_cast<std::size_t>(in.joints.front())].kind == JointKind::Prismatic;
}

// The monitor's state for a sample: the braking intervals as explicit intervals (the
// 1-DOF braking is the benchmark's, see kRevoluteBraking), the vehicle from (v, ω).
State monitor_state(const Model& model, const Kinematics& kin, const Sample& s, bool at_rest) {
  State state = State::null(model);
  for (std::size_t i = 0; i < model.inputs().size(); ++i) {
    const Input& in = model.inputs()[i];
    InputState& x = state.inputs[i];
    if (in.kind == InputKind::OneDof) {
      x.mode = InputState::Mode::Interval;
      x.interval = at_rest ? Interval{s.q[i], s.q[i]} : s.box[static_cast<std::size_t>(kin.var_begin(static_cast<int>(i)))];
      continue;
    }
    x.mode = InputState::Mode::Pose;
    x.xyz = s.xyz[i];
    x.rpy = Vec3(0, 0, s.yaw[i]);
    if (in.kind == InputKind::Planar && !at_rest && (s.v[i] != 0 || s.omega[i] != 0)) {
      x.from_velocity = true;
      x.linear_velocity = s.v[i];
      x.angular_velocity = s.omega[i];
    }
  }
  return state;
}

// The configuration at rest: every 1-DOF variable at its position, the vehicle at λ = 0.
std::vector<double> rest_config(const Model& model, const Kinematics& kin, const Sample& s) {
  std::vector<double> x(static_cast<std::size_t>(kin.variables()), 0.0);
  for (std::size_t i = 0; i < model.inputs().size(); ++i)
    if (model.inputs()[i].kind == InputKind::OneDof) x[static_cast<std::size_t>(kin.var_begin(static_cast<int>(i)))] = s.q[i];
  return x;
}

const JointBraking& braking_of(const Robot& robot, const Model& model, const Input& in) {
  if (robot.file_braking) return in.braking;
  return is_prismatic(model, in) ? kPrismaticBraking : kRevoluteBraking;
}

// The motion-set box of a posture with velocities: braking_interval per 1-DOF input,
// (λ, s', α') ∈ [0,1] × s × alpha per planar input (vehicle_braking_intervals).
void fill_box(const Robot& robot, const Model& model, const Kinematics& kin, Sample& s) {
  s.box.assign(static_cast<std::size_t>(kin.variables()), Interval{});
  for (std::size_t i = 0; i < model.inputs().size(); ++i) {
    const Input& in = model.inputs()[i];
    const std::size_t k = static_cast<std::size_t>(kin.var_begin(static_cast<int>(i)));
    if (in.kind == InputKind::OneDof) {
      s.box[k] = braking_interval(s.q[i], s.velocity[i], braking_of(robot, model, in), in.limits);
    } else if (in.kind == InputKind::Planar && (s.v[i] != 0 || s.omega[i] != 0)) {
      const VehicleBrakingIntervals vb = vehicle_braking_intervals(s.v[i], s.omega[i], in.vehicle_braking);
      s.box[k] = {0.0, 1.0};
      s.box[k + 1] = vb.s;
      s.box[k + 2] = vb.alpha;
    }
  }
}

struct RestCheck {
  double max_deviation = 0.0;  ///< largest |monitor − own| pair distance at rest [m]
  int pairs_compared = 0;
};

// A random posture at rest with random velocities (the box is filled by fill_box).
Sample draw_posture(const Robot& robot, const Model& model, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  const std::size_t n = model.inputs().size();
  Sample s;
  s.q.assign(n, 0.0), s.velocity.assign(n, 0.0), s.xyz.assign(n, Vec3::Zero()), s.yaw.assign(n, 0.0);
  s.v.assign(n, 0.0), s.omega.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const Input& in = model.inputs()[i];
    if (in.kind == InputKind::OneDof) {
      const Interval range = in.limits ? *in.limits : Interval{-kPi, kPi};
      const double c = std::clamp(0.0, range.lo, range.hi);
      s.q[i] = uniform(c - robot.posture_spread * (c - range.lo), c + robot.posture_spread * (range.hi - c));
      const double speed = is_prismatic(model, in) ? robot.prismatic_speed : robot.revolute_speed;
      s.velocity[i] = uniform(-speed, speed);
    } else if (in.kind == InputKind::Planar) {
      s.xyz[i] = Vec3(uniform(robot.base_x.lo, robot.base_x.hi), uniform(robot.base_y.lo, robot.base_y.hi), 0.0);
      s.yaw[i] = uniform(-kPi, kPi);
      if (robot.vehicle_moves) {
        s.v[i] = uniform(-robot.linear_speed, robot.linear_speed);
        s.omega[i] = uniform(-robot.angular_speed, robot.angular_speed);
      }
    }
  }
  return s;
}

// Link pairs in contact (at or below the safety distance) in at least kTouchingShare of
// kPilotPostures random postures at rest: bodies whose fitted hulls overlap wherever the
// joints are. Such a pair stops the robot everywhere; an SRDF would disable it, and the
// benchmark does (each robot's count is reported).
constexpr int kPilotPostures = 200;
constexpr double kTouchingShare = 0.5;

std::vector<std::pair<std::string, std::string>> touching_pairs(const Robot& robot, const Model& model,
                                                                std::mt19937_64& rng) {
  const Kinematics kin(model);
  Workspace ws(model);
  std::vector<int> count(model.pairs().size(), 0);
  for (int k = 0; k < kPilotPostures; ++k) {
    Sample s = draw_posture(robot, model, rng);
    fill_box(robot, model, kin, s);
    const CycleResult r = run_cycle(model, monitor_state(model, kin, s, true), ws, cycle_options(false));
    if (r.error != StateError::None) throw Error("false_stops: " + describe_error(model, r));
    for (const PairIndex p : indices<PairIndex>(count.size())) count[p] += ws.pairs()[p].distance.distance <= model.safety_distance();
  }
  std::vector<std::pair<std::string, std::string>> out;
  for (const PairIndex p : indices<PairIndex>(count.size())) {
    if (count[p] < kTouchingShare * kPilotPostures) continue;
    const BodyPair& pair = model.pairs()[p];
    const auto link = [&](int body) {
      return model.frames()[static_cast<std::size_t>(model.bodies()[static_cast<std::size_t>(body)].frame)].name;
    };
    const std::pair<std::string, std::string> names{link(pair.a), link(pair.b)};
    if (std::find(out.begin(), out.end(), names) == out.end()) out.push_back(names);
  }
  return out;
}

// An SRDF with the robot's own disabled pairs (robot.srdf) and `extra`, in a temporary file.
std::string write_srdf(const Robot& robot, const std::vector<std::pair<std::string, std::string>>& extra) {
  std::string text = "<robot name=\"" + robot.name + "\">\n</robot>\n";
  if (robot.srdf) {
    std::FILE* in = std::fopen(robot.srdf->c_str(), "rb");
    if (!in) throw Error("false_stops: cannot read '" + *robot.srdf + "'");
    text.clear();
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, in)) > 0;) text.append(buf, n);
    std::fclose(in);
  }
  std::string lines;
  for (const auto& [a, b] : extra)
    lines += "  <disable_collisions link1=\"" + a + "\" link2=\"" + b + "\" reason=\"TouchingInMostPostures\"/>\n";
  const std::size_t end = text.rfind("</robot>");
  if (end == std::string::npos) throw Error("false_stops: no </robot> in '" + robot.srdf.value_or("") + "'");
  text.insert(end, lines);
  const std::string path = "/tmp/kinsweep_false_stops_" + std::to_string(::getpid()) + "_" + robot.name + ".srdf";
  std::FILE* out = std::fopen(path.c_str(), "wb");
  if (!out) throw Error("false_stops: cannot write '" + path + "'");
  std::fwrite(text.data(), 1, text.size(), out);
  std::fclose(out);
  return path;
}

// Draws one state: postures at rest until one is collision-free by both the monitor and
// the own kinematics (and near contact, or one of the kFarShare others), then velocities.
Sample draw_state(const Robot& robot, const Model& model, const Kinematics& kin, Workspace& ws, PairDistance& dist,
                  std::mt19937_64& rng, RestCheck& check, int* attempts) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double safety = model.safety_distance();
  constexpr int kMaxAttempts = 400, kGiveUp = 200'000;
  for (int attempt = 1; attempt <= kGiveUp; ++attempt) {
    Sample s = draw_posture(robot, model, rng);
    const double keep = unit(rng);
    fill_box(robot, model, kin, s);
    const CycleResult rest = run_cycle(model, monitor_state(model, kin, s, true), ws, cycle_options(false));
    if (rest.error != StateError::None) throw Error("false_stops: " + describe_error(model, rest));
    if (rest.verdict == Verdict::Stop) continue;
    // The own kinematics against the monitor at zero motion: the same static SSCHs.
    const std::vector<double> x = rest_config(model, kin, s);
    double closest = std::numeric_limits<double>::infinity();
    for (const PairIndex p : indices<PairIndex>(model.pairs().size())) {
      const double d = dist(p, s, x);
      closest = std::min(closest, d);
      const DistanceResult& m = ws.pairs()[p].distance;
      if (is_exact(m.status) && !ws.pairs()[p].in_common_frame) {
        check.max_deviation = std::max(check.max_deviation, std::abs(m.distance - d));
        ++check.pairs_compared;
      }
    }
    if (closest <= safety) continue;
    if (closest > safety + robot.near_band && keep > kFarShare && attempt < kMaxAttempts) continue;
    *attempts += attempt;
    return s;
  }
  throw Error("false_stops: " + robot.name + ": no collision-free posture in " + std::to_string(kGiveUp) + " draws");
}

// ---------------------------------------------------------------------------------------
// The truth: the least pair distance found in a state's motion set.

struct PairSearch {
  double distance = std::numeric_limits<double>::infinity();  ///< least found (reference distance) [m]
  int evaluations = 0;
};

// Corners of the pair's variables (all when few, else random ones), uniform samples of
// its box, then a compass search from the three closest. Stops at the first distance at or
// below `stop_at`. The least value found is re-evaluated with the reference distance.
PairSearch search_pair(int p, const Sample& s, const std::vector<int>& vars, const std::vector<double>& rest,
                       PairDistance& dist, double stop_at, int scale, std::mt19937_64& rng) {
  PairSearch out;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> x = rest, best_x = rest;
  double best = std::numeric_limits<double>::infinity();
  struct Start {
    double d;
    std::vector<double> x;
  };
  const std::size_t kept = 2 + static_cast<std::size_t>(scale);
  std::vector<Start> starts;  // the closest samples, seeds of the compass search
  const auto evaluate = [&](const std::vector<double>& y) {
    const double d = dist(p, s, y);
    ++out.evaluations;
    if (d < best) best = d, best_x = y;
    if (starts.size() < kept || d < starts.back().d) {
      if (starts.size() == kept) starts.pop_back();
      starts.push_back({d, y});
      std::sort(starts.begin(), starts.end(), [](const Start& a, const Start& b) { return a.d < b.d; });
    }
    return d;
  };
  const auto done = [&] { return best <= stop_at; };
  const std::size_t n = vars.size();
  const auto box = [&](std::size_t i) { return s.box[static_cast<std::size_t>(vars[i])]; };

  evaluate(x);
  constexpr std::size_t kAllCorners = 10;
  const std::size_t corners = n <= kAllCorners ? (std::size_t{1} << n) : 1024 * static_cast<std::size_t>(scale);
  for (std::size_t c = 0; c < corners && !done(); ++c) {
    for (std::size_t i = 0; i < n; ++i) {
      const bool hi = n <= kAllCorners ? ((c >> i) & 1) : unit(rng) < 0.5;
      x[static_cast<std::size_t>(vars[i])] = hi ? box(i).hi : box(i).lo;
    }
    evaluate(x);
  }
  const std::size_t uniform_samples = std::min<std::size_t>(1024, 256 + 32 * n) * static_cast<std::size_t>(scale);
  for (std::size_t k = 0; k < uniform_samples && !done(); ++k) {
    for (std::size_t i = 0; i < n; ++i) x[static_cast<std::size_t>(vars[i])] = box(i).lo + box(i).width() * unit(rng);
    evaluate(x);
  }
  // Compass search in the box: try ± step per variable, halve the steps when none improves.
  const std::vector<Start> seeds = starts;
  for (const Start& seed : seeds) {
    if (done()) break;
    std::vector<double> y = seed.x;
    double fy = seed.d;
    std::vector<double> step(n);
    for (std::size_t i = 0; i < n; ++i) step[i] = 0.25 * box(i).width();
    for (int evals = 0; evals < 1500 * scale && !done();) {
      bool improved = false;
      for (std::size_t i = 0; i < n && !done(); ++i)
        for (const double sign : {1.0, -1.0}) {
          const std::size_t k = static_cast<std::size_t>(vars[i]);
          const double old = y[k];
          y[k] = std::clamp(old + sign * step[i], box(i).lo, box(i).hi);
          if (y[k] == old) continue;
          const double f = evaluate(y);
          ++evals;
          if (f < fy) {
            fy = f, improved = true;
            break;
          }
          y[k] = old;
        }
      if (improved) continue;
      double largest = 0.0;
      for (std::size_t i = 0; i < n; ++i) step[i] *= 0.5, largest = std::max(largest, step[i] / box(i).width());
      if (largest < 1e-5) break;
    }
  }
  out.distance = dist(p, s, best_x, true);
  return out;
}

// What the monitor said about one state under one operation choice and mode.
struct Verdicts {
  bool stop = false;
  std::vector<int> stop_pairs;  ///< pairs at or below the safety distance
  std::vector<double> stop_distances;  ///< their reported distances
  std::vector<bool> stop_lifted;       ///< whether each is a lifted pair
};

// A stopping pair is loose when the search finds it more than this farther apart in every
// sampled configuration than the monitor reports.
constexpr double kLooseBy = 0.05;

struct StateTruth {
  bool contact = false;                 ///< a configuration at or below the safety distance found
  int contact_pair = -1;
  std::vector<std::pair<int, double>> searched;  ///< pair, least distance found
  int evaluations = 0;
};

double searched_distance(const StateTruth& t, int pair) {
  for (const auto& [p, d] : t.searched)
    if (p == pair) return d;
  return std::numeric_limits<double>::quiet_NaN();
}

// Searches the pairs any variant stopped for, then (when none is in contact) the three
// closest pairs of a full-box screen and the three with the least monitor distance.
StateTruth find_truth(const Model& model, const Kinematics& kin, const Sample& s, const std::vector<Verdicts>& verdicts,
                      const std::vector<double>& least_monitor, PairDistance& dist, int scale, std::mt19937_64& rng) {
  StateTruth t;
  const double safety = model.safety_distance();
  const std::vector<double> rest = rest_config(model, kin, s);
  std::vector<int> order;
  for (const Verdicts& v : verdicts)
    for (int p : v.stop_pairs)
      if (std::find(order.begin(), order.end(), p) == order.end()) order.push_back(p);
  const auto search = [&](int p) {
    if (t.contact) return;
    for (const auto& [q, d] : t.searched)
      if (q == p) return;
    const PairSearch r = search_pair(p, s, kin.pair_variables(model.pairs()[static_cast<std::size_t>(p)], s), rest, dist,
                                     safety, scale, rng);
    t.evaluations += r.evaluations;
    t.searched.push_back({p, r.distance});
    if (r.distance <= safety) t.contact = true, t.contact_pair = p;
  };
  for (int p : order) search(p);
  if (t.contact) return t;

  const std::size_t pairs = model.pairs().size();
  const int kScreen = 32 * scale, kExtra = 3;
  std::vector<double> screen(pairs, std::numeric_limits<double>::infinity());
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> x = rest;
  for (int k = 0; k < kScreen; ++k) {
    for (std::size_t v = 0; v < x.size(); ++v) {
      const Interval b = s.box[v];
      if (b.width() > 0) x[v] = k < kScreen / 4 ? (unit(rng) < 0.5 ? b.lo : b.hi) : b.lo + b.width() * unit(rng);
    }
    for (std::size_t p = 0; p < pairs; ++p) screen[p] = std::min(screen[p], dist(static_cast<int>(p), s, x));
    t.evaluations += static_cast<int>(pairs);
  }
  const std::vector<double>* const rankings[] = {&screen, &least_monitor};
  for (const std::vector<double>* by : rankings) {
    std::vector<int> idx(pairs);
    for (std::size_t p = 0; p < pairs; ++p) idx[p] = static_cast<int>(p);
    const std::size_t m = std::min<std::size_t>(kExtra, pairs);
    std::partial_sort(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(m), idx.end(),
                      [&](int a, int b) { return (*by)[static_cast<std::size_t>(a)] < (*by)[static_cast<std::size_t>(b)]; });
    for (std::size_t k = 0; k < m; ++k) search(idx[k]);
  }
  return t;
}

// ---------------------------------------------------------------------------------------
// Per operation choice.

struct Variant {
  std::string revolute_op, vehicle_op;
  Model model;
};

// The figures of one operation choice in one mode (one-shot or refined cycle).
struct ModeStats {
  bool refined = false;
  int stops = 0, missed = 0, false_stops = 0, pair_misses = 0;
  int stop_pairs = 0, loose = 0, loose_lifted = 0;  ///< stopping pairs searched; loose by kLooseBy, of them lifted
  std::vector<double> clearances = {};  ///< least distance found, per false stop [m]
  /// Per loose pair ("a/b"): how often, the largest and summed excess of the search's
  /// distance over the reported one [m], and whether it is lifted.
  struct Loose {
    int count = 0;
    double worst = 0.0, sum = 0.0;
    bool lifted = false;
  };
  std::map<std::string, Loose> loose_by_pair = {};
  double cycle_us = 0.0;           ///< median over the states
  double stop_cycle_us = 0.0;      ///< median over the states the one-shot cycle stops
  double whole_stop_cycle_us = std::numeric_limits<double>::quiet_NaN();  ///< the same, --whole-sweeps
};

struct Row {
  std::string revolute_op, vehicle_op;
  int states = 0;
  std::vector<ModeStats> modes;  ///< one-shot, then refined (with --refined)
};

struct RobotResult {
  Robot robot;
  int inputs = 0, bodies = 0, pairs = 0, states = 0, attempts = 0, contact_states = 0;
  double safety = 0.0;
  RestCheck rest;
  double truth_ms = 0.0;  ///< search time per state (median)
  std::vector<std::pair<std::string, std::string>> touching;  ///< link pairs left out (touching_pairs)
  std::vector<Row> rows;
};

std::string variant_label(const Row& r) {
  return r.vehicle_op.empty() ? r.revolute_op : r.revolute_op + " + " + r.vehicle_op;
}

RobotResult run_robot(const Robot& robot, int states, unsigned seed, bool with_refined, int search_scale) {
  RobotResult out;
  out.robot = robot;
  std::vector<std::string> warnings;
  const auto load = [&](const std::string& op, const std::string& vop, const std::optional<std::string>& srdf) {
    LoadOptions options;
    options.srdf = srdf;
    options.revolute_op = op;
    options.vehicle_op = vop;
    options.warnings = &warnings;
    return load_model(robot.path, options);
  };
  {
    std::mt19937_64 pilot_rng(seed ^ 0x9e3779b97f4a7c15ull);
    out.touching = touching_pairs(robot, load(kRevoluteOps[0], robot.vehicle_ops.front(), robot.srdf), pilot_rng);
  }
  const std::optional<std::string> srdf = out.touching.empty() ? robot.srdf : write_srdf(robot, out.touching);
  std::vector<Variant> variants;
  for (const char* op : kRevoluteOps)
    for (const std::string& vop : robot.vehicle_ops) variants.push_back({op, vop, load(op, vop, srdf)});
  if (!out.touching.empty()) std::remove(srdf->c_str());
  const Model& model = variants.front().model;
  for (const Variant& v : variants)
    if (v.model.pairs().size() != model.pairs().size() || v.model.inputs().size() != model.inputs().size())
      throw Error("false_stops: " + robot.name + ": the operation choice changed the pairs or inputs");
  out.inputs = static_cast<int>(model.inputs().size());
  out.bodies = static_cast<int>(model.bodies().size());
  out.pairs = static_cast<int>(model.pairs().size());
  out.safety = model.safety_distance();
  const Kinematics kin(model);
  PairDistance dist(model, kin);
  std::mt19937_64 rng(seed);
  const std::vector<bool> modes = with_refined ? std::vector<bool>{false, true} : std::vector<bool>{false};
  // One workspace per variant and mode: each keeps its own warm starts.
  struct Run {
    std::size_t variant, mode;
    Workspace ws;
    std::vector<double> cycle_us, stop_cycle_us, whole_stop_cycle_us;
  };
  std::vector<Run> runs;
  for (std::size_t v = 0; v < variants.size(); ++v)
    for (std::size_t m = 0; m < modes.size(); ++m) runs.push_back({v, m, Workspace(variants[v].model), {}, {}, {}});
  out.rows.resize(variants.size());
  for (std::size_t v = 0; v < variants.size(); ++v) {
    out.rows[v].revolute_op = variants[v].revolute_op;
    out.rows[v].vehicle_op = variants[v].vehicle_op;
    for (const bool refined : modes) out.rows[v].modes.push_back({.refined = refined});
  }
  std::vector<double> truth_ms;

  for (int n = 0; n < states; ++n) {
    const Sample s = draw_state(robot, model, kin, runs.front().ws, dist, rng, out.rest, &out.attempts);
    std::vector<Verdicts> verdicts(runs.size());
    std::vector<double> least_monitor(model.pairs().size(), std::numeric_limits<double>::infinity());
    for (std::size_t k = 0; k < runs.size(); ++k) {
      Run& run = runs[k];
      const Model& m = variants[run.variant].model;
      const State state = monitor_state(m, kin, s, false);
      const CycleOptions options =
          cycle_options(modes[run.mode], verdict_cycle ? m.safety_distance() : std::numeric_limits<double>::infinity());
      const CycleResult r = run_cycle(m, state, run.ws, options);
      if (r.error != StateError::None) throw Error("false_stops: " + robot.name + ": " + describe_error(m, r));
      verdicts[k].stop = r.verdict == Verdict::Stop;
      for (const PairIndex p : indices<PairIndex>(m.pairs().size())) {
        const double d = run.ws.pairs()[p].distance.distance;
        least_monitor[p] = std::min(least_monitor[p], d);
        if (d <= m.safety_distance()) {
          verdicts[k].stop_pairs.push_back(p);
          verdicts[k].stop_distances.push_back(d);
          verdicts[k].stop_lifted.push_back(run.ws.pair_lifted(p));
        }
      }
      constexpr int kRepeat = 5;
      const auto t0 = Clock::now();
      for (int i = 0; i < kRepeat; ++i) run_cycle(m, state, run.ws, options);
      run.cycle_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / kRepeat);
      // The one-shot run of this variant comes first: its verdict is known here.
      if (verdicts[k - run.mode].stop) {
        run.stop_cycle_us.push_back(run.cycle_us.back());
        if (compare_whole_sweeps && modes[run.mode]) {
          CycleOptions whole = options;
          whole.subdivision.reuse_chains = false;
          const auto t1 = Clock::now();
          for (int i = 0; i < kRepeat; ++i) run_cycle(m, state, run.ws, whole);
          run.whole_stop_cycle_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t1).count() / kRepeat);
        }
      }
    }
    const auto t0 = Clock::now();
    // The search draws from a stream of its own, so the states do not depend on its size.
    std::seed_seq search_seed{seed, static_cast<unsigned>(n), 7u};
    std::mt19937_64 search_rng(search_seed);
    const StateTruth truth = find_truth(model, kin, s, verdicts, least_monitor, dist, search_scale, search_rng);
    truth_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    out.contact_states += truth.contact;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      Row& row = out.rows[runs[k].variant];
      ModeStats& stats = row.modes[runs[k].mode];
      const Verdicts& verdict = verdicts[k];
      if (runs[k].mode == 0) ++row.states;
      stats.stops += verdict.stop;
      const char* mode = mode_name(stats.refined);
      if (truth.contact && !verdict.stop) {
        ++stats.missed;
        std::fprintf(stderr, "MISSED STOP: %s %s %s state %d (seed %u): pair %d reaches contact, the verdict is SAFE\n",
                     robot.name.c_str(), variant_label(row).c_str(), mode, n, seed, truth.contact_pair);
      }
      const bool pair_stopped = std::find(verdict.stop_pairs.begin(), verdict.stop_pairs.end(), truth.contact_pair) !=
                                verdict.stop_pairs.end();
      if (truth.contact && !pair_stopped) {
        ++stats.pair_misses;
        std::fprintf(stderr, "MISSED PAIR: %s %s %s state %d (seed %u): pair %d reaches contact, its distance is above "
                     "the safety distance\n", robot.name.c_str(), variant_label(row).c_str(), mode, n, seed,
                     truth.contact_pair);
      }
      for (std::size_t i = 0; i < verdict.stop_pairs.size(); ++i) {
        const double found = searched_distance(truth, verdict.stop_pairs[i]);
        if (std::isnan(found)) continue;  // not searched: the search ended at a contact
        ++stats.stop_pairs;
        const double excess = found - verdict.stop_distances[i];
        if (excess > kLooseBy) {
          ++stats.loose, stats.loose_lifted += verdict.stop_lifted[i];
          const BodyPair& bp = model.pairs()[static_cast<std::size_t>(verdict.stop_pairs[i])];
          ModeStats::Loose& l = stats.loose_by_pair[model.bodies()[static_cast<std::size_t>(bp.a)].name + "/" +
                                                    model.bodies()[static_cast<std::size_t>(bp.b)].name];
          ++l.count, l.sum += excess, l.worst = std::max(l.worst, excess), l.lifted = verdict.stop_lifted[i];
        }
      }
      if (verdict.stop && !truth.contact) {
        ++stats.false_stops;
        double clearance = std::numeric_limits<double>::infinity();
        for (int p : verdict.stop_pairs) clearance = std::min(clearance, searched_distance(truth, p));
        stats.clearances.push_back(clearance);
      }
    }
  }
  out.states = states;
  out.truth_ms = median(truth_ms);
  for (const Run& run : runs) {
    out.rows[run.variant].modes[run.mode].cycle_us = median(run.cycle_us);
    out.rows[run.variant].modes[run.mode].stop_cycle_us = median(run.stop_cycle_us);
    if (!run.whole_stop_cycle_us.empty())
      out.rows[run.variant].modes[run.mode].whole_stop_cycle_us = median(run.whole_stop_cycle_us);
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// Output.

double rate(const ModeStats& m) { return m.stops ? static_cast<double>(m.false_stops) / m.stops : 0.0; }

struct Spread {
  double min = std::numeric_limits<double>::quiet_NaN(), median = min, max = min;
};
Spread spread(const std::vector<double>& v) {
  Spread s;
  if (v.empty()) return s;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  s.median = median(v);
  return s;
}

// One row per robot and operation choice; one group of columns per mode (one-shot, and
// refined with --refined).
void print_table(const std::vector<RobotResult>& results) {
  if (results.empty()) return;
  const std::size_t modes = results.front().rows.front().modes.size();
  std::printf("%-20s %-26s %6s", "robot", "operations", "states");
  for (std::size_t m = 0; m < modes; ++m)
    std::printf(" | %-8s %5s %6s %5s %6s %7s %7s %7s %8s %8s %11s", mode_name(m == 1), "stops", "missed", "false", "false%",
                "clr_min", "clr_med", "clr_max", "cycle_us", "stop_us", "loose/pairs");
  std::printf("\n");
  for (const RobotResult& r : results)
    for (const Row& row : r.rows) {
      std::printf("%-20s %-26s %6d", r.robot.name.c_str(), variant_label(row).c_str(), row.states);
      for (const ModeStats& m : row.modes) {
        const Spread c = spread(m.clearances);
        std::printf(" | %-8s %5d %6d %5d %5.1f%% %7.1f %7.1f %7.1f %8.1f %8.1f %5d/%-5d", "", m.stops, m.missed + m.pair_misses,
                    m.false_stops, 100.0 * rate(m), 1e3 * c.min, 1e3 * c.median, 1e3 * c.max, m.cycle_us, m.stop_cycle_us,
                    m.loose, m.stop_pairs);
      }
      std::printf("\n");
    }
  std::printf("(false%%: false stops / stops; clr: least distance the search found in a falsely stopping state's motion\n"
              " set, over the pairs that stopped it [mm]; cycle_us: median run_cycle wall time over the states;\n"
              " stop_us: the same over the states the one-shot cycle stops; loose/pairs: stopping pairs the search\n"
              " finds more than 5 cm farther apart than reported, of the stopping pairs searched)\n\n");
  if (compare_whole_sweeps) {
    for (const RobotResult& r : results)
      for (const Row& row : r.rows)
        for (const ModeStats& m : row.modes)
          if (m.refined)
            std::printf("refined stop cycle, %s %s: %.1f us re-sweeping the split chain, %.1f us sweeping every box whole "
                        "(%.2fx), interleaved\n",
                        r.robot.name.c_str(), variant_label(row).c_str(), m.stop_cycle_us, m.whole_stop_cycle_us,
                        m.whole_stop_cycle_us / m.stop_cycle_us);
    std::printf("\n");
  }
  // The loose pairs, most frequent first (the issue's §3 tolerance: which pairs remain).
  for (const RobotResult& r : results)
    for (const Row& row : r.rows)
      for (const ModeStats& m : row.modes) {
        if (m.loose_by_pair.empty()) continue;
        std::vector<std::pair<std::string, ModeStats::Loose>> by(m.loose_by_pair.begin(), m.loose_by_pair.end());
        std::sort(by.begin(), by.end(), [](const auto& a, const auto& b) {
          return a.second.count != b.second.count ? a.second.count > b.second.count : a.first < b.first;
        });
        double worst = 0.0;
        for (const auto& [name, l] : by) worst = std::max(worst, l.worst);
        std::printf("loose pairs, %s %s %s (%d of %d stopping pairs, worst by %.0f mm):", r.robot.name.c_str(),
                    variant_label(row).c_str(), mode_name(m.refined), m.loose, m.stop_pairs, 1e3 * worst);
        for (std::size_t i = 0; i < by.size() && i < 8; ++i)
          std::printf("%s %s%s %d (mean %.0f, worst %.0f mm)", i ? ";" : "", by[i].first.c_str(),
                      by[i].second.lifted ? " lifted" : "", by[i].second.count,
                      1e3 * by[i].second.sum / by[i].second.count, 1e3 * by[i].second.worst);
        if (by.size() > 8) std::printf("; %zu more pairs", by.size() - 8);
        std::printf("\n");
      }
  std::printf("\n");
  std::printf("%-20s %6s %6s %8s %6s %8s %7s %8s %10s %10s\n", "robot", "inputs", "pairs", "touching", "safety",
              "attempts", "contact", "truth_ms", "rest_dev", "rest_pairs");
  for (const RobotResult& r : results)
    std::printf("%-20s %6d %6d %8zu %6.3f %8d %7d %8.1f %10.2e %10d\n", r.robot.name.c_str(), r.inputs, r.pairs,
                r.touching.size(), r.safety, r.attempts, r.contact_states, r.truth_ms, r.rest.max_deviation,
                r.rest.pairs_compared);
  std::printf("(touching: link pairs in contact in most random postures, left out as an SRDF would; attempts: postures drawn for the states; contact: states whose motion set reaches the safety distance;\n"
              " truth_ms: median search time per state; rest_dev: largest difference of the own kinematics' pair\n"
              " distances from the monitor's at rest [m], over rest_pairs comparisons)\n");
}

// JSON numbers: NaN and infinity as null.
std::string number(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

void write_json(const char* path, const std::vector<RobotResult>& results, unsigned seed, int states, bool small,
                int search_scale) {
  std::FILE* out = std::fopen(path, "w");
  if (!out) throw Error(std::string("cannot write --json file '") + path + "'");
  std::fprintf(out,
               "{\"seed\": %u, \"states_per_robot\": %d, \"small\": %s, \"search_scale\": %d, \"far_share\": %g,\n"
               " \"robots\": [\n",
               seed, states, small ? "true" : "false", search_scale, kFarShare);
  for (std::size_t i = 0; i < results.size(); ++i) {
    const RobotResult& r = results[i];
    std::string touching;
    for (const auto& [a, b] : r.touching) touching += (touching.empty() ? "[\"" : ", [\"") + a + "\", \"" + b + "\"]";
    std::fprintf(out,
                 "  {\"name\": \"%s\", \"model\": \"%s\", \"inputs\": %d, \"bodies\": %d, \"pairs\": %d, "
                 "\"safety_distance\": %s, \"states\": %d, \"attempts\": %d, \"contact_states\": %d, "
                 "\"truth_ms_median\": %s, \"rest_max_deviation\": %s, \"rest_pairs_compared\": %d, "
                 "\"revolute_speed\": %s, \"prismatic_speed\": %s, \"near_band\": %s, \"linear_speed\": %s, "
                 "\"angular_speed\": %s, \"posture_spread\": %s, \"touching_pairs\": [%s],\n   \"rows\": [\n",
                 r.robot.name.c_str(), r.robot.path.c_str(), r.inputs, r.bodies, r.pairs, number(r.safety).c_str(),
                 r.states, r.attempts, r.contact_states, number(r.truth_ms).c_str(), number(r.rest.max_deviation).c_str(),
                 r.rest.pairs_compared, number(r.robot.revolute_speed).c_str(), number(r.robot.prismatic_speed).c_str(),
                 number(r.robot.near_band).c_str(), number(r.robot.vehicle_moves ? r.robot.linear_speed : 0).c_str(),
                 number(r.robot.vehicle_moves ? r.robot.angular_speed : 0).c_str(), number(r.robot.posture_spread).c_str(),
                 touching.c_str());
    for (std::size_t k = 0; k < r.rows.size(); ++k) {
      const Row& row = r.rows[k];
      std::fprintf(out, "    {\"revolute_op\": \"%s\", \"vehicle_op\": \"%s\", \"states\": %d, \"modes\": [",
                   row.revolute_op.c_str(), row.vehicle_op.c_str(), row.states);
      for (std::size_t m = 0; m < row.modes.size(); ++m) {
        const ModeStats& st = row.modes[m];
        const Spread c = spread(st.clearances);
        std::string list;
        for (double d : st.clearances) list += (list.empty() ? "" : ", ") + number(d);
        std::fprintf(out,
                     "%s{\"mode\": \"%s\", \"stops\": %d, \"missed\": %d, \"pair_misses\": %d, \"false_stops\": %d, "
                     "\"false_rate\": %s, \"clearance_min\": %s, \"clearance_median\": %s, \"clearance_max\": %s, "
                     "\"cycle_us_median\": %s, \"stop_cycle_us_median\": %s, \"stop_pairs_searched\": %d, "
                     "\"loose_pairs\": %d, \"loose_lifted_pairs\": %d, \"clearances\": [%s]}",
                     m ? ", " : "", mode_name(st.refined), st.stops, st.missed, st.pair_misses, st.false_stops,
                     number(rate(st)).c_str(), number(c.min).c_str(), number(c.median).c_str(), number(c.max).c_str(),
                     number(st.cycle_us).c_str(), number(st.stop_cycle_us).c_str(), st.stop_pairs, st.loose,
                     st.loose_lifted, list.c_str());
      }
      std::fprintf(out, "]}%s\n", k + 1 < r.rows.size() ? "," : "");
    }
    std::fprintf(out, "   ]}%s\n", i + 1 < results.size() ? "," : "");
  }
  std::fprintf(out, " ]}\n");
  std::fclose(out);
}

}  // namespace

int main(int argc, char** argv) {
  bool small = false, refined = false;
  int states = -1, search_scale = 1;
  unsigned seed = 1;
  const char* json_path = nullptr;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--small")) {
      small = true;
    } else if (!std::strcmp(argv[i], "--report")) {
      report_mode = true;
    } else if (!std::strcmp(argv[i], "--whole-sweeps")) {
      compare_whole_sweeps = true;
    } else if (!std::strcmp(argv[i], "--verdict")) {
      verdict_cycle = true;
    } else if (!std::strcmp(argv[i], "--refined")) {
      refined = true;
    } else if (!std::strcmp(argv[i], "--states") && i + 1 < argc) {
      states = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) {
      seed = static_cast<unsigned>(std::strtoul(argv[++i], nullptr, 10));
    } else if (!std::strcmp(argv[i], "--json") && i + 1 < argc) {
      json_path = argv[++i];
    } else if (!std::strcmp(argv[i], "--search-scale") && i + 1 < argc) {
      search_scale = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--robot") && i + 1 < argc) {
      only = argv[++i];
    } else if (!std::strcmp(argv[i], "--boxes") && i + 1 < argc) {
      refined_boxes = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--cycle-boxes") && i + 1 < argc) {
      refined_cycle_boxes = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: %s [--small] [--states N] [--seed S] [--json FILE] [--refined] [--report] [--robot NAME] "
                   "[--search-scale K] [--boxes N] [--cycle-boxes M] [--whole-sweeps] [--verdict]\n",
                   argv[0]);
      return 2;
    }
  }
  if (states < 0) states = small ? 8 : 300;

  std::vector<RobotResult> results;
  int missed = 0;
  try {
    std::printf("kinsweep false stops: %d states per robot, seed %u, search scale %d%s\n\n", states, seed, search_scale,
                small ? " (--small)" : "");
    const std::vector<Robot> all = robots();
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (!only.empty() && all[i].name != only) continue;
      const auto t0 = Clock::now();
      results.push_back(run_robot(all[i], states, seed + 1000 * static_cast<unsigned>(i), refined, search_scale));
      std::fprintf(stderr, "%s: %.1f s\n", all[i].name.c_str(),
                   std::chrono::duration<double>(Clock::now() - t0).count());
      for (const Row& row : results.back().rows)
        for (const ModeStats& m : row.modes) missed += m.missed + m.pair_misses;
    }
    print_table(results);
    if (json_path) write_json(json_path, results, seed, states, small, search_scale);
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  constexpr double kRestTolerance = 1e-6;
  for (const RobotResult& r : results)
    if (r.rest.max_deviation > kRestTolerance) {
      std::fprintf(stderr, "error: %s: the own kinematics differ from the monitor at rest by %.3g m\n",
                   r.robot.name.c_str(), r.rest.max_deviation);
      return 2;
    }
  if (missed) {
    std::fprintf(stderr, "error: %d MISSED STOPS (a SAFE verdict or pair distance where the search found contact)\n",
                 missed);
    return 1;
  }
  return 0;
}
