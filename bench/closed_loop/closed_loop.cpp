// The closed loop in MuJoCo (docs/closed-loop.md): a simulated Panda driven at random and
// adversarial joint velocities among a table, a shelf and a wall; the monitor runs every
// 1 ms on the simulated joint positions and velocities, and at STOP the drive brakes after
// the actuator latency at a constant deceleration. Each episode also runs without the
// monitor, and the monitor's stops are replayed with the brake delayed.
//
//   kinsweep_closed_loop [--small] [--episodes N] [--duration S] [--seed S]
//                        [--model FILE] [--mjcf FILE] [--csv FILE] [--sensitivity a,b,...]
//
// --small: 9 episodes of 1 s at the configured deceleration and at half of it, stops
// replayed 20 ms late only (the ctest run). Defaults: 1000 episodes of 2 s, sensitivity
// 1,0.75,0.5,0.4,0.3,0.2,0.1 (the real deceleration as a fraction of the configured one).
// --csv: one line per episode and run. Exit 1 when an episode with the monitor and a real
// deceleration of at least the configured one over the safety factor touches anything,
// when the drive accelerated beyond the braking model's latency acceleration, or when the
// run proves nothing (no contact without the monitor, or no stop); 2 on an input error or
// when the judge or the two models fail their checks.
//
// The judge of contact is MuJoCo's own collision on the scene's geoms (make_mjcf.py), run on
// a copy of the model with contacts on and every geom's margin raised (kContactMarginM every
// step, kJudgeMarginM for reported clearances), so that mj_collision reports every candidate
// pair nearer than that with its distance. It never calls kinsweep; before the episodes it
// is checked against closed forms, and kinsweep's static distances against it.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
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
#include "kinsweep/tree/workspace.hpp"

namespace {

using kinsweep::InputState;

constexpr int kArm = 7;
constexpr double kDt = 0.001;              // simulation step = monitor cycle [s]
constexpr double kActuatorLatency = 0.002; // STOP seen at t acts from t + this [s]
constexpr double kJudgeMarginM = 0.5;      // the judge's distances above this are reported as this [m]
constexpr double kContactMarginM = 0.05;   // the same for the every-step contact check (cheaper)
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kScalingBudgetUs = 500.0;  // speed-scaling query per cycle (SpeedScalingOptions::budget_us)

const char* const kJointNames[kArm] = {"panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4",
                                       "panda_joint5", "panda_joint6", "panda_joint7"};

// The drive's acceleration limits = the configured decelerations (Franka's published joint
// acceleration limits) [rad/s^2]; each stays within the model's latency_acceleration (20).
constexpr std::array<double, kArm> kAccelLimit = {15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0};
constexpr std::array<double, kArm> kVelocityLimit = {2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61};

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "kinsweep_closed_loop: %s\n", what.c_str());
  std::exit(2);
}

// ---------------------------------------------------------------------------------------
// The judge: exact distances on the true collision geometry, by MuJoCo.

struct Clearance {
  double environment = kJudgeMarginM;  ///< nearest robot geom to a world geom [m]
  double self = kJudgeMarginM;         ///< nearest pair of robot geoms [m]
  double min() const { return std::min(environment, self); }
};

