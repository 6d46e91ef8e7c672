// The closed loop in MuJoCo (docs/closed-loop.md): a simulated robot driven at random and
// adversarial joint velocities among tables, shelves and walls; the monitor runs every
// 1 ms on the simulated joint positions and velocities, and at STOP the drive brakes after
// the actuator latency at a constant deceleration. Each episode also runs without the
// monitor, and the monitor's stops are replayed with the brake delayed.
//
//   kinsweep_closed_loop [--robot panda|justin_like] [--small] [--episodes N] [--duration S]
//                        [--seed S] [--model FILE] [--mjcf FILE] [--csv FILE] [--sensitivity a,b,...]
//                        [--noise K] [--noise-kind uniform|bound|quantised] [--scaling-full-cycles]
//                        [--scaling-budget-us B] [--slip S] [--base-only]
//
// --robot: the Panda (default, panda_scene.yaml/.xml) or the Justin-class model with its
// planar base as a velocity-controlled, non-holonomic vehicle (justin_scene.yaml/.xml): in
// MuJoCo two slides and a hinge driven by the commanded (v, ω) within acceleration limits,
// in kinsweep the vehicle input's pose and (v, ω).
//
// --small: 9 episodes of 1 s at the configured deceleration and at half of it, stops
// replayed 20 ms late only (the ctest run). Defaults: 1000 episodes of 2 s, sensitivity
// 1,0.75,0.5,0.4,0.3,0.2,0.1 (the real deceleration as a fraction of the configured one).
// --noise K: the monitor reads every joint's position and velocity with seeded uniform
// noise of up to K times the braking model's declared position and velocity uncertainty
// (default 0; the base's state stays exact).
// --noise-kind: how the error lies within K times the bound: uniform (default, a fresh
// uniform draw every cycle), bound (at ±K times it, a fresh random sign every cycle: the
// worst the proof admits) or quantised (rounded to a grid of 2·K times it, an encoder's
// error: deterministic and correlated from cycle to cycle).
// --scaling-full-cycles: the speed-scaling query runs a full cycle for every λ
// (SpeedScalingOptions::ramp off), for a side-by-side run against the ramp's pair checks.
// --scaling-budget-us: the query's wall-clock budget (default 700 µs: the 1 ms period less a
// cycle near its worst).
// --slip S: the base slides sideways at up to S m/s while it moves (wheel slip; default: the
// vehicle's declared slip_speed, 0.05 m/s in justin_scene.yaml; 0 for an ideal base): per
// episode one side, per 250 ms a speed drawn in [S/2, S], reached at 0.5 m/s² and faded out
// as the base comes to rest. Beyond the declared speed the contacts are reported, not failed.
// --base-only: the arm's joints hold their start posture and only the base drives, so that
// stops come from the base's own motion (where its braking and slip matter most).
// --csv: one line per episode and run. Exit 1 when an episode with the monitor, a real
// deceleration of at least the configured one over the safety factor and noise within the
// declared uncertainty (K <= 1) and slip within the declared (S <= slip_speed) touches anything,
// when the drive accelerated beyond the braking model's latency acceleration (the base:
// beyond the vehicle's latency accelerations), or when the
// run proves nothing (no contact without the monitor, or no stop); 2 on an input error or
// when the judge or the two models fail their checks.
//
// The judge of contact is MuJoCo's own collision on the scene's geoms (make_mjcf.py), run on
// a copy of the model with contacts on and every geom's margin raised (kContactMarginM every
// step, kJudgeMarginM for reported clearances), so that mj_collision reports every candidate
// pair nearer than that with its distance. MuJoCo 2.2.2's box-box and cylinder distances
// are not exact, so on a scene with such pairs (the Justin-class model's) the judge keeps
// MuJoCo's kinematics and candidate pairs and computes the distances itself: closed forms,
// and GJK's certified lower bound for boxes and cylinders. It never calls kinsweep; before
// the episodes it is checked against closed forms, and kinsweep's static distances against it.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>

#include "kinsweep/core/error.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/monitor/speed_scaling.hpp"
#include "kinsweep/monitor/state.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/monitor/workspace.hpp"
#include "judge.hpp"

