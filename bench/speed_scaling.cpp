// Cost of the speed-scaling query (docs/speed-scaling.md) on the Fig. 8 model: the
// justin_like model with its braking settings, in the Fig. 8 posture (interval midpoints
// of bench/justin_like_state.json), every joint moving towards its Fig. 8 interval's
// upper end at m times the speed whose braking reach is that interval's width, and the
// base driving at m·(0.1 m/s, 0.05 rad/s). For each m: the full cycle's verdict, the λ
// found, the cycles it took and the query's cost, cold (no warm start) and warm (the
// same query again, the steady state of a slowly changing scene), with every pair exact
// with the verdict cycle (exact distances only below the safety distance), and with the
// verdict cycle ending at the first pair that settles a STOP (CycleOptions::verdict_only);
// each with the ramp (SpeedScalingOptions::ramp, the default: after λ = 1 the pairs a
// larger λ certified are not checked again) and with a full cycle for every λ.
//
//   kinsweep_speed_scaling [--reps N] [--pair-checks N]     (run from the source tree)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinsweep/core/error.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/monitor/speed_scaling.hpp"

using namespace kinsweep;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The speed whose braking reach (latency, then deceleration / safety factor) is `width`.
double speed_for_reach(double width, const JointBraking& b) {
  const double a = b.deceleration / b.safety_factor;
  return a * (-b.latency + std::sqrt(b.latency * b.latency + 2.0 * width / a));  // v·L + v²/(2a) = width
}

State fig8_state(const Model& model, const nlohmann::json& doc, double m) {
  State s = State::null(model);
  for (const auto& [name, value] : doc["joints"].items()) {
    const auto i = model.find_input(name);
    if (i < 0) throw Error("fig8 state: unknown joint '" + name + "'");
    const Input& input = model.inputs()[static_cast<std::size_t>(i)];
    InputState& in = s.inputs[static_cast<std::size_t>(i)];
    if (input.kind == InputKind::OneDof) {
      const double lo = value["interval"][0], hi = value["interval"][1];
      in.mode = InputState::Mode::PositionVelocity;
      in.position = 0.5 * (lo + hi);
      in.velocity = m * speed_for_reach(hi - lo, input.braking);
    } else {
      in.mode = InputState::Mode::Pose;
      in.xyz = Vec3(value["pose"][0], value["pose"][1], 0.0);
      in.rpy = Vec3(0.0, 0.0, value["pose"][2]);
      in.position_error = value["position_error"];
      in.angle_error = value["angle_error"];
      in.from_velocity = true;
      in.linear_velocity = 0.1 * m;
      in.angular_velocity = 0.05 * m;
    }
  }
  return s;
}

struct Figures {
  double scale = 0.0;
  int cycles = 0;           // of the last query
  int full_cycles = 0, pair_checks = 0;  // of the last query
  int max_cycles_seen = 0;
  double median_us = 0.0, max_us = 0.0;
};

Figures measure(const Model& model, const State& state, Workspace& ws, const SpeedScalingOptions& o, bool warm,
                int reps) {
  SpeedScalingWorkspace sws(model);
  speed_scale(model, state, ws, sws, o);  // warms caches (and the warm start)
  std::vector<double> us;
  Figures f;
  for (int k = 0; k < reps; ++k) {
    if (!warm) sws.reset();
    const auto t0 = std::chrono::steady_clock::now();
    const SpeedScalingResult r = speed_scale(model, state, ws, sws, o);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    f.scale = r.verdict == Verdict::Safe ? r.scale : -1.0;
    f.cycles = r.cycles;
    f.full_cycles = r.full_cycles;
    f.pair_checks = r.pair_checks;
    f.max_cycles_seen = std::max(f.max_cycles_seen, r.cycles);
  }
  f.median_us = median(us);
  f.max_us = *std::max_element(us.begin(), us.end());
  return f;
}

}  // namespace

// The query's cycles: every pair exact; the verdict cycle (exact only below the safety
// distance); and the verdict cycle that also ends at the first pair settling a STOP
// (SpeedScalingOptions::verdict_only, the query's default; the other two rows turn it off).
enum class CycleKind { Exact, Verdict, VerdictOnly };
const char* name(CycleKind k) { return k == CycleKind::Exact ? "exact" : k == CycleKind::Verdict ? "verdict" : "v-only"; }
int pair_checks = SpeedScalingOptions{}.pair_checks;
SpeedScalingOptions query_options(const Model& model, CycleKind kind, bool ramp) {
  SpeedScalingOptions o;
  o.ramp = ramp;
  o.pair_checks = pair_checks;
  if (kind != CycleKind::Exact) o.cycle.refine_below = model.safety_distance();
  o.verdict_only = kind == CycleKind::VerdictOnly;
  return o;
}