class Judge {
 public:
  Judge(const mjModel* sim, double margin) : m_(mj_copyModel(nullptr, sim)), d_(mj_makeData(m_)), margin_(margin) {
    m_->opt.disableflags &= ~mjDSBL_CONTACT;
    for (int g = 0; g < m_->ngeom; ++g) m_->geom_margin[g] = margin;
  }
  ~Judge() {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  Judge(const Judge&) = delete;
  Judge& operator=(const Judge&) = delete;

  Clearance operator()(const double* qpos) {
    std::memcpy(d_->qpos, qpos, sizeof(double) * m_->nq);
    mj_kinematics(m_, d_);
    mj_comPos(m_, d_);
    mj_collision(m_, d_);
    if (d_->ncon >= m_->nconmax) fail("the judge's contact list is full");
    Clearance c{margin_, margin_};
    for (int i = 0; i < d_->ncon; ++i) {
      const mjContact& k = d_->contact[i];
      const bool world = m_->geom_bodyid[k.geom1] == 0 || m_->geom_bodyid[k.geom2] == 0;
      double& slot = world ? c.environment : c.self;
      slot = std::min(slot, k.dist);
    }
    return c;
  }

  struct Check {
    int pairs = 0;        ///< candidate pairs compared, nearer than the margin and apart
    int missed = 0;       ///< of them, left out by mj_collision
    double worst = 0.0;   ///< largest |MuJoCo's distance - the closed form| [m]
  };
  /// The judge against closed forms on this scene at the given postures: every candidate
  /// capsule-box and capsule-capsule pair's distance from its capsule's segment, by a
  /// golden-section search along it (the distance from a point to a convex set is convex).
  /// The link pairs the judge compares ("world" for the scene), sorted by name.
  std::set<std::pair<std::string, std::string>> link_pairs() const {
    std::set<std::pair<std::string, std::string>> out;
    for (int g1 = 0; g1 < m_->ngeom; ++g1)
      for (int g2 = g1 + 1; g2 < m_->ngeom; ++g2)
        if (candidate(g1, g2)) {
          std::string a = mj_id2name(m_, mjOBJ_BODY, m_->geom_bodyid[g1]);
          std::string b = mj_id2name(m_, mjOBJ_BODY, m_->geom_bodyid[g2]);
          out.insert(std::minmax(a, b));
        }
    return out;
  }

  Check self_check(const std::vector<std::vector<double>>& qpos) {
    Check out;
    std::vector<double> best(static_cast<std::size_t>(m_->ngeom * m_->ngeom));
    for (const auto& q : qpos) {
      (*this)(q.data());
      std::fill(best.begin(), best.end(), kInf);
      for (int i = 0; i < d_->ncon; ++i) {
        const mjContact& k = d_->contact[i];
        const int a = std::min(k.geom1, k.geom2), b = std::max(k.geom1, k.geom2);
        best[a * m_->ngeom + b] = std::min(best[a * m_->ngeom + b], static_cast<double>(k.dist));
      }
      for (int g1 = 0; g1 < m_->ngeom; ++g1)
        for (int g2 = g1 + 1; g2 < m_->ngeom; ++g2) {
          if (!candidate(g1, g2)) continue;
          const double ref = reference(g1, g2);
          if (!(ref > 1e-4 && ref < margin_ - 1e-3)) continue;  // penetration depth is not a distance
          ++out.pairs;
          const double got = best[g1 * m_->ngeom + g2];
          if (!std::isfinite(got)) ++out.missed;
          else out.worst = std::max(out.worst, std::abs(got - ref));
        }
    }
    return out;
  }

 private:
  bool candidate(int g1, int g2) const {
    const int b1 = m_->geom_bodyid[g1], b2 = m_->geom_bodyid[g2];
    if (b1 == b2 || m_->body_weldid[b1] == m_->body_weldid[b2]) return false;
    for (int e = 0; e < m_->nexclude; ++e) {
      const int sig = m_->exclude_signature[e];
      if (sig == ((std::min(b1, b2) + 1) << 16) + std::max(b1, b2) + 1) return false;
    }
    return true;
  }
  // Centre, axis and half-length of a capsule geom in the world.
  void segment(int g, double p0[3], double p1[3]) const {
    const double* c = d_->geom_xpos + 3 * g;
    const double* R = d_->geom_xmat + 9 * g;
    const double h = m_->geom_size[3 * g + 1];
    for (int i = 0; i < 3; ++i) {
      p0[i] = c[i] - h * R[3 * i + 2];
      p1[i] = c[i] + h * R[3 * i + 2];
    }
  }
  double point_to(int g, const double p[3]) const {
    if (m_->geom_type[g] == mjGEOM_BOX) {
      const double* c = d_->geom_xpos + 3 * g;
      const double* R = d_->geom_xmat + 9 * g;
      double s = 0.0;
      for (int j = 0; j < 3; ++j) {
        double p_box = 0.0;
        for (int i = 0; i < 3; ++i) p_box += R[3 * i + j] * (p[i] - c[i]);
        const double out = std::max(0.0, std::abs(p_box) - m_->geom_size[3 * g + j]);
        s += out * out;
      }
      return std::sqrt(s);
    }
    double a[3], b[3];
    segment(g, a, b);
    double ab2 = 0.0, t = 0.0;
    for (int i = 0; i < 3; ++i) {
      ab2 += (b[i] - a[i]) * (b[i] - a[i]);
      t += (p[i] - a[i]) * (b[i] - a[i]);
    }
    t = ab2 > 0.0 ? std::clamp(t / ab2, 0.0, 1.0) : 0.0;
    double s = 0.0;
    for (int i = 0; i < 3; ++i) s += std::pow(p[i] - (a[i] + t * (b[i] - a[i])), 2);
    return std::sqrt(s) - m_->geom_size[3 * g];
  }
  double reference(int g1, int g2) const {
    if (m_->geom_type[g1] != mjGEOM_CAPSULE) std::swap(g1, g2);
    if (m_->geom_type[g1] != mjGEOM_CAPSULE) fail("the judge's self-check knows capsules and boxes only");
    double a[3], b[3];
    segment(g1, a, b);
    auto f = [&](double t) {
      const double p[3] = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
      return point_to(g2, p);
    };
    double lo = 0.0, hi = 1.0;
    const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
    for (int it = 0; it < 80; ++it) {
      const double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
      (f(x1) < f(x2) ? hi : lo) = f(x1) < f(x2) ? x2 : x1;
    }
    return std::min({f(0.0), f(1.0), f((lo + hi) / 2)}) - m_->geom_size[3 * g1];
  }

  mjModel* m_;
  mjData* d_;
  double margin_;
};

// ---------------------------------------------------------------------------------------
// Episodes: a start posture and what the driver commands from it.

enum class Kind { Random, TowardEnvironment, TowardSelf };
const char* kind_name(Kind k) {
  return k == Kind::Random ? "random" : k == Kind::TowardEnvironment ? "environment" : "self";
}

struct Episode {
  int index = 0;
  Kind kind = Kind::Random;
  std::array<double, kArm> q_start{};
  std::array<double, kArm> q_target{};  ///< adversarial: a posture in contact
  double speed = 1.0;                   ///< fraction of the velocity limits commanded
  std::vector<std::array<double, kArm>> random_velocity;  ///< random: one per segment
  double segment_s = 0.3;
};

struct Limits {
  std::array<double, kArm> lo{}, hi{};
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
  double brake_time_ratio = 0.0;  ///< brake to standstill over the time at the commanded deceleration
  bool limit_hit = false;         ///< some joint reached its end stop
  // Speed scaling (RunOptions::speed_scaling), over the cycles before any stop:
  long scaled_cycles = 0;       ///< cycles that asked for λ
  double scale_sum = 0.0;       ///< their λ, summed
  long slowed_cycles = 0;       ///< of them, λ < 1
  int max_query_cycles = 0;     ///< most cycles one query evaluated
  bool stopped_by_scaling = false;  ///< the query found no certified λ (not even 0): brake
  double path_rad = 0.0;        ///< joint-space distance travelled before the brake acts [rad]

};

class Loop {
 public:
  Loop(const kinsweep::Model& model, mjModel* sim, const Limits& limits)
      : model_(model), sim_(sim), d_(mj_makeData(sim)), judge_(sim, kJudgeMarginM), contact_judge_(sim, kContactMarginM), ws_(model), sws_(model), state_(kinsweep::State::null(model)),
        query_(kinsweep::State::null(model)),
        limits_(limits), M_(static_cast<std::size_t>(sim->nv * sim->nv)) {
    for (int i = 0; i < kArm; ++i) {
      input_[i] = model.find_input(kJointNames[i]);
      const int j = mj_name2id(sim, mjOBJ_JOINT, kJointNames[i]);
      if (input_[i] < 0 || j < 0) fail(std::string("no joint ") + kJointNames[i]);
      qadr_[i] = sim->jnt_qposadr[j];
      vadr_[i] = sim->jnt_dofadr[j];
      if (vadr_[i] != i) fail("the arm joints must be the scene's first seven degrees of freedom, in order");
      state_.inputs[input_[i]].mode = InputState::Mode::PositionVelocity;
      const auto& b = model.inputs()[input_[i]].braking;
      decel_[i] = b.deceleration;
      safety_factor_ = b.safety_factor;
    }
    if (sim->nv != kArm || sim->nu != kArm) fail("the MuJoCo scene must have the 7 arm joints and motors only");
    for (int u = 0; u < kArm; ++u) {
      const int j = sim->actuator_trnid[2 * u];
      motor_of_dof_[sim->jnt_dofadr[j]] = u;
    }
    cycle_.refine_below = model.safety_distance();  // the verdict cycle (docs/realtime.md)
    for (int i = 0; i < kArm; ++i) query_.inputs[input_[i]].mode = InputState::Mode::PositionVelocity;
    scaling_.cycle = cycle_;
    // The query shares the 1 ms period with the cycle: a wall-clock budget bounds it (the
    // λ it returns stays certified; with none certified in time it answers Stop).
    scaling_.budget_us = kScalingBudgetUs;
  }
  ~Loop() { mj_deleteData(d_); }
  Loop(const Loop&) = delete;
  Loop& operator=(const Loop&) = delete;

