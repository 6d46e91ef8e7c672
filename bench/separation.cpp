// Speed and separation monitoring (ISO/TS 15066, clause 5.5.4) beside the swept-volume
// check, at the same guarantees: how close a person may stand while the robot keeps
// moving. docs/iso-ts-15066.md explains the comparison and reads these figures.
//
//   kinsweep_separation [MODEL.yaml] [--json FILE]
//
// The person is a capsule (radius 0.2 m, 0 to 1.8 m high) whose speed is bounded by
// v_h = 1.6 m/s (ISO 13855, walking), seen by a sensor with a latency of t_sensor. For
// each scenario (joints braking from a velocity) and each bearing around the robot, the
// person walks in along the bearing until the swept-volume check says STOP: the robot's
// swept volume until standstill against the person grown by v_h·(t_sensor + T_stop).
// The separation at that point (from the robot's current geometry) is what the check
// needs; the standard's protective separation distance S_p is what SSM needs:
//   S_p = v_h·(T_r + T_s) + v_r·T_r + S_s + C + Z_d + Z_r,
// T_r = t_sensor + the robot's latency, T_s its braking time, v_r the fastest robot
// point's speed, S_s the largest distance a robot point travels while braking (both
// sampled from the braking motion, so S_p is if anything understated), C = 0 (the
// whole person is sensed) and Z_d + Z_r = the model's safety distance.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/sensing/tracked_object.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/monitor/workspace.hpp"

using namespace kinsweep;

namespace {

constexpr double kHumanSpeed = 1.6;   // m/s, ISO 13855 walking
constexpr double kSensorLatency = 0.05;  // s, from exposure to a published snapshot
constexpr double kPersonRadius = 0.2, kPersonHeight = 1.8;

struct Scenario {
  std::string name;
  std::vector<std::pair<std::string, double>> velocities;  // input -> rad/s
};

// The Fig. 8 posture (interval midpoints of bench/justin_like_state.json), base at rest.
const std::vector<std::pair<std::string, double>> kPosture = {
    {"torso_j1", 0.015},      {"torso_j2", 0.165},      {"torso_j3", -0.085},     {"torso_j4", 0.065},
    {"left_arm_j1", 0.47},    {"left_arm_j2", 0.27},    {"left_arm_j3", 1.17},    {"left_arm_j4", 0.17},
    {"left_arm_j5", -0.63},   {"left_arm_j6", 0.03},    {"left_arm_j7", 0.03},    {"right_arm_j1", -0.47},
    {"right_arm_j2", -0.27},  {"right_arm_j3", -1.17},  {"right_arm_j4", -0.17},  {"right_arm_j5", 0.63},
    {"right_arm_j6", 0.03},   {"right_arm_j7", 0.03}};

// Every moving body's volume in the root frame under `state`.
struct Volumes {
  std::vector<int> bodies;
  std::vector<std::vector<Vec3>> points;
  std::vector<double> radius;
};

Volumes root_volumes(const Model& model, const State& state, Workspace& ws) {
  InputIndex error_input;
  require(compute_motions(model, state, ws, &error_input) == StateError::None, "separation: invalid state");
  sweep(model, ws);
  Volumes v;
  for (const BodyIndex b : indices<BodyIndex>(model.bodies().size())) {
    if (!model.moves_in_root(b)) continue;
    const SschView s = ws.volume(b, ws.levels(b) - 1);
    v.bodies.push_back(b);
    v.points.emplace_back(s.points.begin(), s.points.end());
    v.radius.push_back(s.radius);
  }
  return v;
}

// The state with every input of the posture at `q + lambda·d` and no motion.
State at_rest(const Model& model, const std::vector<double>& q) {
  State s = State::null(model);
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (model.inputs()[i].kind != InputKind::OneDof) continue;
    s.inputs[i].mode = InputState::Mode::Interval;
    s.inputs[i].interval = {q[i], q[i]};
  }
  return s;
}

double distance_to(const Volumes& v, SschView other) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < v.bodies.size(); ++k)
    best = std::min(best, ssch_distance(SschView{v.points[k], v.radius[k]}, other).distance);
  return best;
}