int main(int argc, char** argv) {
  int reps = 200;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--reps" && i + 1 < argc) reps = std::max(1, std::atoi(argv[++i]));
    else if (std::string(argv[i]) == "--pair-checks" && i + 1 < argc) pair_checks = std::atoi(argv[++i]);
  try {
    const Model model = load_model("models/justin_like/justin_like.yaml");
    std::ifstream in("bench/justin_like_state.json");
    if (!in) throw Error("bench/justin_like_state.json: cannot open (run from the source tree)");
    const nlohmann::json doc = nlohmann::json::parse(in);
    Workspace ws(model);
    // Median time of one plain cycle at m = 1, the unit the query's cost is counted in.
    {
      const State s = fig8_state(model, doc, 1.0);
      std::vector<double> us;
      for (int k = 0; k < reps + 10; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        run_cycle(model, s, ws);
        if (k >= 10) us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      }
      std::printf("justin_like (%zu pairs, safety distance %.3f m): one cycle, every pair exact: median %.1f us\n\n",
                  model.pairs().size(), model.safety_distance(), median(us));
    }
    std::printf("speed scaling, defaults (max_cycles %d, tolerance 1/%g), pair checks up to %d, %d queries per row; "
                "lambda -1: STOP\n",
                SpeedScalingOptions{}.max_cycles, 1.0 / SpeedScalingOptions{}.tolerance, pair_checks, reps);
    std::printf("%5s %-8s %-5s %6s | %-4s %7s %6s %9s %10s %10s | %-4s %7s %6s %9s %10s %10s\n", "m", "cycles", "ramp",
                "full", "cold", "lambda", "cyc", "full/pair", "median us", "max us", "warm", "lambda", "cyc", "full/pair",
                "median us", "max us");
    for (const double m : {0.5, 1.0, 2.0, 4.0, 8.0, 32.0}) {
      const State state = fig8_state(model, doc, m);
      const bool full_safe = run_cycle(model, state, ws).verdict == Verdict::Safe;
      for (const CycleKind kind : {CycleKind::Exact, CycleKind::Verdict, CycleKind::VerdictOnly})
        for (const bool ramp : {true, false}) {
          const SpeedScalingOptions o = query_options(model, kind, ramp);
          const Figures cold = measure(model, state, ws, o, false, reps), warm = measure(model, state, ws, o, true, reps);
          std::printf("%5g %-8s %-5s %6s | %-4s %7.4f %6d %4d/%-4d %10.1f %10.1f | %-4s %7.4f %6d %4d/%-4d %10.1f %10.1f\n",
                      m, name(kind), ramp ? "yes" : "no", full_safe ? "SAFE" : "STOP", "", cold.scale,
                      cold.max_cycles_seen, cold.full_cycles, cold.pair_checks, cold.median_us, cold.max_us, "",
                      warm.scale, warm.cycles, warm.full_cycles, warm.pair_checks, warm.median_us, warm.max_us);
        }
    }
    // The worst case in cycles: nothing certified, not even λ = 0 (a safety distance of 1 m
    // stops every posture of the room), so the search runs to max_cycles.
    LoadOptions far;
    far.safety_distance = 1.0;
    std::vector<std::string> warnings;  // rigid pairs within 1 m: expected, not printed
    far.warnings = &warnings;
    const Model stop_model = load_model("models/justin_like/justin_like.yaml", far);
    Workspace stop_ws(stop_model);
    const State state = fig8_state(stop_model, doc, 1.0);
    for (const CycleKind kind : {CycleKind::Exact, CycleKind::Verdict, CycleKind::VerdictOnly})
      for (const bool ramp : {true, false}) {
        const SpeedScalingOptions o = query_options(stop_model, kind, ramp);
        const Figures cold = measure(stop_model, state, stop_ws, o, false, reps);
        std::printf("%5s %-8s %-5s %6s | %-4s %7.4f %6d %4d/%-4d %10.1f %10.1f |  (safety distance 1 m: nothing certified)\n",
                    "1", name(kind), ramp ? "yes" : "no", "STOP", "", cold.scale, cold.max_cycles_seen,
                    cold.full_cycles, cold.pair_checks, cold.median_us, cold.max_us);
      }
  } catch (const Error& e) {
    std::fprintf(stderr, "kinsweep_speed_scaling: %s\n", e.what());
    return 2;
  }
  return 0;
}