namespace {

using kinsweep::InputState;
using kinsweep_bench::Clearance;
using kinsweep_bench::fail;
using kinsweep_bench::Judge;
using kinsweep_bench::kJudgeMarginM;

constexpr double kDt = 0.001;              // simulation step = monitor cycle [s]
constexpr double kActuatorLatency = 0.002; // STOP seen at t acts from t + this [s]
constexpr double kContactMarginM = 0.05;   // the same for the every-step contact check (cheaper)
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kScalingBudgetUs = 700.0;  // speed-scaling query per cycle (SpeedScalingOptions::budget_us): the 1 ms period less a cycle near its worst

// The robot of a run: its files, the joints the driver commands and their limits.
struct Robot {
  std::string title;                   ///< in the report
  std::string model_path, mjcf_path;
  std::vector<std::string> joints;     ///< the arm: MuJoCo's dofs in this order, after the base's
  /// The drive's acceleration limits = the configured decelerations [rad/s^2]; each within
  /// the model's latency_acceleration.
  std::vector<double> accel_limit;
  std::vector<double> velocity_limit;  ///< [rad/s]
  // The base, when vehicle names a planar input: MuJoCo's <vehicle>_x, _y, _yaw come first.
  // Its acceleration limits are the vehicle's configured decelerations (read from the model).
  std::string vehicle;
  double base_speed = 0.0;     ///< |v| limit [m/s]
  double base_yaw_rate = 0.0;  ///< |ω| limit [rad/s]
  /// Start postures: uniform within the joint limits (less 0.1 rad) when empty, else within
  /// start_spread of start_home (a robot with many joints is rarely clear at random).
  std::vector<double> start_home, start_spread;
  /// Start postures are at least this clear of everything (judged) [m].
  double start_clearance = 0.1;
  /// World regions [m] of the start poses and of the adversarial drivers' targets.
  std::array<double, 2> start_x{}, start_y{}, target_x{}, target_y{};
};

Robot panda() {
  Robot r;
  r.title = "Panda";
  r.model_path = "bench/closed_loop/panda_scene.yaml";
  r.mjcf_path = "bench/closed_loop/panda_scene.xml";
  r.joints = {"panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4",
              "panda_joint5", "panda_joint6", "panda_joint7"};
  // Franka's published joint acceleration limits; within latency_acceleration (20).
  r.accel_limit = {15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0};
  r.velocity_limit = {2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61};
  return r;
}

Robot justin_like() {
  Robot r;
  r.title = "Justin-class model";
  r.model_path = "bench/closed_loop/justin_scene.yaml";
  r.mjcf_path = "bench/closed_loop/justin_scene.xml";
  r.joints = {"torso_j1",     "torso_j2",     "torso_j3",     "torso_j4",     "neck_j1",
              "neck_j2",      "left_arm_j1",  "left_arm_j2",  "left_arm_j3",  "left_arm_j4",
              "left_arm_j5",  "left_arm_j6",  "left_arm_j7",  "right_arm_j1", "right_arm_j2",
              "right_arm_j3", "right_arm_j4", "right_arm_j5", "right_arm_j6", "right_arm_j7"};
  // The configured decelerations (torso_j1 4, the rest 8); within latency_acceleration (8).
  r.accel_limit.assign(r.joints.size(), 8.0);
  r.accel_limit[0] = 4.0;
  // The URDF's velocity limits: torso and neck 1.5, arms 1.9.
  r.velocity_limit.assign(r.joints.size(), 1.9);
  for (int i = 0; i < 6; ++i) r.velocity_limit[static_cast<std::size_t>(i)] = 1.5;
  // Around justin_like.yaml's home (arms forward, clear of the base).
  r.start_home.assign(r.joints.size(), 0.0);
  r.start_home[6] = r.start_home[13] = 0.5;  // left_arm_j1, right_arm_j1
  r.start_home[8] = r.start_home[15] = 1.0;  // left_arm_j3, right_arm_j3
  r.start_spread.assign(r.joints.size(), 0.8);
  for (int i = 0; i < 6; ++i) r.start_spread[static_cast<std::size_t>(i)] = 0.3;  // torso, neck
  // Less than the Panda's 0.1 m: the arms hang close beside the torso.
  r.start_clearance = 0.05;
  r.vehicle = "vehicle";
  r.base_speed = 1.0;
  r.base_yaw_rate = 1.0;
  // Starts in the middle of the room; targets reach the table (x > 0.65), the shelf and
  // boards (y > 1.1), the side table and wall (y < -1.1) and the back wall (x < -1.55).
  r.start_x = {-0.7, 0.1};
  r.start_y = {-0.5, 0.5};
  r.target_x = {-1.5, 1.0};
  r.target_y = {-1.7, 1.5};
  return r;
}

// ---------------------------------------------------------------------------------------
// Episodes: a start posture and what the driver commands from it.

enum class Kind { Random, TowardEnvironment, TowardSelf };
const char* kind_name(Kind k) {
  return k == Kind::Random ? "random" : k == Kind::TowardEnvironment ? "environment" : "self";
}

/// A pose of the base in the world: (x, y) [m], yaw [rad].
struct Pose2 {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

struct Episode {
  int index = 0;
  Kind kind = Kind::Random;
  std::vector<double> q_start;
  std::vector<double> q_target;  ///< adversarial: a posture in contact
  Pose2 base_start;
  Pose2 base_target;             ///< adversarial: with q_target, in contact
  double speed = 1.0;            ///< fraction of the velocity limits commanded
  std::vector<std::vector<double>> random_velocity;  ///< random: one per segment
  std::vector<std::array<double, 2>> random_base;    ///< random: the base's (v, ω) per segment
  double segment_s = 0.3;
};

struct Limits {
  std::vector<double> lo, hi;
};

// ---------------------------------------------------------------------------------------
// One run of one episode.

struct RunOptions {
  bool monitor = true;
  double brake_at_s = kInf;  ///< without the monitor: STOP forced at this time
  double decel_scale = 1.0;  ///< the real deceleration over the configured one
  double duration_s = 2.0;
  /// With the monitor: each SAFE cycle also asks speed_scale() for the largest certified
  /// fraction λ of the driver's next command, and the drive follows λ·command.
  bool speed_scaling = false;
};

struct RunResult {
  bool contact = false;
  double t_contact = kInf;
  double min_clearance = kContactMarginM;  ///< over the whole run, at most kContactMarginM [m]
  bool stopped = false;
  double t_stop = kInf;
  bool standstill = false;
  double clearance_standstill = kJudgeMarginM;
  int saturated_drive_steps = 0;  ///< steps before the brake acts where a motor's torque limit clipped the command
  int saturated_brake_steps = 0;  ///< the same while braking
  double max_drive_accel = 0.0;   ///< largest |joint acceleration| before the brake acts [rad/s^2]
  double max_base_accel = 0.0;    ///< largest |dv/dt| of the base before the brake acts [m/s^2]
  double max_base_yaw_accel = 0.0;  ///< the same for dω/dt [rad/s^2]
  int stop_pair = -1;             ///< the monitor's closest pair at its STOP (Model::pairs())
  double brake_time_ratio = 0.0;  ///< brake to standstill over the time at the commanded deceleration
  bool limit_hit = false;         ///< some joint reached its end stop
  // Speed scaling (RunOptions::speed_scaling), over the cycles before any stop:
  long scaled_cycles = 0;       ///< cycles that asked for λ
  double scale_sum = 0.0;       ///< their λ, summed
  long slowed_cycles = 0;       ///< of them, λ < 1
  int max_query_cycles = 0;     ///< most cycles one query evaluated
  long query_full_cycles = 0, query_pair_checks = 0;  ///< over the queries
  bool stopped_by_scaling = false;  ///< the query found no certified λ (not even 0): brake
  bool scaling_out_of_budget = false;  ///< that query ended by its budget, not at λ = 0
  /// Distance travelled before the brake acts: joint space [rad], with the base's path [m]
  /// and heading change [rad] as three more coordinates.
  double path_rad = 0.0;
};

class Loop {
 public:
  Loop(const Robot& robot, const kinsweep::Model& model, mjModel* sim, const Limits& limits)
      : robot_(robot), n_(static_cast<int>(robot.joints.size())), nb_(robot.vehicle.empty() ? 0 : 3), model_(model),
        sim_(sim), d_(mj_makeData(sim)), judge_(sim, kJudgeMarginM), contact_judge_(sim, kContactMarginM), ws_(model),
        sws_(model), state_(kinsweep::State::null(model)), query_(kinsweep::State::null(model)), limits_(limits),
        M_(static_cast<std::size_t>(sim->nv * sim->nv)) {
    input_.resize(static_cast<std::size_t>(n_));
    qadr_.resize(static_cast<std::size_t>(n_));
    vadr_.resize(static_cast<std::size_t>(n_));
    decel_.resize(static_cast<std::size_t>(n_));
    for (int i = 0; i < n_; ++i) {
      const std::string& name = robot.joints[static_cast<std::size_t>(i)];
      input_[i] = model.find_input(name);
      const int j = mj_name2id(sim, mjOBJ_JOINT, name.c_str());
      if (input_[i] < 0 || j < 0) fail("no joint " + name);
      qadr_[i] = sim->jnt_qposadr[j];
      vadr_[i] = sim->jnt_dofadr[j];
      if (vadr_[i] != nb_ + i) fail("the arm joints must be the scene's degrees of freedom after the base's, in order");
      state_.inputs[input_[i]].mode = InputState::Mode::PositionVelocity;
      const auto& b = model.inputs()[input_[i]].braking;
      decel_[i] = b.deceleration;
      safety_factor_ = b.safety_factor;
      position_sigma_.push_back(b.position_uncertainty);
      velocity_sigma_.push_back(b.velocity_uncertainty);
    }
    if (nb_ > 0) {
      vehicle_ = model.find_input(robot.vehicle);
      if (vehicle_ < 0 || model.inputs()[vehicle_].kind != kinsweep::InputKind::Planar)
        fail("no planar input " + robot.vehicle);
      const char* axis[3] = {"_x", "_y", "_yaw"};
      for (int k = 0; k < 3; ++k) {
        const int j = mj_name2id(sim, mjOBJ_JOINT, (robot.vehicle + axis[k]).c_str());
        if (j < 0 || sim->jnt_dofadr[j] != k) fail("the base's slides and hinge must be the scene's first dofs");
        base_qadr_[k] = sim->jnt_qposadr[j];
      }
      const auto& vb = model.inputs()[vehicle_].vehicle_braking;
      base_decel_ = {vb.linear_deceleration, vb.angular_deceleration};
      state_.inputs[vehicle_].mode = InputState::Mode::Pose;
      state_.inputs[vehicle_].from_velocity = true;
      query_.inputs[vehicle_] = state_.inputs[vehicle_];
    }
    if (sim->nv != nb_ + n_ || sim->nu != nb_ + n_)
      fail("the MuJoCo scene must have the base's and the arm's joints and motors only");
    motor_of_dof_.resize(static_cast<std::size_t>(sim->nv));
    for (int u = 0; u < sim->nu; ++u) {
      const int j = sim->actuator_trnid[2 * u];
      motor_of_dof_[sim->jnt_dofadr[j]] = u;
    }
    cycle_.refine_below = model.safety_distance();  // the verdict cycle (docs/realtime.md)
    for (int i = 0; i < n_; ++i) query_.inputs[input_[i]].mode = InputState::Mode::PositionVelocity;
    scaling_.cycle = cycle_;
    // The query shares the 1 ms period with the cycle: a wall-clock budget bounds it (the
    // λ it returns stays certified; with none certified in time it answers Stop).
    scaling_.budget_us = kScalingBudgetUs;
    qacc_.resize(static_cast<std::size_t>(sim->nv));
    b_.resize(static_cast<std::size_t>(sim->nv));
    m_.resize(static_cast<std::size_t>(sim->nv));
    v_before_.resize(static_cast<std::size_t>(sim->nv));
    a_brake_.resize(static_cast<std::size_t>(n_));
    measured_q_.resize(static_cast<std::size_t>(n_));
  }
  ~Loop() { mj_deleteData(d_); }
  Loop(const Loop&) = delete;
  Loop& operator=(const Loop&) = delete;

  Judge& judge() { return judge_; }
  /// The speed-scaling query on its ramp (the default) or with a full cycle for every λ.
  void set_scaling_ramp(bool ramp) { scaling_.ramp = ramp; }
  /// The speed-scaling query's wall-clock budget [us] (kScalingBudgetUs by default).
  void set_scaling_budget(double us) { scaling_.budget_us = us; }
  /// The base's sideways slide while it moves: up to `speed` [m/s], drawn from `seed`.
  void set_slip(double speed, std::uint64_t seed) {
    slip_ = speed;
    slip_seed_ = seed;
  }
  /// Only the base drives; the arm's joints are commanded to rest.
  void set_base_only(bool on) { base_only_ = on; }
  double scaling_budget() const { return scaling_.budget_us; }
  /// Wall-clock times of the monitor's cycles so far [us] (up to the reserved count).
  std::vector<double>& cycle_us() { return cycle_us_; }
  /// The same for a cycle and its speed-scaling query together (RunOptions::speed_scaling).
  std::vector<double>& query_us() { return query_us_; }

  /// The monitor's verdict at rest in q, the base at `base` (start postures must be SAFE).
  bool safe_at_rest(const std::vector<double>& q, const Pose2& base) {
    for (int i = 0; i < n_; ++i) {
      state_.inputs[input_[i]].position = q[i];
      state_.inputs[input_[i]].velocity = 0.0;
    }
    if (nb_ > 0) set_vehicle(state_.inputs[vehicle_], base, 0.0, 0.0);
    return kinsweep::run_cycle(model_, state_, ws_, cycle_).verdict == kinsweep::Verdict::Safe;
  }

