// `kinsweep demo`: a scripted motion of the bundled Justin-class model. The platform
// drives towards the table while both arms swing; every step is one monitor cycle
// with intervals from position, velocity and the braking model.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "common.hpp"
#include "registry.hpp"
#include "kinsweep/core/error.hpp"

namespace kinsweep::cli {
namespace {

struct Swing {
  const char* joint;
  double centre, amplitude, frequency;  // rad, rad, Hz
};

// Both arms swing in front of the chest with bent elbows; the torso nods slightly.
constexpr Swing kSwings[] = {
    {"torso_j2", 0.0, 0.03, 0.25},       {"left_arm_j1", 0.2, 0.08, 0.4},   {"left_arm_j3", -1.3, 0.1, 0.5},
    {"right_arm_j1", -0.2, 0.08, 0.35}, {"right_arm_j3", -1.3, 0.1, 0.45}, {"neck_j1", 0.0, 0.3, 0.2},
};

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
}

}  // namespace

int run_demo(const ModelOptions& options, int steps, int every) {
  const Model model = load(options);
  Workspace ws(model);
  State state = State::null(model);
  const double dt = 0.02;            // 50 Hz script; the monitor itself would run at 1 kHz
  const double v_platform = -0.3;    // m/s: reversing towards the wall (-x)
  const double x0 = -0.3;            // start clear of the table
  const auto vehicle = model.find_input("vehicle");

  std::printf("kinsweep demo: model '%s', %zu bodies, %zu checked pairs, %zu joints\n", model.name().c_str(),
              model.bodies().size(), model.pairs().size(), model.joints().size());
  std::printf("the platform reverses at %.2f m/s towards the wall while both arms swing; safety distance %.3f m\n\n",
              -v_platform, model.safety_distance());
  std::printf("%5s %7s %8s  %-36s %10s %8s %9s\n", "step", "t [s]", "x [m]", "nearest pair", "dist [m]", "verdict",
              "cycle us");

  std::vector<double> times;
  times.reserve(static_cast<std::size_t>(steps));
  int first_stop = -1;
  CycleResult last;
  for (int step = 0; step < steps; ++step) {
    const double t = step * dt;
    for (const Swing& s : kSwings) {
      const auto i = model.find_input(s.joint);
      if (i < 0) continue;
      const double w = 2 * M_PI * s.frequency;
      InputState& in = state.inputs[static_cast<std::size_t>(i)];
      in.mode = InputState::Mode::PositionVelocity;
      in.position = s.centre + s.amplitude * std::sin(w * t);
      in.velocity = s.amplitude * w * std::cos(w * t);
    }
    if (vehicle >= 0) {
      InputState& in = state.inputs[static_cast<std::size_t>(vehicle)];
      in.mode = InputState::Mode::Pose;
      in.xyz = Vec3(x0 + v_platform * t, 0.0, 0.0);
      in.rpy = Vec3(0.0, 0.0, 0.05 * std::sin(0.5 * t));
      in.position_error = 0.02;
      in.angle_error = 0.01;
      in.from_velocity = true;
      in.linear_velocity = v_platform;
      in.angular_velocity = 0.025 * std::cos(0.5 * t);
    }
    const auto t0 = std::chrono::steady_clock::now();
    last = run_cycle(model, state, ws);
    times.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    if (last.error != StateError::None) throw Error(describe_error(model, last));
    const bool stop = last.verdict == Verdict::Stop;
    if (stop && first_stop < 0) first_stop = step;
    if (step % every == 0 || stop) {
      std::string pair = "-";
      if (last.closest_pair >= 0) {
        const BodyPair& p = model.pairs()[static_cast<std::size_t>(last.closest_pair)];
        pair = model.bodies()[p.a].name + " / " + model.bodies()[p.b].name;
      }
      std::printf("%5d %7.2f %8.3f  %-36s %10.4f %8s %9.1f\n", step, t, x0 + v_platform * t, pair.c_str(),
                  last.min_distance, stop ? "STOP" : "safe", times.back());
    }
    if (stop) break;  // the robot brakes here; the script ends
  }
  std::printf("\nnearest pairs at the last cycle:\n");
  print_pair_table(model, ws, 8);
  std::printf("\n%zu cycles, cycle time median %.1f us, p99 %.1f us, max %.1f us\n", times.size(),
              percentile(times, 0.5), percentile(times, 0.99), *std::max_element(times.begin(), times.end()));
  if (first_stop >= 0)
    std::printf("verdict: STOP at step %d (t = %.2f s): a swept volume reached the safety distance\n", first_stop,
                first_stop * dt);
  else
    std::printf("verdict: SAFE throughout\n");
  return kSafe;
}

namespace {

struct DemoCommand {
  ModelOptions model;
  int steps = 250, every = 10;
};

const RegisterCommand registration{[](CLI::App& app) {
  auto command = std::make_shared<DemoCommand>();
  CLI::App* sub = app.add_subcommand("demo", "Run a scripted motion of the bundled Justin-class model, one monitor cycle per step");
  add_model_options(*sub, command->model, false);
  sub->add_option("--steps", command->steps, "Number of cycles")->check(CLI::PositiveNumber);
  sub->add_option("--every", command->every, "Print a row every N cycles")->check(CLI::PositiveNumber);
  return std::pair<CLI::App*, CommandRunner>{sub, [command] {
    ModelOptions o = command->model;
    if (o.model.empty()) o.model = bundled_model_path();
    return run_demo(o, command->steps, command->every);
  }};
}};

}  // namespace

}  // namespace kinsweep::cli