  Judge& judge() { return judge_; }
  /// Wall-clock times of the monitor's cycles so far [us] (up to the reserved count).
  std::vector<double>& cycle_us() { return cycle_us_; }
  /// The same for a cycle and its speed-scaling query together (RunOptions::speed_scaling).
  std::vector<double>& query_us() { return query_us_; }

  /// The monitor's verdict at rest in q (start postures must be SAFE).
  bool safe_at_rest(const std::array<double, kArm>& q) {
    for (int i = 0; i < kArm; ++i) {
      state_.inputs[input_[i]].position = q[i];
      state_.inputs[input_[i]].velocity = 0.0;
    }
    return kinsweep::run_cycle(model_, state_, ws_, cycle_).verdict == kinsweep::Verdict::Safe;
  }

  /// kinsweep's exact static distance at q (every pair refined), to check that the two
  /// models agree where the robot stands still.
  double static_distance(const std::array<double, kArm>& q) {
    for (int i = 0; i < kArm; ++i) {
      state_.inputs[input_[i]].mode = InputState::Mode::Interval;
      state_.inputs[input_[i]].interval = {q[i], q[i]};
    }
    const auto cr = kinsweep::run_cycle(model_, state_, ws_);
    const double d = cr.min_distance;
    for (int i = 0; i < kArm; ++i) state_.inputs[input_[i]].mode = InputState::Mode::PositionVelocity;
    return d;
  }