  /// kinsweep's exact static distance at q (every pair refined), to check that the two
  /// models agree where the robot stands still.
  double static_distance(const std::vector<double>& q, const Pose2& base) {
    for (int i = 0; i < n_; ++i) {
      state_.inputs[input_[i]].mode = InputState::Mode::Interval;
      state_.inputs[input_[i]].interval = {q[i], q[i]};
    }
    if (nb_ > 0) {
      // No braking motion at all (not the velocity uncertainty's): s = alpha = [0, 0].
      InputState& v = state_.inputs[vehicle_];
      set_vehicle(v, base, 0.0, 0.0);
      v.from_velocity = false;
      v.s = {0.0, 0.0};
      v.alpha = {0.0, 0.0};
    }
    const auto cr = kinsweep::run_cycle(model_, state_, ws_);
    const double d = cr.min_distance;
    for (int i = 0; i < n_; ++i) state_.inputs[input_[i]].mode = InputState::Mode::PositionVelocity;
    if (nb_ > 0) state_.inputs[vehicle_].from_velocity = true;
    return d;
  }

  // Measurement noise: up to `k` times each joint's declared uncertainty, drawn per episode
  // from `seed` (the same draws in every row of an episode).
  enum class NoiseKind { Uniform, Bound, Quantised };
  void set_noise(double k, NoiseKind kind, std::uint64_t seed) {
    bool declared = false;
    for (int i = 0; i < n_; ++i) declared = declared || position_sigma_[i] > 0.0 || velocity_sigma_[i] > 0.0;
    if (k > 0.0 && !declared) fail("--noise: the model declares no position or velocity uncertainty to scale");
    noise_ = k;
    noise_kind_ = kind;
    noise_seed_ = seed;
  }

  RunResult run(const Episode& e, const RunOptions& o) {
    mj_resetData(sim_, d_);
    std::mt19937_64 noise_rng(noise_seed_ * 1000003ULL + 7919ULL * static_cast<std::uint64_t>(e.index) + 1ULL);
    std::uniform_real_distribution<double> unit_noise(-1.0, 1.0);
    // The base's sideways slide: one side per episode, a speed in [S/2, S] per 250 ms; the
    // same draws in every run of an episode.
    std::mt19937_64 slip_rng(slip_seed_ * 1000033ULL + 104729ULL * static_cast<std::uint64_t>(e.index) + 3ULL);
    const double slip_side = slip_rng() % 2 ? 1.0 : -1.0;
    double slide = 0.0, slide_target = 0.0;
    sws_.reset();
    double scale = 1.0;  // λ of the drive's command (1 without speed scaling)
    for (int i = 0; i < n_; ++i) d_->qpos[qadr_[i]] = e.q_start[i];
    if (nb_ > 0) {
      d_->qpos[base_qadr_[0]] = e.base_start.x;
      d_->qpos[base_qadr_[1]] = e.base_start.y;
      d_->qpos[base_qadr_[2]] = e.base_start.yaw;
    }
    RunResult r;
    double brake_from = o.brake_at_s;  // the brake acts from here
    bool braking_requested = std::isfinite(o.brake_at_s);
    if (braking_requested) {
      r.stopped = true;
      r.t_stop = o.brake_at_s;
    }
    double brake_started_s = kInf, ideal_brake_s = 0.0;
    std::vector<double>& a_brake = a_brake_;
    for (int i = 0; i < n_; ++i) a_brake[i] = o.decel_scale * decel_[i];
    // The base brakes circularly (docs/braking.md): v and ω fall in proportion, so the
    // instantaneous centre of rotation stays; these are their rates, set when it starts.
    double base_brake_lin = 0.0, base_brake_ang = 0.0;
    const int steps = static_cast<int>(std::lround(o.duration_s / kDt));
    const int brake_steps = 3000;  // a stop near the end still runs to standstill
    for (int k = 0;; ++k) {
      const double t = k * kDt;
      // The measured state of this cycle.
      const Clearance c = contact_judge_(d_->qpos);
      for (int i = 0; i < n_; ++i)
        r.limit_hit = r.limit_hit || d_->qpos[qadr_[i]] <= limits_.lo[i] || d_->qpos[qadr_[i]] >= limits_.hi[i];
      r.min_clearance = std::min(r.min_clearance, c.min());
      if (c.min() < 0.0 && !r.contact) {
        r.contact = true;
        r.t_contact = t;
      }
      const bool brake_active = braking_requested && t >= brake_from - 1e-12;
      if (brake_active) {
        // Standing still: every joint at rest, or held in its end stop (a brake weaker than
        // the model's may reach one; MuJoCo's soft limit then holds it with a small creep).
        bool still = true;
        for (int i = 0; i < n_; ++i) {
          const double v = std::abs(d_->qvel[vadr_[i]]), q = d_->qpos[qadr_[i]];
          const bool in_stop = q <= limits_.lo[i] || q >= limits_.hi[i];
          still = still && (v < 1e-9 || (in_stop && v < 1e-3));
        }
        if (nb_ > 0) still = still && std::abs(base_v()) < 1e-9 && std::abs(base_w()) < 1e-9;
        if (still) {
          r.standstill = true;
          if (ideal_brake_s >= kDt) r.brake_time_ratio = (t - brake_started_s) / ideal_brake_s;
          r.clearance_standstill = judge_(d_->qpos).min();
          break;
        }
      }
      if (o.monitor && !braking_requested) {
        for (int i = 0; i < n_; ++i) {
          // Drawn also without noise, so that every run of an episode takes the same draws.
          const double up = unit_noise(noise_rng), uv = unit_noise(noise_rng);
          measured_q_[i] = measure(d_->qpos[qadr_[i]], noise_ * position_sigma_[i], up);
          state_.inputs[input_[i]].position = measured_q_[i];
          state_.inputs[input_[i]].velocity = measure(d_->qvel[vadr_[i]], noise_ * velocity_sigma_[i], uv);
        }
        if (nb_ > 0) set_vehicle(state_.inputs[vehicle_], base_pose(), base_v(), base_w());
        const auto t0 = std::chrono::steady_clock::now();
        const kinsweep::CycleResult cr = kinsweep::run_cycle(model_, state_, ws_, cycle_);
        const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
        if (cycle_us_.size() < cycle_us_.capacity()) cycle_us_.push_back(us);
        if (cr.verdict == kinsweep::Verdict::Stop) {
          braking_requested = true;
          r.stopped = true;
          r.t_stop = t;
          r.stop_pair = cr.closest_pair;
          brake_from = t + kActuatorLatency;
        } else if (o.speed_scaling) {
          // The next command, slowed to what braking is certified from (docs/speed-scaling.md):
          // the cycle above on the measured state stays the safety function.
          for (int i = 0; i < n_; ++i) {
            query_.inputs[input_[i]].position = measured_q_[i];
            query_.inputs[input_[i]].velocity = command(e, i, t);
          }
          if (nb_ > 0) {
            const std::array<double, 2> vw = base_command(e, t);
            set_vehicle(query_.inputs[vehicle_], base_pose(), vw[0], vw[1]);
          }
          const auto q0 = std::chrono::steady_clock::now();
          const kinsweep::SpeedScalingResult sr = kinsweep::speed_scale(model_, query_, ws_, sws_, scaling_);
          const double qus = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - q0).count();
          if (query_us_.size() < query_us_.capacity()) query_us_.push_back(us + qus);
          ++r.scaled_cycles;
          r.max_query_cycles = std::max(r.max_query_cycles, sr.cycles);
          r.query_full_cycles += sr.full_cycles;
          r.query_pair_checks += sr.pair_checks;
          if (sr.verdict == kinsweep::Verdict::Stop) {
            braking_requested = r.stopped = r.stopped_by_scaling = true;
            r.scaling_out_of_budget = sr.out_of_budget;
            r.t_stop = t;
            brake_from = t + kActuatorLatency;
          } else {
            scale = sr.scale;
            r.scale_sum += scale;
            r.slowed_cycles += scale < 1.0;
          }
        }
      }
      if ((k >= steps && !braking_requested) || k >= steps + brake_steps) break;
      // The drive: an acceleration command, realised by computed torque within the motors'
      // limits. Until the brake acts, the driver's command stands (also during the latency).
      std::vector<double>& qacc = qacc_;
      std::fill(qacc.begin(), qacc.end(), 0.0);
      const bool brake_now = braking_requested && t >= brake_from - 1e-12;
      if (brake_now && !std::isfinite(brake_started_s)) {
        brake_started_s = t;
        for (int i = 0; i < n_; ++i) ideal_brake_s = std::max(ideal_brake_s, std::abs(d_->qvel[vadr_[i]]) / a_brake[i]);
        if (nb_ > 0) {
          // Both velocities reach 0 together, neither beyond its deceleration.
          const double v = std::abs(base_v()), w = std::abs(base_w());
          const double t_b = std::max(v / (o.decel_scale * base_decel_[0]), w / (o.decel_scale * base_decel_[1]));
          ideal_brake_s = std::max(ideal_brake_s, t_b);
          if (t_b > 0.0) {
            base_brake_lin = v / t_b;
            base_brake_ang = w / t_b;
          }
        }
      }
      for (int i = 0; i < n_; ++i) {
        const double v = d_->qvel[vadr_[i]];
        if (brake_now) {
          qacc[vadr_[i]] = -std::copysign(std::min(a_brake[i], std::abs(v) / kDt), v);
        } else {
          const double v_cmd = scale * command(e, i, t);
          qacc[vadr_[i]] = std::clamp((v_cmd - v) / kDt, -robot_.accel_limit[i], robot_.accel_limit[i]);
        }
      }
      if (nb_ > 0) {
        // The base's next (v, ω), then the slides' and hinge's accelerations that realise it
        // with the slip's sideways slide (MuJoCo's Euler moves the pose with the new velocities).
        const double v = base_v(), w = base_w();
        double v_next, w_next;
        if (brake_now) {
          v_next = v - std::copysign(std::min(std::abs(v), base_brake_lin * kDt), v);
          w_next = w - std::copysign(std::min(std::abs(w), base_brake_ang * kDt), w);
        } else {
          const std::array<double, 2> vw = base_command(e, t);
          v_next = v + std::clamp(scale * vw[0] - v, -base_decel_[0] * kDt, base_decel_[0] * kDt);
          w_next = w + std::clamp(scale * vw[1] - w, -base_decel_[1] * kDt, base_decel_[1] * kDt);
        }
        const double yaw_next = d_->qpos[base_qadr_[2]] + kDt * w_next;
        // Slip: a slide across the heading while the base moves, smooth so that it does not
        // jolt the arms: toward each draw at 0.5 m/s², and faded out below 0.1 m/s and
        // 0.1 rad/s, so a standing base holds (the model's assumption).
        if (k % 250 == 0) slide_target = slip_side * slip_ * std::uniform_real_distribution<double>(0.5, 1.0)(slip_rng);
        slide += std::clamp(slide_target - slide, -0.5 * kDt, 0.5 * kDt);
        const double lateral = slide * std::min(1.0, std::max(std::abs(v_next) / 0.1, std::abs(w_next) / 0.1));
        qacc[0] = (v_next * std::cos(yaw_next) - lateral * std::sin(yaw_next) - d_->qvel[0]) / kDt;
        qacc[1] = (v_next * std::sin(yaw_next) + lateral * std::cos(yaw_next) - d_->qvel[1]) / kDt;
        qacc[2] = (w_next - d_->qvel[2]) / kDt;
      }
      if (!brake_now) {
        double dq2 = 0.0;
        for (int i = 0; i < n_; ++i) dq2 += d_->qvel[vadr_[i]] * d_->qvel[vadr_[i]];
        if (nb_ > 0) dq2 += base_v() * base_v() + base_w() * base_w();
        r.path_rad += std::sqrt(dq2) * kDt;
      }
      step(brake_now, r);
    }
    return r;
  }