// Largest displacement of any robot volume point towards `u` between two configurations
// of equal point structure (zero-width intervals keep one point per shape point): the
// standard's speeds and distances are directed towards the person.
double max_displacement(const Volumes& a, const Volumes& b, const Vec3& u) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.bodies.size(); ++k) {
    if (a.points[k].size() != b.points[k].size()) continue;
    for (std::size_t i = 0; i < a.points[k].size(); ++i) d = std::max(d, (b.points[k][i] - a.points[k][i]).dot(u));
  }
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  std::string model_path = "models/justin_like/justin_like.yaml", json_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json" && i + 1 < argc) json_path = argv[++i];
    else model_path = a;
  }
  try {
    const Model model = load_model(model_path);
    WorkspaceOptions wo;
    wo.volumes = VolumeSet::Every;
    Workspace ws(model, wo);
    const std::vector<Scenario> scenarios = {
        {"right shoulder swings (right_arm_j1 1.0 rad/s)", {{"right_arm_j1", 1.0}}},
        {"both arms reach (j1, j2, j4 at 0.8 rad/s)",
         {{"left_arm_j1", 0.8}, {"left_arm_j2", 0.8}, {"left_arm_j4", 0.8},
          {"right_arm_j1", -0.8}, {"right_arm_j2", -0.8}, {"right_arm_j4", -0.8}}},
        {"torso turns (torso_j1 0.6 rad/s)", {{"torso_j1", 0.6}}},
    };
    nlohmann::json out = nlohmann::json::array();
    const double safety = model.safety_distance();
    std::printf("%-48s %6s %6s %6s | %6s %6s %6s | %6s %6s %6s\n", "scenario", "T_stop", "v_r", "S_s", "S_p", "S_p",
                "sep", "gain", "", "");
    std::printf("%-48s %6s %6s %6s | %6s %6s %6s | %6s %6s %6s\n", "", "s", "max", "max", "any", "dir.med", "med", "min",
                "med", "max");
    for (const Scenario& sc : scenarios) {
      std::vector<double> q(model.inputs().size(), 0.0), v(model.inputs().size(), 0.0);
      for (const auto& [name, x] : kPosture) q[static_cast<std::size_t>(model.find_input(name))] = x;
      for (const auto& [name, x] : sc.velocities) v[static_cast<std::size_t>(model.find_input(name))] = x;

      // The braking state, and what the standard needs from it: the stop time and the
      // distances from sampled braking motions (latency at full speed, then deceleration).
      State braking = State::null(model);
      double t_stop = 0.0, latency = 0.0;
      std::vector<double> travel(q.size(), 0.0);
      for (std::size_t i = 0; i < q.size(); ++i) {
        const Input& in = model.inputs()[i];
        if (in.kind != InputKind::OneDof) continue;
        braking.inputs[i].mode = InputState::Mode::PositionVelocity;
        braking.inputs[i].position = q[i];
        braking.inputs[i].velocity = v[i];
        const JointBraking& b = in.braking;
        const double a = b.deceleration / b.safety_factor, u = std::abs(v[i]) + b.velocity_uncertainty;
        latency = std::max(latency, b.latency);
        if (v[i] != 0.0) t_stop = std::max(t_stop, b.latency + u / a);
        travel[i] = (v[i] >= 0 ? 1.0 : -1.0) * (u * b.latency + u * u / (2.0 * a));
      }
      const Volumes now = root_volumes(model, at_rest(model, q), ws);
      const Volumes swept = root_volumes(model, braking, ws);
      std::vector<double> qh = q;
      const double h = 1e-5;
      for (std::size_t i = 0; i < q.size(); ++i) qh[i] += h * v[i];
      const Volumes ahead = root_volumes(model, at_rest(model, qh), ws);
      std::vector<Volumes> braked;
      for (int k = 1; k <= 20; ++k) {
        std::vector<double> qk = q;
        for (std::size_t i = 0; i < q.size(); ++i) qk[i] += travel[i] * k / 20.0;
        braked.push_back(root_volumes(model, at_rest(model, qk), ws));
      }
      const double t_r = kSensorLatency + latency, t_s = t_stop - latency;

      // The person walks in along each bearing until the swept check stops the robot.
      TrackedObject person;
      person.name = "person";
      person.velocity_error = kHumanSpeed;
      std::vector<Vec3> person_swept(2);
      std::vector<double> separations, protective, gains;
      double v_r_max = 0.0, s_s_max = 0.0;
      nlohmann::json bearings = nlohmann::json::array();
      for (int deg = 0; deg < 360; deg += 15) {
        const double th = deg * M_PI / 180.0;
        // The robot's speed and stopping distance towards a person on this bearing.
        const Vec3 u(std::cos(th), std::sin(th), 0.0);
        const double v_r = max_displacement(now, ahead, u) / h;
        double s_s = 0.0;
        for (const Volumes& b : braked) s_s = std::max(s_s, max_displacement(now, b, u));
        const double s_p = kHumanSpeed * (t_r + t_s) + v_r * t_r + s_s + safety;
        v_r_max = std::max(v_r_max, v_r);
        s_s_max = std::max(s_s_max, s_s);
        double stop_rho = 0.0;
        for (double rho = 3.0; rho >= 0.0; rho -= 0.005) {
          const Vec3 c(rho * std::cos(th), rho * std::sin(th), 0.0);
          person.shape = Ssch{{c, c + Vec3(0, 0, kPersonHeight)}, kPersonRadius};
          const SschView grown = sweep_tracked(person, kSensorLatency, t_stop, person_swept);
          if (distance_to(swept, grown) <= safety) {
            stop_rho = rho + 0.005;  // the last position that was still safe
            break;
          }
        }
        const Vec3 c(stop_rho * std::cos(th), stop_rho * std::sin(th), 0.0);
        const Ssch at_stop{{c, c + Vec3(0, 0, kPersonHeight)}, kPersonRadius};
        const double sep = distance_to(now, at_stop.view());
        separations.push_back(sep);
        protective.push_back(s_p);
        gains.push_back(s_p - sep);
        bearings.push_back({{"bearing_deg", deg}, {"rho", stop_rho}, {"separation", sep}, {"v_r", v_r}, {"S_s", s_s},
                            {"S_p", s_p}});
      }
      const auto med = [](std::vector<double> x) {
        std::sort(x.begin(), x.end());
        return x[x.size() / 2];
      };
      const auto [gmin, gmax] = std::minmax_element(gains.begin(), gains.end());
      // Common practice: the robot's largest speed and stopping distance in any direction.
      const double s_p_any = kHumanSpeed * (t_r + t_s) + v_r_max * t_r + s_s_max + safety;
      std::printf("%-48s %6.3f %6.3f %6.3f | %6.3f %6.3f %6.3f | %6.3f %6.3f %6.3f\n", sc.name.c_str(), t_stop, v_r_max,
                  s_s_max, s_p_any, med(protective), med(separations), *gmin, med(gains), *gmax);
      out.push_back({{"scenario", sc.name}, {"T_stop", t_stop}, {"T_r", t_r}, {"T_s", t_s}, {"v_r_max", v_r_max},
                     {"S_s_max", s_s_max}, {"S_p_undirected", s_p_any}, {"S_p_median", med(protective)}, {"separation_median", med(separations)},
                     {"gain_min", *gmin}, {"gain_median", med(gains)}, {"gain_max", *gmax}, {"bearings", bearings}});
    }
    std::printf("Over 24 bearings: S_p, ISO/TS 15066's protective separation distance, with the robot's largest\n"
                "speed and stopping distance (any) or with both directed towards the person (dir.); sep, the\n"
                "separation at which the swept-volume check first stops; gain = directed S_p - sep per bearing.\n"
                "v_h = %.1f m/s, t_sensor = %.3f s, person radius %.2f m. Distances in m, speeds in m/s.\n",
                kHumanSpeed, kSensorLatency, kPersonRadius);
    if (!json_path.empty()) std::ofstream(json_path) << out.dump(1) << "\n";
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kinsweep_separation: %s\n", e.what());
    return 2;
  }
  return 0;
}