  RunResult run(const Episode& e, const RunOptions& o) {
    mj_resetData(sim_, d_);
    sws_.reset();
    double scale = 1.0;  // λ of the drive's command (1 without speed scaling)
    for (int i = 0; i < kArm; ++i) d_->qpos[qadr_[i]] = e.q_start[i];
    RunResult r;
    double brake_from = o.brake_at_s;  // the brake acts from here
    bool braking_requested = std::isfinite(o.brake_at_s);
    if (braking_requested) {
      r.stopped = true;
      r.t_stop = o.brake_at_s;
    }
    double brake_started_s = kInf, ideal_brake_s = 0.0;
    std::array<double, kArm> a_brake{};
    for (int i = 0; i < kArm; ++i) a_brake[i] = o.decel_scale * decel_[i];
    const int steps = static_cast<int>(std::lround(o.duration_s / kDt));
    const int brake_steps = 3000;  // a stop near the end still runs to standstill
    for (int k = 0;; ++k) {
      const double t = k * kDt;
      // The measured state of this cycle.
      const Clearance c = contact_judge_(d_->qpos);
      for (int i = 0; i < kArm; ++i)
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
        for (int i = 0; i < kArm; ++i) {
          const double v = std::abs(d_->qvel[vadr_[i]]), q = d_->qpos[qadr_[i]];
          const bool in_stop = q <= limits_.lo[i] || q >= limits_.hi[i];
          still = still && (v < 1e-9 || (in_stop && v < 1e-3));
        }
        if (still) {
          r.standstill = true;
          if (ideal_brake_s >= kDt) r.brake_time_ratio = (t - brake_started_s) / ideal_brake_s;
          r.clearance_standstill = judge_(d_->qpos).min();
          break;
        }
      }
      if (o.monitor && !braking_requested) {
        for (int i = 0; i < kArm; ++i) {
          state_.inputs[input_[i]].position = d_->qpos[qadr_[i]];
          state_.inputs[input_[i]].velocity = d_->qvel[vadr_[i]];
        }
        const auto t0 = std::chrono::steady_clock::now();
        const kinsweep::CycleResult cr = kinsweep::run_cycle(model_, state_, ws_, cycle_);
        const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
        if (cycle_us_.size() < cycle_us_.capacity()) cycle_us_.push_back(us);
        if (cr.verdict == kinsweep::Verdict::Stop) {
          braking_requested = true;
          r.stopped = true;
          r.t_stop = t;
          brake_from = t + kActuatorLatency;
        } else if (o.speed_scaling) {
          // The next command, slowed to what braking is certified from (docs/speed-scaling.md):
          // the cycle above on the measured state stays the safety function.
          for (int i = 0; i < kArm; ++i) {
            query_.inputs[input_[i]].position = d_->qpos[qadr_[i]];
            query_.inputs[input_[i]].velocity = command(e, i, t);
          }
          const auto q0 = std::chrono::steady_clock::now();
          const kinsweep::SpeedScalingResult sr = kinsweep::speed_scale(model_, query_, ws_, sws_, scaling_);
          const double qus = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - q0).count();
          if (query_us_.size() < query_us_.capacity()) query_us_.push_back(us + qus);
          ++r.scaled_cycles;
          r.max_query_cycles = std::max(r.max_query_cycles, sr.cycles);
          if (sr.verdict == kinsweep::Verdict::Stop) {
            braking_requested = r.stopped = r.stopped_by_scaling = true;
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
      std::array<double, kArm> qacc{};
      const bool brake_now = braking_requested && t >= brake_from - 1e-12;
      if (brake_now && !std::isfinite(brake_started_s)) {
        brake_started_s = t;
        for (int i = 0; i < kArm; ++i) ideal_brake_s = std::max(ideal_brake_s, std::abs(d_->qvel[vadr_[i]]) / a_brake[i]);
      }
      for (int i = 0; i < kArm; ++i) {
        const double v = d_->qvel[vadr_[i]];
        if (brake_now) {
          qacc[i] = -std::copysign(std::min(a_brake[i], std::abs(v) / kDt), v);
        } else {
          const double v_cmd = scale * command(e, i, t);
          qacc[i] = std::clamp((v_cmd - v) / kDt, -kAccelLimit[i], kAccelLimit[i]);
        }
      }
      if (!brake_now) {
        double dq2 = 0.0;
        for (int i = 0; i < kArm; ++i) dq2 += d_->qvel[vadr_[i]] * d_->qvel[vadr_[i]];
        r.path_rad += std::sqrt(dq2) * kDt;
      }
      step(qacc, brake_now, r);
    }
    return r;
  }

 private:
  // The driver's velocity command for joint i at time t, from the measured posture.
  double command(const Episode& e, int i, double t) const {
    const double q = d_->qpos[qadr_[i]];
    double v_cmd;
    if (e.kind == Kind::Random) {
      const std::size_t seg = std::min(e.random_velocity.size() - 1, static_cast<std::size_t>(t / e.segment_s));
      v_cmd = e.random_velocity[seg][i];
    } else {
      // Straight at the colliding posture, at full commanded speed until near it.
      const double err = e.q_target[i] - q;
      v_cmd = std::clamp(8.0 * err, -1.0, 1.0) * e.speed * kVelocityLimit[i];
    }
    // Never into a joint limit: the speed from which the weakest brake the model allows
    // (deceleration / safety factor) still stops before it; the margin covers the latency.
    const double margin = 0.02, a = decel_[i] / safety_factor_;
    const double up = std::sqrt(2.0 * a * std::max(0.0, limits_.hi[i] - margin - q));
    const double down = std::sqrt(2.0 * a * std::max(0.0, q - limits_.lo[i] - margin));
    return std::clamp(v_cmd, -down, up);
  }

  // Computed torque tau = b + alpha * M * qacc_des, b = bias - passive. Where a motor's
  // limit would clip it, the whole acceleration is scaled down (largest alpha in [0, 1]
  // that fits every motor), so that no joint is pushed beyond its command through the
  // coupling in M: the drive's accelerations stay within the model's latency acceleration.
  void step(const std::array<double, kArm>& qacc_des, bool braking, RunResult& r) {
    mj_step1(sim_, d_);
    mj_fullM(sim_, M_.data(), d_->qM);
    std::array<double, kArm> b{}, m{};
    double alpha = 1.0;
    for (int row = 0; row < kArm; ++row) {
      b[row] = d_->qfrc_bias[row] - d_->qfrc_passive[row];
      for (int col = 0; col < kArm; ++col) m[row] += M_[row * kArm + col] * qacc_des[col];
      const int u = motor_of_dof_[row];
      const double lo = sim_->actuator_ctrlrange[2 * u], hi = sim_->actuator_ctrlrange[2 * u + 1];
      if (b[row] + m[row] > hi) alpha = std::min(alpha, std::max(0.0, (hi - b[row]) / m[row]));
      if (b[row] + m[row] < lo) alpha = std::min(alpha, std::max(0.0, (lo - b[row]) / m[row]));
    }
    for (int row = 0; row < kArm; ++row) {
      const int u = motor_of_dof_[row];
      d_->ctrl[u] = std::clamp(b[row] + alpha * m[row], sim_->actuator_ctrlrange[2 * u], sim_->actuator_ctrlrange[2 * u + 1]);
    }
    if (alpha < 1.0) ++(braking ? r.saturated_brake_steps : r.saturated_drive_steps);
    std::array<double, kArm> v_before{};
    for (int i = 0; i < kArm; ++i) v_before[i] = d_->qvel[vadr_[i]];
    mj_step2(sim_, d_);
    if (!braking)
      for (int i = 0; i < kArm; ++i)
        r.max_drive_accel = std::max(r.max_drive_accel, std::abs(d_->qvel[vadr_[i]] - v_before[i]) / kDt);
  }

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
  std::array<int, kArm> input_{}, qadr_{}, vadr_{}, motor_of_dof_{};
  std::array<double, kArm> decel_{};
  double safety_factor_ = 1.0;
  std::vector<double> cycle_us_, query_us_;
};

// ---------------------------------------------------------------------------------------
// Seeded episodes.

std::array<double, kArm> sample_posture(std::mt19937_64& rng, const Limits& l, double shrink) {
  std::array<double, kArm> q{};
  for (int i = 0; i < kArm; ++i) q[i] = std::uniform_real_distribution<double>(l.lo[i] + shrink, l.hi[i] - shrink)(rng);
  return q;
}

std::vector<double> qpos_of(const mjModel* sim, const std::array<double, kArm>& q) {
  std::vector<double> qpos(static_cast<std::size_t>(sim->nq), 0.0);
  for (int i = 0; i < kArm; ++i) qpos[sim->jnt_qposadr[mj_name2id(sim, mjOBJ_JOINT, kJointNames[i])]] = q[i];
  return qpos;
}

Episode make_episode(int index, std::uint64_t seed, const mjModel* sim, Loop& loop, const Limits& l, double duration) {
  std::mt19937_64 rng(seed * 1000003ULL + static_cast<std::uint64_t>(index));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Episode e;
  e.index = index;
  e.kind = static_cast<Kind>(index % 3);
  // A start 0.1 m clear of everything that the monitor finds SAFE at rest.
  for (int tries = 0;; ++tries) {
    if (tries > 10000) fail("no clear start posture");
    e.q_start = sample_posture(rng, l, 0.1);
    if (loop.judge()(qpos_of(sim, e.q_start).data()).min() > 0.1 && loop.safe_at_rest(e.q_start)) break;
  }
  e.speed = 0.5 + 0.5 * unit(rng);
  if (e.kind == Kind::Random) {
    e.segment_s = 0.2 + 0.4 * unit(rng);
    const int segments = static_cast<int>(duration / e.segment_s) + 1;
    for (int s = 0; s < segments; ++s) {
      std::array<double, kArm> v{};
      for (int i = 0; i < kArm; ++i) v[i] = (2.0 * unit(rng) - 1.0) * kVelocityLimit[i];
      e.random_velocity.push_back(v);
    }
  } else {
    // A target posture in contact of the kind asked for, not too far to reach in time.
    for (int tries = 0;; ++tries) {
      if (tries > 100000) fail("no colliding target posture");
      std::array<double, kArm> q = sample_posture(rng, l, 0.05);
      // Pull it toward the start so that the motion is a short, fast one.
      const double pull = 0.3 + 0.7 * unit(rng);
      for (int i = 0; i < kArm; ++i) q[i] = e.q_start[i] + pull * (q[i] - e.q_start[i]);
      const Clearance c = loop.judge()(qpos_of(sim, q).data());
      const double d = e.kind == Kind::TowardEnvironment ? c.environment : c.self;
      if (d < -0.02) {
        e.q_target = q;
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
  std::string model_path = "bench/closed_loop/panda_scene.yaml";
  std::string mjcf_path = "bench/closed_loop/panda_scene.xml";
  std::string csv_path;
  std::vector<double> sensitivity = {1.0, 0.75, 0.5, 0.4, 0.3, 0.2, 0.1};
  bool episodes_set = false, duration_set = false, sensitivity_set = false;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto value = [&]() -> std::string {
      if (a + 1 >= argc) fail(arg + " needs a value");
      return argv[++a];
    };
    if (arg == "--small") small = true;
    else if (arg == "--episodes") { episodes = std::stoi(value()); episodes_set = true; }
    else if (arg == "--duration") { duration = std::stod(value()); duration_set = true; }
    else if (arg == "--seed") seed = std::stoull(value());
    else if (arg == "--model") model_path = value();
    else if (arg == "--mjcf") mjcf_path = value();
    else if (arg == "--csv") csv_path = value();
    else if (arg == "--sensitivity") { sensitivity = parse_list(value()); sensitivity_set = true; }
    else fail("unknown option " + arg);
  }
  if (small) {
    if (!episodes_set) episodes = 9;
    if (!duration_set) duration = 1.0;
    if (!sensitivity_set) sensitivity = {1.0, 0.5};
  }
  if (sensitivity.empty() || sensitivity.front() != 1.0) sensitivity.insert(sensitivity.begin(), 1.0);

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
  for (int i = 0; i < kArm; ++i) {
    const int j = mj_name2id(sim, mjOBJ_JOINT, kJointNames[i]);
    if (j < 0) fail(std::string("no joint ") + kJointNames[i] + " in " + mjcf_path);
    limits.lo[i] = sim->jnt_range[2 * j];
    limits.hi[i] = sim->jnt_range[2 * j + 1];
    const auto& b = model.inputs()[model.find_input(kJointNames[i])].braking;
    safety_factor = b.safety_factor;
    if (b.latency + 1e-12 < kDt + kActuatorLatency) fail("the model's braking latency is shorter than cycle + actuator");
    if (b.latency_acceleration + 1e-12 < kAccelLimit[i]) fail("the model's latency_acceleration is below the drive's");
  }

  Loop loop(model, sim, limits);
  {
    // The judge compares the pairs kinsweep checks, no more and no fewer (the scene's
    // frame is MuJoCo's world body).
    std::set<std::pair<std::string, std::string>> checked;
    for (const kinsweep::BodyPair& p : model.pairs()) {
      auto link = [&](int body) {
        const std::string& f = model.frames()[model.bodies()[body].frame].name;
        return f == "scene" ? std::string("world") : f;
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
    for (int i = 0; i < 300; ++i) {
      const std::array<double, kArm> q = sample_posture(rng, limits, 0.0);
      postures.push_back(qpos_of(sim, q));
      const double judged = loop.judge()(postures.back().data()).min();
      if (judged > 1e-3 && judged < kJudgeMarginM - 1e-3) {
        ++compared;
        const double ks = loop.static_distance(q);
        above = std::max(above, ks - judged);
        below = std::max(below, judged - ks);
      }
    }
    const Judge::Check c = loop.judge().self_check(postures);
    std::printf("judge against closed forms at %zu postures: %d pairs nearer than %.1f m, worst |error| %.2g m, missed %d\n",
                postures.size(), c.pairs, kJudgeMarginM, c.worst, c.missed);
    std::printf("kinsweep's static distance against the judge's at %d of them: at most %.2g m above, %.2g m below\n",
                compared, above, below);
    if (c.missed > 0 || c.worst > 1e-6) fail("the judge disagrees with the closed forms");
    if (above > 1e-4) fail("kinsweep's model misses geometry of the MuJoCo scene");
  }
  const auto t_start = std::chrono::steady_clock::now();
  std::vector<Episode> eps;
  for (int i = 0; i < episodes; ++i) eps.push_back(make_episode(i, seed, sim, loop, limits, duration));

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
      row.path += r.path_rad;
      if (r.contact && scale * safety_factor >= 1.0 - 1e-12) {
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
    int contacts = 0, stops = 0, stops_by_query = 0;
    std::vector<double> standstill_clearance;
    double min_clearance = kContactMarginM, max_drive_accel = 0.0;
    long cycles = 0, slowed = 0;
    double scale_sum = 0.0, path_scaled = 0.0, path_stop_only = 0.0;
    int max_query_cycles = 0;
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
      if (r.standstill) row.standstill_clearance.push_back(r.clearance_standstill);
      row.min_clearance = std::min(row.min_clearance, r.min_clearance);
      row.max_drive_accel = std::max(row.max_drive_accel, r.max_drive_accel);
      row.cycles += r.scaled_cycles;
      row.slowed += r.slowed_cycles;
      row.scale_sum += r.scale_sum;
      row.max_query_cycles = std::max(row.max_query_cycles, r.max_query_cycles);
      row.path_scaled += r.path_rad;
      if (r.contact && scale * safety_factor >= 1.0 - 1e-12) {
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

  std::printf("closed loop, Panda in MuJoCo %s: %d episodes of %.1f s (seed %llu), safety factor %g, latency %.0f ms "
              "(1 ms cycle + %.0f ms actuator), safety distance %.3f m\n",
              mj_versionString(), episodes, duration, static_cast<unsigned long long>(seed), safety_factor,
              1000.0 * (kDt + kActuatorLatency), 1000.0 * kActuatorLatency, model.safety_distance());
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
              "| real / configured deceleration | contacts | full stops | of them: no λ certified | standstill clearance "
              "min [mm] | smallest clearance, to 50 [mm] | mean λ | cycles slowed | path, against stop-only |\n"
              "|---|---|---|---|---|---|---|---|---|\n");
  for (const ScaledRow& row : scaled_rows) {
    const double mn = percentile(row.standstill_clearance, 0.0);
    std::printf("| %g | %d | %d | %d | %.1f | %.1f | %.3f | %.1f %% | %.2f |\n", row.scale, row.contacts, row.stops,
                row.stops_by_query, 1000.0 * mn, 1000.0 * row.min_clearance,
                row.cycles ? row.scale_sum / static_cast<double>(row.cycles) : 0.0,
                row.cycles ? 100.0 * static_cast<double>(row.slowed) / static_cast<double>(row.cycles) : 0.0,
                row.path_stop_only > 0.0 ? row.path_scaled / row.path_stop_only : 0.0);
  }
  std::printf("speed-scaling query: budget %.0f us, at most %d cycles per query; cycle and query together (wall clock): "
              "median %.1f us, p99 %.1f us, max %.1f us over %zu cycles\n",
              kScalingBudgetUs, scaled_rows.front().max_query_cycles, percentile(query_cycles_us, 0.5),
              percentile(query_cycles_us, 0.99), percentile(query_cycles_us, 1.0), query_cycles_us.size());
  const Row& nominal = rows.front();
  std::printf("drive: largest joint acceleration before the brake acts %.2f rad/s^2 (model's latency_acceleration %g), "
              "torque-limited in %d episodes\n",
              nominal.max_drive_accel, model.inputs()[model.find_input(kJointNames[0])].braking.latency_acceleration,
              nominal.drive_limited);
  const std::vector<double>& cyc = nominal_cycles_us;
  std::printf("monitor cycle (wall clock, shared machine): median %.1f us, p99 %.1f us, max %.1f us over %zu cycles\n",
              percentile(cyc, 0.5), percentile(cyc, 0.99), percentile(cyc, 1.0), cyc.size());
  std::printf("total %.1f s\n", seconds);
  mj_deleteModel(sim);
  if (failures > 0) {
    std::printf("FAIL: %d contacts with the monitor within the safety factor\n", failures);
    return 1;
  }
  const double latency_acceleration = model.inputs()[model.find_input(kJointNames[0])].braking.latency_acceleration;
  double max_drive_accel = nominal.max_drive_accel;
  for (const ScaledRow& row : scaled_rows) max_drive_accel = std::max(max_drive_accel, row.max_drive_accel);
  if (max_drive_accel > latency_acceleration * (1.0 + 1e-6)) {
    std::printf("FAIL: the drive accelerated beyond the braking model's latency acceleration\n");
    return 1;
  }
  if (contacts_without == 0 || stops_nominal == 0) {
    std::printf("FAIL: the episodes prove nothing (%d contacts without the monitor, %d stops)\n", contacts_without,
                stops_nominal);
    return 1;
  }
  return 0;
}