 private:
  // The base's measured pose, velocity along its heading and yaw rate.
  Pose2 base_pose() const {
    Pose2 p;
    p.x = d_->qpos[base_qadr_[0]];
    p.y = d_->qpos[base_qadr_[1]];
    p.yaw = d_->qpos[base_qadr_[2]];
    return p;
  }
  double base_v() const {
    const double yaw = d_->qpos[base_qadr_[2]];
    return d_->qvel[0] * std::cos(yaw) + d_->qvel[1] * std::sin(yaw);
  }
  double base_w() const { return d_->qvel[2]; }
  static void set_vehicle(InputState& s, const Pose2& p, double v, double w) {
    s.xyz = kinsweep::Vec3(p.x, p.y, 0.0);
    s.rpy = kinsweep::Vec3(0.0, 0.0, p.yaw);
    s.linear_velocity = v;
    s.angular_velocity = w;
  }

  // The driver's velocity command for joint i at time t, from the measured posture.
  double command(const Episode& e, int i, double t) const {
    const double q = d_->qpos[qadr_[i]];
    double v_cmd;
    if (base_only_) {
      v_cmd = 0.0;
    } else if (e.kind == Kind::Random) {
      const std::size_t seg = std::min(e.random_velocity.size() - 1, static_cast<std::size_t>(t / e.segment_s));
      v_cmd = e.random_velocity[seg][i];
    } else {
      // Straight at the colliding posture, at full commanded speed until near it.
      const double err = e.q_target[i] - q;
      v_cmd = std::clamp(8.0 * err, -1.0, 1.0) * e.speed * robot_.velocity_limit[i];
    }
    // Never into a joint limit: the speed from which the weakest brake the model allows
    // (deceleration / safety factor) still stops before it; the margin covers the latency.
    const double margin = 0.02, a = decel_[i] / safety_factor_;
    const double up = std::sqrt(2.0 * a * std::max(0.0, limits_.hi[i] - margin - q));
    const double down = std::sqrt(2.0 * a * std::max(0.0, q - limits_.lo[i] - margin));
    return std::clamp(v_cmd, -down, up);
  }

  // The driver's (v, ω) for the base: random, or at the target's position, turning toward
  // it and driving forward or in reverse, whichever faces it.
  std::array<double, 2> base_command(const Episode& e, double t) const {
    if (e.kind == Kind::Random) {
      const std::size_t seg = std::min(e.random_base.size() - 1, static_cast<std::size_t>(t / e.segment_s));
      return e.random_base[seg];
    }
    const Pose2 p = base_pose();
    const double dx = e.base_target.x - p.x, dy = e.base_target.y - p.y;
    const double dist = std::hypot(dx, dy);
    double heading_err = std::remainder(std::atan2(dy, dx) - p.yaw, 2.0 * M_PI);
    double dir = 1.0;
    if (std::abs(heading_err) > M_PI / 2) {  // reverse toward it
      heading_err = std::remainder(heading_err - M_PI, 2.0 * M_PI);
      dir = -1.0;
    }
    if (dist < 0.01) return {0.0, 0.0};
    const double v = dir * std::clamp(4.0 * dist, 0.0, 1.0) * std::max(0.0, std::cos(heading_err)) * e.speed * robot_.base_speed;
    const double w = std::clamp(3.0 * heading_err, -1.0, 1.0) * e.speed * robot_.base_yaw_rate;
    return {v, w};
  }

  // Computed torque tau = b + alpha * M * qacc_des, b = bias - passive. Where a motor's
  // limit would clip it, the arm's acceleration is scaled down (largest alpha in [0, 1]
  // that fits every motor), so that no joint is pushed beyond its command through the
  // coupling in M: the drive's accelerations stay within the model's latency acceleration.
  // The base's motors have no limit: it follows its (v, ω) exactly, and its accelerations
  // enter the arm's torques as part of b.
  void step(bool braking, RunResult& r) {
    const std::vector<double>& qacc_des = qacc_;
    const int nv = sim_->nv;
    mj_step1(sim_, d_);
    mj_fullM(sim_, M_.data(), d_->qM);
    std::vector<double>& b = b_;
    std::vector<double>& m = m_;
    double alpha = 1.0;
    for (int row = 0; row < nv; ++row) {
      b[row] = d_->qfrc_bias[row] - d_->qfrc_passive[row];
      m[row] = 0.0;
      for (int col = 0; col < nb_; ++col) b[row] += M_[row * nv + col] * qacc_des[col];
      for (int col = nb_; col < nv; ++col) m[row] += M_[row * nv + col] * qacc_des[col];
      const int u = motor_of_dof_[row];
      if (!sim_->actuator_ctrllimited[u]) continue;
      const double lo = sim_->actuator_ctrlrange[2 * u], hi = sim_->actuator_ctrlrange[2 * u + 1];
      if (b[row] + m[row] > hi) alpha = std::min(alpha, std::max(0.0, (hi - b[row]) / m[row]));
      if (b[row] + m[row] < lo) alpha = std::min(alpha, std::max(0.0, (lo - b[row]) / m[row]));
    }
    for (int row = 0; row < nv; ++row) {
      const int u = motor_of_dof_[row];
      const double tau = b[row] + alpha * m[row];
      d_->ctrl[u] = sim_->actuator_ctrllimited[u]
                        ? std::clamp(tau, sim_->actuator_ctrlrange[2 * u], sim_->actuator_ctrlrange[2 * u + 1])
                        : tau;
    }
    if (alpha < 1.0) ++(braking ? r.saturated_brake_steps : r.saturated_drive_steps);
    for (int i = 0; i < n_; ++i) v_before_[i] = d_->qvel[vadr_[i]];
    const double base_v_before = nb_ > 0 ? base_v() : 0.0, base_w_before = nb_ > 0 ? base_w() : 0.0;
    mj_step2(sim_, d_);
    if (!braking) {
      for (int i = 0; i < n_; ++i)
        r.max_drive_accel = std::max(r.max_drive_accel, std::abs(d_->qvel[vadr_[i]] - v_before_[i]) / kDt);
      if (nb_ > 0) {
        r.max_base_accel = std::max(r.max_base_accel, std::abs(base_v() - base_v_before) / kDt);
        r.max_base_yaw_accel = std::max(r.max_base_yaw_accel, std::abs(base_w() - base_w_before) / kDt);
      }
    }
  }

  const Robot& robot_;
  int n_;   // arm joints
  int nb_;  // base dofs (0 or 3)
  const kinsweep::Model& model_;
  mjModel* sim_;
  mjData* d_;
  Judge judge_;          // up to kJudgeMarginM: start postures, standstill
  Judge contact_judge_;  // every step: contact, and the run's smallest clearance
  kinsweep::Workspace ws_;
  kinsweep::SpeedScalingWorkspace sws_;
  kinsweep::State state_;
  kinsweep::State query_;  // the measured positions with the driver's next command
  kinsweep::CycleOptions cycle_;
  kinsweep::SpeedScalingOptions scaling_;
  Limits limits_;
  std::vector<double> M_;
  std::vector<int> input_, qadr_, vadr_, motor_of_dof_;
  std::vector<double> decel_;
  int vehicle_ = -1;
  std::array<int, 3> base_qadr_{};
  std::array<double, 2> base_decel_{};  // the vehicle's configured [m/s^2], [rad/s^2]
  double safety_factor_ = 1.0;
  double noise_ = 0.0;  // --noise
  NoiseKind noise_kind_ = NoiseKind::Uniform;
  double slip_ = 0.0;  // --slip [m/s]
  std::uint64_t slip_seed_ = 1;
  bool base_only_ = false;  // --base-only
  // The value read for a true `x`, at most `bound` off (`unit`: a uniform draw in [-1, 1]).
  double measure(double x, double bound, double unit) const {
    if (!(bound > 0.0)) return x;
    switch (noise_kind_) {
      case NoiseKind::Uniform: return x + bound * unit;
      case NoiseKind::Bound: return x + (unit < 0.0 ? -bound : bound);
      case NoiseKind::Quantised: return 2.0 * bound * std::round(x / (2.0 * bound));
    }
    return x;
  }
  std::uint64_t noise_seed_ = 1;
  std::vector<double> position_sigma_, velocity_sigma_;  // the declared uncertainties
  std::vector<double> measured_q_;  // this cycle's measured positions
  std::vector<double> qacc_, b_, m_, v_before_, a_brake_;  // per step, allocated once
  std::vector<double> cycle_us_, query_us_;
};

// ---------------------------------------------------------------------------------------
// Seeded episodes.

std::vector<double> sample_posture(std::mt19937_64& rng, const Limits& l, double shrink) {
  std::vector<double> q(l.lo.size());
  for (std::size_t i = 0; i < q.size(); ++i)
    q[i] = std::uniform_real_distribution<double>(l.lo[i] + shrink, l.hi[i] - shrink)(rng);
  return q;
}

Pose2 sample_pose(std::mt19937_64& rng, const std::array<double, 2>& x, const std::array<double, 2>& y) {
  Pose2 p;
  p.x = std::uniform_real_distribution<double>(x[0], x[1])(rng);
  p.y = std::uniform_real_distribution<double>(y[0], y[1])(rng);
  p.yaw = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng);
  return p;
}

std::vector<double> qpos_of(const Robot& robot, const mjModel* sim, const std::vector<double>& q, const Pose2& base) {
  std::vector<double> qpos(static_cast<std::size_t>(sim->nq), 0.0);
  for (std::size_t i = 0; i < q.size(); ++i)
    qpos[sim->jnt_qposadr[mj_name2id(sim, mjOBJ_JOINT, robot.joints[i].c_str())]] = q[i];
  if (!robot.vehicle.empty()) {
    qpos[sim->jnt_qposadr[mj_name2id(sim, mjOBJ_JOINT, (robot.vehicle + "_x").c_str())]] = base.x;
    qpos[sim->jnt_qposadr[mj_name2id(sim, mjOBJ_JOINT, (robot.vehicle + "_y").c_str())]] = base.y;
    qpos[sim->jnt_qposadr[mj_name2id(sim, mjOBJ_JOINT, (robot.vehicle + "_yaw").c_str())]] = base.yaw;
  }
  return qpos;
}

Episode make_episode(const Robot& robot, int index, std::uint64_t seed, const mjModel* sim, Loop& loop, const Limits& l,
                     double duration) {
  std::mt19937_64 rng(seed * 1000003ULL + static_cast<std::uint64_t>(index));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const bool base = !robot.vehicle.empty();
  const std::size_t n = robot.joints.size();
  Episode e;
  e.index = index;
  e.kind = static_cast<Kind>(index % 3);
  // A start clear of everything (0.1 m for the Panda) that the monitor finds SAFE at rest.
  for (int tries = 0;; ++tries) {
    if (tries > 100000) fail("no clear start posture");
    if (robot.start_home.empty()) {
      e.q_start = sample_posture(rng, l, 0.1);
    } else {
      e.q_start.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        e.q_start[i] = std::clamp(robot.start_home[i] + robot.start_spread[i] * (2.0 * unit(rng) - 1.0), l.lo[i] + 0.1,
                                  l.hi[i] - 0.1);
    }
    if (base) e.base_start = sample_pose(rng, robot.start_x, robot.start_y);
    if (loop.judge()(qpos_of(robot, sim, e.q_start, e.base_start).data()).min() > robot.start_clearance &&
        loop.safe_at_rest(e.q_start, e.base_start))
      break;
  }
  e.speed = 0.5 + 0.5 * unit(rng);
  if (e.kind == Kind::Random) {
    e.segment_s = 0.2 + 0.4 * unit(rng);
    const int segments = static_cast<int>(duration / e.segment_s) + 1;
    for (int s = 0; s < segments; ++s) {
      std::vector<double> v(n);
      for (std::size_t i = 0; i < n; ++i) v[i] = (2.0 * unit(rng) - 1.0) * robot.velocity_limit[i];
      e.random_velocity.push_back(v);
      if (base) {
        const double v_base = (2.0 * unit(rng) - 1.0) * robot.base_speed;
        e.random_base.push_back({v_base, (2.0 * unit(rng) - 1.0) * robot.base_yaw_rate});
      }
    }
  } else {
    // A target posture in contact of the kind asked for, not too far to reach in time.
    for (int tries = 0;; ++tries) {
      if (tries > 100000) fail("no colliding target posture");
      std::vector<double> q = sample_posture(rng, l, 0.05);
      // Pull it toward the start so that the motion is a short, fast one.
      const double pull = 0.3 + 0.7 * unit(rng);
      for (std::size_t i = 0; i < n; ++i) q[i] = e.q_start[i] + pull * (q[i] - e.q_start[i]);
      Pose2 b = e.base_start;
      if (base) {
        // The base drives at the target's position; it arrives facing along its way there.
        const Pose2 far = sample_pose(rng, robot.target_x, robot.target_y);
        b.x = e.base_start.x + pull * (far.x - e.base_start.x);
        b.y = e.base_start.y + pull * (far.y - e.base_start.y);
        const double way = std::atan2(b.y - e.base_start.y, b.x - e.base_start.x);
        const bool reverse = std::abs(std::remainder(way - e.base_start.yaw, 2.0 * M_PI)) > M_PI / 2;
        b.yaw = reverse ? std::remainder(way + M_PI, 2.0 * M_PI) : way;
      }
      const Clearance c = loop.judge()(qpos_of(robot, sim, q, b).data());
      const double d = e.kind == Kind::TowardEnvironment ? c.environment : c.self;
      if (d < -0.02) {
        e.q_target = q;
        e.base_target = b;
        break;
      }
    }
  }
  return e;
}

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> out;
  std::size_t p = 0;
  while (p < s.size()) {
    const std::size_t c = s.find(',', p);
    out.push_back(std::stod(s.substr(p, c == std::string::npos ? std::string::npos : c - p)));
    if (c == std::string::npos) break;
    p = c + 1;
  }
  return out;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t i = static_cast<std::size_t>(std::clamp(p * static_cast<double>(v.size() - 1), 0.0, static_cast<double>(v.size() - 1)));
  return v[i];
}

}  // namespace

int main(int argc, char** argv) {
  bool small = false;
  int episodes = 1000;
  double duration = 2.0;
  std::uint64_t seed = 1;
  Robot robot = panda();
  std::string model_path, mjcf_path;  // the robot's unless given
  std::string csv_path;
  std::vector<double> sensitivity = {1.0, 0.75, 0.5, 0.4, 0.3, 0.2, 0.1};
  bool episodes_set = false, duration_set = false, sensitivity_set = false;
  double noise = 0.0;
  auto noise_kind = Loop::NoiseKind::Uniform;
  std::string noise_kind_name = "uniform";
  bool scaling_full_cycles = false;
  double scaling_budget_us = kScalingBudgetUs;
  double slip = -1.0;  // < 0: the model's declared slip_speed
  bool base_only = false;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto value = [&]() -> std::string {
      if (a + 1 >= argc) fail(arg + " needs a value");
      return argv[++a];
    };
    if (arg == "--small") small = true;
    else if (arg == "--robot") {
      const std::string name = value();
      if (name == "panda") robot = panda();
      else if (name == "justin_like") robot = justin_like();
      else fail("unknown robot " + name + " (panda, justin_like)");
    }
    else if (arg == "--episodes") { episodes = std::stoi(value()); episodes_set = true; }
    else if (arg == "--duration") { duration = std::stod(value()); duration_set = true; }
    else if (arg == "--seed") seed = std::stoull(value());
    else if (arg == "--model") model_path = value();
    else if (arg == "--mjcf") mjcf_path = value();
    else if (arg == "--csv") csv_path = value();
    else if (arg == "--sensitivity") { sensitivity = parse_list(value()); sensitivity_set = true; }
    else if (arg == "--noise") {
      noise = std::stod(value());
      if (!(noise >= 0.0) || !std::isfinite(noise)) fail("--noise must be a finite number >= 0");
    }
    else if (arg == "--noise-kind") {
      noise_kind_name = value();
      if (noise_kind_name == "uniform") noise_kind = Loop::NoiseKind::Uniform;
      else if (noise_kind_name == "bound") noise_kind = Loop::NoiseKind::Bound;
      else if (noise_kind_name == "quantised") noise_kind = Loop::NoiseKind::Quantised;
      else fail("unknown --noise-kind " + noise_kind_name + " (uniform, bound, quantised)");
    }
    else if (arg == "--scaling-full-cycles") scaling_full_cycles = true;
    else if (arg == "--scaling-budget-us") {
      scaling_budget_us = std::stod(value());
      if (!(scaling_budget_us > 0.0)) fail("--scaling-budget-us must be > 0");
    }
    else if (arg == "--base-only") base_only = true;
    else if (arg == "--slip") {
      slip = std::stod(value());
      if (!(slip >= 0.0) || !std::isfinite(slip)) fail("--slip must be a finite number >= 0");
    }
    else fail("unknown option " + arg);
  }
  if (small) {
    if (!episodes_set) episodes = 9;
    if (!duration_set) duration = 1.0;
    if (!sensitivity_set) sensitivity = {1.0, 0.5};
  }
  if (sensitivity.empty() || sensitivity.front() != 1.0) sensitivity.insert(sensitivity.begin(), 1.0);
  if (model_path.empty()) model_path = robot.model_path;
  if (mjcf_path.empty()) mjcf_path = robot.mjcf_path;
  const bool has_base = !robot.vehicle.empty();
  double declared_slip = 0.0;  // the vehicle's slip_speed

  kinsweep::Model model = [&] {
    try {
      return kinsweep::load_model(model_path);
    } catch (const kinsweep::Error& e) {
      fail(e.what());
    }
  }();
  char error[1000] = "";
  mjModel* sim = mj_loadXML(mjcf_path.c_str(), nullptr, error, sizeof error);
  if (!sim) fail(mjcf_path + ": " + error);
  if (std::abs(sim->opt.timestep - kDt) > 1e-12) fail("the MuJoCo timestep must be the 1 ms cycle");

  Limits limits;
  double safety_factor = 0.0;
  for (std::size_t i = 0; i < robot.joints.size(); ++i) {
    const int j = mj_name2id(sim, mjOBJ_JOINT, robot.joints[i].c_str());
    if (j < 0 || model.find_input(robot.joints[i]) < 0) fail("no joint " + robot.joints[i] + " in " + mjcf_path);
    limits.lo.push_back(sim->jnt_range[2 * j]);
    limits.hi.push_back(sim->jnt_range[2 * j + 1]);
    const auto& b = model.inputs()[model.find_input(robot.joints[i])].braking;
    safety_factor = b.safety_factor;
    if (b.latency + 1e-12 < kDt + kActuatorLatency) fail("the model's braking latency is shorter than cycle + actuator");
    if (b.latency_acceleration + 1e-12 < robot.accel_limit[i]) fail("the model's latency_acceleration is below the drive's");
    if (std::abs(b.deceleration - robot.accel_limit[i]) > 1e-12) fail("the drive's acceleration limits must be the configured decelerations");
  }
  if (has_base) {
    // The drive may still accelerate the base at its limits (= the configured
    // decelerations) until the brake acts: the vehicle's latency accelerations must cover
    // that (or, as a stand-in that misses the path's change of curvature, its velocity
    // uncertainties).
    const auto veh = model.find_input(robot.vehicle);
    if (veh < 0) fail("no vehicle input " + robot.vehicle + " in " + model_path);
    const kinsweep::VehicleBraking& vb = model.inputs()[veh].vehicle_braking;
    safety_factor = vb.safety_factor;
    declared_slip = vb.slip_speed;
    if (vb.latency + 1e-12 < kDt + kActuatorLatency) fail("the vehicle's braking latency is shorter than cycle + actuator");
    const bool accelerations = vb.latency_linear_acceleration + 1e-12 >= vb.linear_deceleration &&
                               vb.latency_angular_acceleration + 1e-12 >= vb.angular_deceleration;
    const bool stand_in = vb.linear_velocity_uncertainty + 1e-12 >= vb.linear_deceleration * (kDt + kActuatorLatency) &&
                          vb.angular_velocity_uncertainty + 1e-12 >= vb.angular_deceleration * (kDt + kActuatorLatency);
    if (!accelerations && !stand_in)
      fail("the vehicle's latency accelerations do not cover the drive's acceleration during the latency");
  }

  if (slip < 0.0) slip = declared_slip;
  if (!has_base && slip > 0.0) fail("--slip: the robot has no base");
  if (!has_base && base_only) fail("--base-only: the robot has no base");
  const bool slip_declared = slip <= declared_slip * (1.0 + 1e-12);

  Loop loop(robot, model, sim, limits);
  loop.set_noise(noise, noise_kind, seed);
  loop.set_slip(slip, seed);
  loop.set_base_only(base_only);
  loop.set_scaling_ramp(!scaling_full_cycles);
  loop.set_scaling_budget(scaling_budget_us);
  {
    // The judge compares the pairs kinsweep checks, no more and no fewer (the scene's
    // frame is MuJoCo's world body).
    std::set<std::pair<std::string, std::string>> checked;
    for (const kinsweep::BodyPair& p : model.pairs()) {
      auto link = [&](int body) {
        const std::string& f = model.frames()[model.bodies()[body].frame].name;
        return f == "scene" ? std::string("world") : f;  // the root link "world" is MuJoCo's too
      };
      checked.insert(std::minmax(link(p.a), link(p.b)));
    }
    const auto judged = loop.judge().link_pairs();
    int differ = 0;
    for (const auto& p : judged)
      if (!checked.count(p)) std::fprintf(stderr, "judged, not checked by kinsweep: %s %s\n", p.first.c_str(), p.second.c_str()), ++differ;
    for (const auto& p : checked)
      if (!judged.count(p)) std::fprintf(stderr, "checked by kinsweep, not judged: %s %s\n", p.first.c_str(), p.second.c_str()), ++differ;
    std::printf("pairs: %zu link pairs, the same in kinsweep and the judge: %s\n", judged.size(), differ ? "no" : "yes");
    if (differ) fail("the judge and kinsweep compare different pairs");
  }
  {
    std::mt19937_64 rng(seed);
    std::vector<std::vector<double>> postures;
    // kinsweep's bodies contain the true geometry (a cylinder's SSCH is a prism around it,
    // docs/geometry.md), so its distance may fall short of the judge's but never exceed it by
    // more than the judge's capsule growth (make_mjcf.py, under 0.1 mm).
    double above = 0.0, below = 0.0;
    int compared = 0;
    // 300 postures for the judge's check; a robot with many joints is rarely clear at a
    // random posture, so its static distances go on sampling until 100 are compared.
    for (int i = 0; i < 300 || (has_base && compared < 100 && i < 100000); ++i) {
      const std::vector<double> q = sample_posture(rng, limits, 0.0);
      const Pose2 base = has_base ? sample_pose(rng, robot.target_x, robot.target_y) : Pose2{};
      const std::vector<double> qpos = qpos_of(robot, sim, q, base);
      if (i < 300) postures.push_back(qpos);
      const double judged = loop.judge()(qpos.data()).min();
      if (judged > 1e-3 && judged < kJudgeMarginM - 1e-3) {
        ++compared;
        const double ks = loop.static_distance(q, base);
        above = std::max(above, ks - judged);
        below = std::max(below, judged - ks);
      }
    }
    const Judge::Check c = loop.judge().self_check(postures);
    if (loop.judge().own_distances()) {
      std::printf("judge: own distances on MuJoCo's kinematics (closed forms; GJK with a separating plane for boxes and "
                  "cylinders) at %zu postures: %d pairs nearer than %.1f m, each certified to within "
                  "%.2g m; MuJoCo's mj_collision at the same pairs off by up to %.2g m, missed %d\n",
                  postures.size(), c.pairs, kJudgeMarginM, c.certified, c.worst, c.missed);
    } else {
      std::printf("judge against closed forms at %zu postures: %d pairs nearer than %.1f m, worst |error| %.2g m, missed %d\n",
                  postures.size(), c.pairs, kJudgeMarginM, c.worst, c.missed);
    }
    std::printf("kinsweep's static distance against the judge's at %d of them: at most %.2g m above, %.2g m below\n",
                compared, above, below);
    // Own distances are lower bounds: a wider interval only makes the judge harsher.
    if (loop.judge().own_distances() ? c.certified > 1e-5 : c.missed > 0 || c.worst > 1e-6)
      fail("the judge disagrees with the closed forms");
    if (above > 1e-4) fail("kinsweep's model misses geometry of the MuJoCo scene");
  }
  const auto t_start = std::chrono::steady_clock::now();
  std::vector<Episode> eps;
  for (int i = 0; i < episodes; ++i) eps.push_back(make_episode(robot, i, seed, sim, loop, limits, duration));

  std::FILE* csv = nullptr;
  if (!csv_path.empty()) {
    csv = std::fopen(csv_path.c_str(), "w");
    if (!csv) fail("cannot write " + csv_path);
    std::fprintf(csv, "episode,kind,run,decel_scale,delay_ms,contact,t_contact,min_clearance,stopped,t_stop,standstill,"
                      "clearance_standstill,saturated_drive_steps,saturated_brake_steps,max_drive_accel,brake_time_ratio,limit_hit\n");
  }
  auto log = [&](const Episode& e, const char* run, double scale, double delay_ms, const RunResult& r) {
    if (!csv) return;
    std::fprintf(csv, "%d,%s,%s,%g,%g,%d,%.4f,%.6f,%d,%.4f,%d,%.6f,%d,%d,%.4f,%.4f,%d\n", e.index, kind_name(e.kind), run,
                 scale, delay_ms, r.contact ? 1 : 0, r.t_contact, r.min_clearance, r.stopped ? 1 : 0, r.t_stop,
                 r.standstill ? 1 : 0, r.clearance_standstill, r.saturated_drive_steps, r.saturated_brake_steps,
                 r.max_drive_accel, r.brake_time_ratio, r.limit_hit ? 1 : 0);
  };

  // Without the monitor.
  int contacts_without = 0;
  std::array<int, 3> contacts_without_kind{}, episodes_kind{};
  std::vector<RunResult> without(eps.size());
  for (std::size_t i = 0; i < eps.size(); ++i) {
    without[i] = loop.run(eps[i], {.monitor = false, .duration_s = duration});
    log(eps[i], "without", 1.0, 0.0, without[i]);
    contacts_without += without[i].contact;
    contacts_without_kind[static_cast<int>(eps[i].kind)] += without[i].contact;
    ++episodes_kind[static_cast<int>(eps[i].kind)];
  }

  // With the monitor, at every real deceleration. The monitor's stops do not depend on the
  // real brake, so every row stops at the same times; only what follows differs.
  struct Row {
    double scale = 1.0;
    int contacts = 0, stops = 0, standstills = 0, brake_limited = 0, drive_limited = 0, limit_hits = 0;
    std::vector<double> standstill_clearance;
    double min_clearance = kContactMarginM, max_brake_time_ratio = 0.0, max_drive_accel = 0.0;
    double max_base_accel = 0.0, max_base_yaw_accel = 0.0;
    double path = 0.0;  // joint-space path before the brake acts, summed [rad]
  };
  std::vector<Row> rows;
  std::vector<RunResult> with_nominal(eps.size());
  int failures = 0;
  std::vector<double> nominal_cycles_us;
  loop.cycle_us().reserve(eps.size() * static_cast<std::size_t>(duration / kDt + 1));
  for (double scale : sensitivity) {
    Row row;
    row.scale = scale;
    for (std::size_t i = 0; i < eps.size(); ++i) {
      const RunResult r = loop.run(eps[i], {.monitor = true, .decel_scale = scale, .duration_s = duration});
      if (scale == 1.0) with_nominal[i] = r;
      log(eps[i], "with", scale, 0.0, r);
      row.contacts += r.contact;
      row.stops += r.stopped;
      row.standstills += r.standstill;
      row.brake_limited += r.saturated_brake_steps > 0;
      row.drive_limited += r.saturated_drive_steps > 0;
      row.limit_hits += r.limit_hit;
      if (r.standstill) row.standstill_clearance.push_back(r.clearance_standstill);
      row.min_clearance = std::min(row.min_clearance, r.min_clearance);
      row.max_brake_time_ratio = std::max(row.max_brake_time_ratio, r.brake_time_ratio);
      row.max_drive_accel = std::max(row.max_drive_accel, r.max_drive_accel);
      row.max_base_accel = std::max(row.max_base_accel, r.max_base_accel);
      row.max_base_yaw_accel = std::max(row.max_base_yaw_accel, r.max_base_yaw_accel);
      row.path += r.path_rad;
      if (r.contact && scale * safety_factor >= 1.0 - 1e-12 && noise <= 1.0 && slip_declared) {
        ++failures;
        std::fprintf(stderr, "CONTACT with the monitor: episode %d (%s), real deceleration %g of configured, t = %.3f s\n",
                     eps[i].index, kind_name(eps[i].kind), scale, r.t_contact);
      }
    }
    rows.push_back(std::move(row));
    if (scale == 1.0) nominal_cycles_us = loop.cycle_us();
  }

  // Speed scaling in the loop: the same episodes, the drive following λ·command, with the
  // brake as configured and as weak as the model allows. The cycle on the measured state
  // stays the safety function, so contacts must stay 0; what changes is how often the robot
  // has to brake fully and how far it gets.
  struct ScaledRow {
    double scale = 1.0;
    int contacts = 0, stops = 0, stops_by_query = 0, stops_by_budget = 0;
    std::vector<double> standstill_clearance;
    double min_clearance = kContactMarginM, max_drive_accel = 0.0;
    double max_base_accel = 0.0, max_base_yaw_accel = 0.0;
    long cycles = 0, slowed = 0;
    double scale_sum = 0.0, path_scaled = 0.0, path_stop_only = 0.0;
    int max_query_cycles = 0;
    long full_cycles = 0, pair_checks = 0;
  };
  std::vector<ScaledRow> scaled_rows;
  std::vector<double> query_cycles_us;
  loop.query_us().reserve(eps.size() * static_cast<std::size_t>(duration / kDt + 1));
  for (const double scale : {1.0, 1.0 / safety_factor}) {
    ScaledRow row;
    row.scale = scale;
    // The stop-only path at this deceleration: its sensitivity row's, else run here.
    const auto same = std::find_if(rows.begin(), rows.end(), [&](const Row& x) { return x.scale == scale; });
    if (same != rows.end()) {
      row.path_stop_only = same->path;
    } else {
      for (const Episode& e : eps)
        row.path_stop_only += loop.run(e, {.monitor = true, .decel_scale = scale, .duration_s = duration}).path_rad;
    }
    for (std::size_t i = 0; i < eps.size(); ++i) {
      const RunResult r =
          loop.run(eps[i], {.monitor = true, .decel_scale = scale, .duration_s = duration, .speed_scaling = true});
      log(eps[i], "scaled", scale, 0.0, r);
      row.contacts += r.contact;
      row.stops += r.stopped;
      row.stops_by_query += r.stopped_by_scaling;
      row.stops_by_budget += r.stopped_by_scaling && r.scaling_out_of_budget;
      if (r.standstill) row.standstill_clearance.push_back(r.clearance_standstill);
      row.min_clearance = std::min(row.min_clearance, r.min_clearance);
      row.max_drive_accel = std::max(row.max_drive_accel, r.max_drive_accel);
      row.max_base_accel = std::max(row.max_base_accel, r.max_base_accel);
      row.max_base_yaw_accel = std::max(row.max_base_yaw_accel, r.max_base_yaw_accel);
      row.cycles += r.scaled_cycles;
      row.slowed += r.slowed_cycles;
      row.scale_sum += r.scale_sum;
      row.max_query_cycles = std::max(row.max_query_cycles, r.max_query_cycles);
      row.full_cycles += r.query_full_cycles;
      row.pair_checks += r.query_pair_checks;
      row.path_scaled += r.path_rad;
      if (r.contact && scale * safety_factor >= 1.0 - 1e-12 && slip_declared) {
        ++failures;
        std::fprintf(stderr, "CONTACT with the monitor and speed scaling: episode %d (%s), real deceleration %g of "
                             "configured, t = %.3f s\n",
                     eps[i].index, kind_name(eps[i].kind), scale, r.t_contact);
      }
    }
    if (scale == 1.0) query_cycles_us = loop.query_us();
    scaled_rows.push_back(std::move(row));
  }

  // False stops: each stop replayed with the brake delayed, with the configured brake and
  // with the weakest the model allows (configured / safety factor).
  const std::vector<double> delays_ms = small ? std::vector<double>{20} : std::vector<double>{5, 20, 50, 200};
  const std::array<double, 2> replay_scales = {1.0, 1.0 / safety_factor};
  std::array<std::vector<int>, 2> still_clear, still_apart;  // contact-free; and >= the safety distance
  int stops_nominal = 0;
  for (std::size_t s = 0; s < replay_scales.size(); ++s) {
    still_clear[s].assign(delays_ms.size(), 0);
    still_apart[s].assign(delays_ms.size(), 0);
    for (std::size_t i = 0; i < eps.size(); ++i) {
      const RunResult& r = with_nominal[i];
      if (!r.stopped) continue;
      stops_nominal += s == 0;
      for (std::size_t k = 0; k < delays_ms.size(); ++k) {
        const RunResult late = loop.run(eps[i], {.monitor = false,
                                                 .brake_at_s = r.t_stop + kActuatorLatency + delays_ms[k] / 1000.0,
                                                 .decel_scale = replay_scales[s],
                                                 .duration_s = duration + delays_ms[k] / 1000.0});
        log(eps[i], "delayed", replay_scales[s], delays_ms[k], late);
        still_clear[s][k] += !late.contact;
        still_apart[s][k] += late.min_clearance >= model.safety_distance();
      }
    }
  }
  int stops_in_clear_episodes = 0;
  for (std::size_t i = 0; i < eps.size(); ++i) stops_in_clear_episodes += with_nominal[i].stopped && !without[i].contact;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (csv) std::fclose(csv);

  std::printf("closed loop, %s in MuJoCo %s: %d episodes of %.1f s (seed %llu), safety factor %g, latency %.0f ms "
              "(1 ms cycle + %.0f ms actuator), safety distance %.3f m, measurement noise %g x the declared uncertainty (%s)\n",
              robot.title.c_str(), mj_versionString(), episodes, duration, static_cast<unsigned long long>(seed), safety_factor,
              1000.0 * (kDt + kActuatorLatency), 1000.0 * kActuatorLatency, model.safety_distance(), noise, noise_kind_name.c_str());
  std::printf("without the monitor: %d of %d episodes in contact (random %d/%d, toward the environment %d/%d, toward "
              "the robot %d/%d)\n",
              contacts_without, episodes, contacts_without_kind[0], episodes_kind[0], contacts_without_kind[1],
              episodes_kind[1], contacts_without_kind[2], episodes_kind[2]);
  std::printf("\nwith the monitor:\n\n| real / configured deceleration | contacts | stops | standstill clearance min "
              "[mm] | median [mm] | smallest clearance, to 50 [mm] | brakes torque-limited | braking time / ideal, max | end stop reached |\n"
              "|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& row : rows) {
    const double mn = percentile(row.standstill_clearance, 0.0);
    std::printf("| %g | %d | %d | %.1f | %.1f | %.1f | %d | %.2f | %d |\n", row.scale, row.contacts, row.stops,
                1000.0 * mn, 1000.0 * percentile(row.standstill_clearance, 0.5), 1000.0 * row.min_clearance,
                row.brake_limited, row.max_brake_time_ratio, row.limit_hits);
  }
  if (has_base) {
    // What the monitor stopped for (configured brake): its closest link pair at the STOP.
    std::map<std::pair<std::string, std::string>, int> by_pair;
    std::vector<double> t_stops;
    for (const RunResult& r : with_nominal) {
      if (!r.stopped) continue;
      t_stops.push_back(r.t_stop);
      if (r.stop_pair < 0) continue;
      const kinsweep::BodyPair& p = model.pairs()[static_cast<std::size_t>(r.stop_pair)];
      auto link = [&](int body) { return model.frames()[model.bodies()[body].frame].name; };
      ++by_pair[std::minmax(link(p.a), link(p.b))];
    }
    std::vector<std::pair<int, std::pair<std::string, std::string>>> sorted;
    for (const auto& [pair, count] : by_pair) sorted.push_back({count, pair});
    std::sort(sorted.rbegin(), sorted.rend());
    std::printf("\nstops (configured brake) at a median %.3f s into the episode, %.3f s at the earliest; closest pair at "
                "the STOP:",
                percentile(t_stops, 0.5), percentile(t_stops, 0.0));
    for (std::size_t k = 0; k < sorted.size() && k < 8; ++k)
      std::printf("%s %s-%s %d", k ? "," : "", sorted[k].second.first.c_str(), sorted[k].second.second.c_str(),
                  sorted[k].first);
    std::printf(" (%zu pairs in all)\n", sorted.size());
  }
  std::printf("\nfalse stops: of %d stops, still contact-free (at least the safety distance apart) with the brake "
              "delayed by\n\n| real brake |",
              stops_nominal);
  for (double d : delays_ms) std::printf(" %g ms |", d);
  std::printf("\n|---|");
  for (std::size_t k = 0; k < delays_ms.size(); ++k) std::printf("---|");
  std::printf("\n");
  for (std::size_t s = 0; s < replay_scales.size(); ++s) {
    std::printf("| %g of configured |", replay_scales[s]);
    for (std::size_t k = 0; k < delays_ms.size(); ++k) std::printf(" %d (%d) |", still_clear[s][k], still_apart[s][k]);
    std::printf("\n");
  }
  std::printf("\nstops in episodes that have no contact without the monitor at all: %d\n", stops_in_clear_episodes);
  std::printf("\nwith the monitor and speed scaling (the drive follows the certified fraction of its command):\n\n"
              "| real / configured deceleration | contacts | full stops | of them: no λ certified | of those: out of "
              "budget | standstill clearance min [mm] | smallest clearance, to 50 [mm] | mean λ | cycles slowed | path, "
              "against stop-only |\n"
              "|---|---|---|---|---|---|---|---|---|---|\n");
  for (const ScaledRow& row : scaled_rows) {
    const double mn = percentile(row.standstill_clearance, 0.0);
    std::printf("| %g | %d | %d | %d | %d | %.1f | %.1f | %.3f | %.1f %% | %.2f |\n", row.scale, row.contacts, row.stops,
                row.stops_by_query, row.stops_by_budget, 1000.0 * mn, 1000.0 * row.min_clearance,
                row.cycles ? row.scale_sum / static_cast<double>(row.cycles) : 0.0,
                row.cycles ? 100.0 * static_cast<double>(row.slowed) / static_cast<double>(row.cycles) : 0.0,
                row.path_stop_only > 0.0 ? row.path_scaled / row.path_stop_only : 0.0);
  }
  {
    const ScaledRow& nominal_row = scaled_rows.front();
    const double queries = static_cast<double>(std::max(1L, nominal_row.cycles));
    std::printf("speed-scaling queries at k = 1: %ld, a mean %.2f full cycles and %.2f pair checks each\n",
                nominal_row.cycles, static_cast<double>(nominal_row.full_cycles) / queries,
                static_cast<double>(nominal_row.pair_checks) / queries);
  }
  std::printf("speed-scaling query (%s): budget %.0f us, at most %d cycles per query; cycle and query together (wall clock): "
              "median %.1f us, p99 %.1f us, max %.1f us over %zu cycles\n",
              scaling_full_cycles ? "a full cycle per scale" : "ramp", loop.scaling_budget(), scaled_rows.front().max_query_cycles, percentile(query_cycles_us, 0.5),
              percentile(query_cycles_us, 0.99), percentile(query_cycles_us, 1.0), query_cycles_us.size());
  const Row& nominal = rows.front();
  std::printf("drive: largest joint acceleration before the brake acts %.2f rad/s^2 (model's latency_acceleration %g), "
              "torque-limited in %d episodes\n",
              nominal.max_drive_accel, model.inputs()[model.find_input(robot.joints[0])].braking.latency_acceleration,
              nominal.drive_limited);
  if (has_base) {
    const auto& vb = model.inputs()[model.find_input(robot.vehicle)].vehicle_braking;
    std::printf("base: largest acceleration before the brake acts %.3f m/s^2 and %.3f rad/s^2 (configured "
                "decelerations %g and %g, latency accelerations %g m/s^2 and %g rad/s^2, velocity uncertainties "
                "%g m/s and %g rad/s)\n",
                nominal.max_base_accel, nominal.max_base_yaw_accel, vb.linear_deceleration, vb.angular_deceleration,
                vb.latency_linear_acceleration, vb.latency_angular_acceleration, vb.linear_velocity_uncertainty,
                vb.angular_velocity_uncertainty);
    std::printf("base slip: slides sideways at up to %g m/s while moving (the model declares slip_speed %g m/s%s)%s\n",
                slip, vb.slip_speed, slip_declared ? "" : ": beyond it, contacts are reported, not failed",
                base_only ? "; only the base drives, the arm holds its start posture" : "");
  }
  const std::vector<double>& cyc = nominal_cycles_us;
  std::printf("monitor cycle (wall clock, shared machine): median %.1f us, p99 %.1f us, max %.1f us over %zu cycles\n",
              percentile(cyc, 0.5), percentile(cyc, 0.99), percentile(cyc, 1.0), cyc.size());
  std::printf("total %.1f s\n", seconds);
  mj_deleteModel(sim);
  if (failures > 0) {
    std::printf("FAIL: %d contacts with the monitor within the safety factor\n", failures);
    return 1;
  }
  const double latency_acceleration = model.inputs()[model.find_input(robot.joints[0])].braking.latency_acceleration;
  double max_drive_accel = nominal.max_drive_accel;
  for (const ScaledRow& row : scaled_rows) max_drive_accel = std::max(max_drive_accel, row.max_drive_accel);
  if (max_drive_accel > latency_acceleration * (1.0 + 1e-6)) {
    std::printf("FAIL: the drive accelerated beyond the braking model's latency acceleration\n");
    return 1;
  }
  if (has_base) {
    const auto& vb = model.inputs()[model.find_input(robot.vehicle)].vehicle_braking;
    double lin = nominal.max_base_accel, ang = nominal.max_base_yaw_accel;
    for (const ScaledRow& row : scaled_rows) {
      lin = std::max(lin, row.max_base_accel);
      ang = std::max(ang, row.max_base_yaw_accel);
    }
    if (lin > vb.linear_deceleration * (1.0 + 1e-6) || ang > vb.angular_deceleration * (1.0 + 1e-6)) {
      std::printf("FAIL: the base accelerated beyond the configured decelerations, which the model's latency "
                  "accelerations cover\n");
      return 1;
    }
  }
  if (contacts_without == 0 || stops_nominal == 0) {
    std::printf("FAIL: the episodes prove nothing (%d contacts without the monitor, %d stops)\n", contacts_without,
                stops_nominal);
    return 1;
  }
  return 0;
}
