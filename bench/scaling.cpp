// How the monitor cycle's cost grows with the number of bodies and with chain depth.
// Models are built with ModelBuilder; each is timed along a fixed-seed random trajectory
// (every joint in a small interval, moving). Prints tables; --json FILE writes every figure.
// bench/scaling.sh runs it and plots; docs/performance.md#scaling reads the figures.
//
//   kinsweep_scaling [--quick] [--json FILE] [--time-ms T]
//
// --quick: tiny sizes, 11 samples per row (the ctest smoke run). --time-ms: timing
// budget per row and mode (default 600); the number of samples follows from it, 11 to
// 501. Exits 1 when a broadphase verdict differs from the exact one (it may not: a pair
// left unrefined has a lower bound above the safety distance).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <time.h>

#include "kinsweep/core/error.hpp"
#include "kinsweep/geometry/primitives.hpp"
#include "kinsweep/joints/operation_registry.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/monitor/workspace.hpp"

using namespace kinsweep;

namespace {

using Clock = std::chrono::steady_clock;

double us_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Segment (0,0,0)-(0,0,length) swept by a sphere: a link of the arms and the chain.
Ssch capsule(double length, double radius) {
  return Ssch{{Vec3::Zero(), Vec3(0, 0, length)}, radius};
}

// prefix + i (appending avoids GCC 12's false -Wrestrict on "literal" + std::string).
std::string numbered(const char* prefix, int i) {
  std::string s = prefix;
  s += std::to_string(i);
  return s;
}

Isometry translation(double x, double y, double z) { return Isometry(Eigen::Translation3d(x, y, z)); }

// Arm joints turn almost a full turn: wider than π, so their revolute operations have
// capacity for 2 sub-arcs (make_operation). Chain joints stay within ±1.5 rad: one
// sub-arc, so Circ2 at most doubles a volume's points, and the sweep falls back to
// Circ1 only when doubling would pass the cap (WorkspaceOptions::max_points_per_volume).
const Interval kArmLimits{-2.9, 2.9};
const Interval kChainLimits{-1.5, 1.5};
// Far pairs must be far by more than this to be left with a bound [m].
constexpr double kSafetyDistance = 0.05;
// Pairs within this get exact distances in the third mode of the bodies series [m].
constexpr double kNearDistance = 0.25;

// A 6-joint arm (UR-like proportions) per cell of a square grid, 2.5 m apart (reach
// 1.4 m), on a pedestal, with a table in front: 8 bodies per cell. Pedestals sit on
// each arm's base frame, tables on `world`: a pedestal is adjacent to its first link
// and to `world` (not paired with them), and the tables share a frame (not paired).
Model build_cells(int cells, const std::string& op) {
  ModelBuilder b("world", numbered("cells_", cells));
  const double lengths[6] = {0.15, 0.45, 0.40, 0.15, 0.15, 0.10};
  const double radii[6] = {0.06, 0.06, 0.05, 0.04, 0.04, 0.035};
  const Vec3 axes[6] = {Vec3::UnitZ(), Vec3::UnitY(), Vec3::UnitY(), Vec3::UnitZ(), Vec3::UnitY(), Vec3::UnitZ()};
  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(cells))));
  constexpr double kSpacing = 2.5, kPedestal = 0.3;
  for (int c = 0; c < cells; ++c) {
    const std::string cell = numbered("c", c);
    const double x = kSpacing * (c % columns), y = kSpacing * (c / columns);
    b.add_joint({cell + "_mount", JointKind::Fixed, "world", cell + "_base", translation(x, y, kPedestal), Vec3::UnitZ(),
                 std::nullopt, nullptr});
    b.add_body(cell + "_pedestal", cell + "_base",
               transformed(translation(0, 0, -kPedestal / 2), box_ssch(Vec3(0.3, 0.3, kPedestal))));
    std::string parent = cell + "_base";
    for (int i = 0; i < 6; ++i) {
      const std::string joint = cell + numbered("_j", i + 1);
      const std::string link = cell + numbered("_l", i + 1);
      const Isometry X_parent_joint = i == 0 ? Isometry::Identity() : translation(0, 0, lengths[i - 1]);
      b.add_joint({joint, JointKind::Revolute, parent, link, X_parent_joint, axes[i], kArmLimits,
                   make_operation(OperationSpec{op}, axes[i], kArmLimits)});
      b.add_input(joint, InputKind::OneDof, {{joint}}, kArmLimits);
      b.add_body(link, link, capsule(lengths[i], radii[i]));
      parent = link;
    }
    b.add_body(cell + "_table", "world", transformed(translation(x + 0.8, y, 0.35), box_ssch(Vec3(0.5, 0.8, 0.05))));
  }
  b.set_safety_distance(kSafetyDistance);
  return b.build();
}

// One serial chain of `depth` revolute joints about alternating x and y axes, one
// capsule link (0.1 m) per joint.
Model build_chain(int depth, const std::string& op) {
  ModelBuilder b("world", numbered("chain_", depth));
  constexpr double kLength = 0.1, kRadius = 0.02;
  std::string parent = "world";
  for (int i = 0; i < depth; ++i) {
    const std::string joint = numbered("j", i + 1), link = numbered("l", i + 1);
    const Vec3 axis = i % 2 ? Vec3::UnitY() : Vec3::UnitX();
    const Isometry X_parent_joint = i == 0 ? Isometry::Identity() : translation(0, 0, kLength);
    b.add_joint({joint, JointKind::Revolute, parent, link, X_parent_joint, axis, kChainLimits,
                 make_operation(OperationSpec{op}, axis, kChainLimits)});
    b.add_input(joint, InputKind::OneDof, {{joint}}, kChainLimits);
    b.add_body(link, link, capsule(kLength, kRadius));
    parent = link;
  }
  b.set_safety_distance(kSafetyDistance);
  return b.build();
}

// A short fixed-seed trajectory, the states of a controller's consecutive cycles: input
// i moves in [x_i(t), x_i(t) + w_i] with x_i(0) uniform in `range(i)`, w_i uniform in
// [0.01, 0.05] rad, and x_i advancing at ω_i (uniform in ±1 rad/s) for kSteps cycles of
// 1 ms, then back (so the states repeat without a jump).
constexpr int kSteps = 100;
constexpr double kCycleS = 1e-3;

template <class Range>
std::vector<State> trajectory(const Model& model, Range range, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0), width(0.01, 0.05), rate(-1.0, 1.0);
  const std::size_t n = model.inputs().size();
  std::vector<double> x0(n), w(n), omega(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Interval r = range(i);
    x0[i] = r.lo + unit(rng) * r.width();
    w[i] = width(rng);
    omega[i] = rate(rng);
  }
  std::vector<State> states(2 * kSteps, State::null(model));
  for (int step = 0; step < 2 * kSteps; ++step) {
    const int k = step < kSteps ? step : 2 * kSteps - 1 - step;
    for (std::size_t i = 0; i < n; ++i) {
      InputState& x = states[static_cast<std::size_t>(step)].inputs[i];
      x.mode = InputState::Mode::Interval;
      const double lo = x0[i] + omega[i] * k * kCycleS;
      x.interval = {lo, lo + w[i]};
    }
  }
  return states;
}

// Each arm at work over its table: the wrist and hand 0.13-0.65 m (median 0.5 m) from it.
std::vector<State> working_trajectory(const Model& model, unsigned seed) {
  static const Interval kWork[6] = {{-0.4, 0.4}, {0.3, 0.6}, {0.8, 1.2}, {-3.0, 3.0}, {0.1, 0.6}, {-3.0, 3.0}};
  return trajectory(model, [](std::size_t input) { return kWork[input % 6]; }, seed);
}

struct Figures {
  int bodies = 0, pairs = 0, volumes = 0, samples = 0, batch = 0;
  std::size_t points = 0;      // points of the swept volumes (levels >= 1), last cycle
  std::size_t max_points = 0;  // largest swept volume, last cycle
  // [µs] per cycle, dist = total − sv. Three ways to run step 3 (CycleOptions):
  // _exact: every pair refined (the default); _broad: refine_below = safety distance
  // (the verdict alone); _near: refine_below = kNearDistance (exact distances of the
  // pairs within it, e.g. for speed scaling). refined: pairs given to GJK per cycle (mean).
  double sv = 0, dist_exact = 0, total_exact = 0;
  double dist_broad = 0, total_broad = 0, refined_broad = 0;
  double dist_near = 0, total_near = 0, refined_near = 0;
  double total_exact_wall = 0, total_broad_wall = 0;
  bool stop = false;           // any checked state STOP
  double min_distance = 0;     // smallest over the checked states
};

struct Timing {
  double sv = 0, dist = 0, total = 0;  // [µs] per cycle, thread CPU time
  double total_wall = 0;               // `total` by the wall clock
  double refined = 0;                  // pairs refined per cycle (mean)
  int samples = 0, batch = 0;
};

// CPU time of this thread [µs]: leaves out the time the thread waits while other
// processes run, which on a shared machine would dominate the wall clock of long cycles.
double thread_cpu_us() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e6 * static_cast<double>(t.tv_sec) + 1e-3 * static_cast<double>(t.tv_nsec);
}

// Medians over samples after warm-up, on a workspace that runs only `options`, through
// the trajectory as a controller would (each cycle warm-starts from the one before). A
// sample times a batch of cycles (>= 1 ms of work, so reading the clock, a system
// call, costs under 1 %): run_cycle calls (total), then steps 1-2 alone (sv) on states
// of their own, so the run_cycle calls keep consecutive states.
Timing time_cycles(const Model& model, const std::vector<State>& states, Workspace& ws, const CycleOptions& options,
                   double time_ms) {
  Timing t;
  std::size_t next_cycle = 0, next_sweep = 0;
  const auto cycle = [&] {
    const CycleResult r = run_cycle(model, states[next_cycle++ % states.size()], ws, options);
    if (r.error != StateError::None) throw Error(describe_error(model, r));
    return r;
  };
  double probe_us = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const auto t0 = Clock::now();
    cycle();
    probe_us = std::min(probe_us, us_between(t0, Clock::now()));
  }
  probe_us = std::max(probe_us, 0.05);
  t.batch = std::max(1, static_cast<int>(std::ceil(1000.0 / probe_us)));
  t.samples = std::clamp(static_cast<int>(time_ms * 1e3 / (2.0 * t.batch * probe_us)), 11, 501);
  std::vector<double> sv, dist, total, wall;
  long long refined = 0;
  for (int i = 0; i < t.samples; ++i) {
    const double c0 = thread_cpu_us();
    const auto w0 = Clock::now();
    for (int k = 0; k < t.batch; ++k) refined += cycle().pairs_converged;
    const auto w1 = Clock::now();
    const double c1 = thread_cpu_us();
    for (int k = 0; k < t.batch; ++k) {
      compute_motions(model, states[next_sweep++ % states.size()], ws, nullptr);
      sweep(model, ws);
    }
    const double c2 = thread_cpu_us();
    total.push_back((c1 - c0) / t.batch);
    sv.push_back((c2 - c1) / t.batch);
    dist.push_back(total.back() - sv.back());
    wall.push_back(us_between(w0, w1) / t.batch);
  }
  t.sv = median(sv), t.dist = median(dist), t.total = median(total), t.total_wall = median(wall);
  t.refined = static_cast<double>(refined) / (static_cast<double>(t.samples) * t.batch);
  return t;
}

// Every pair exact, then (when `broadphase`) with refine_below = safety distance and
// = kNearDistance, each on a workspace of its own. Each mode then runs every 40th state
// of the trajectory, where its verdict must be the exact one.
Figures measure(const Model& model, const std::vector<State>& states, double time_ms, bool broadphase,
                bool* verdicts_agree) {
  Figures f;
  f.bodies = static_cast<int>(model.bodies().size());
  f.pairs = static_cast<int>(model.pairs().size());
  constexpr std::size_t kCheckEvery = 40;
  std::vector<Verdict> verdicts;
  {
    Workspace ws(model);
    const Timing t = time_cycles(model, states, ws, CycleOptions{}, time_ms);
    f.sv = t.sv, f.dist_exact = t.dist, f.total_exact = t.total, f.total_exact_wall = t.total_wall;
    f.samples = t.samples, f.batch = t.batch;
    for (const BodyIndex b : indices<BodyIndex>(static_cast<std::size_t>(f.bodies)))
      for (int level = 1; level < ws.levels(b) && ws.has_volume(b, level); ++level) {  // the swept ones
        const std::size_t n = ws.volume(b, level).points.size();
        ++f.volumes;
        f.points += n;
        f.max_points = std::max(f.max_points, n);
      }
    f.min_distance = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < states.size(); i += kCheckEvery) {
      const CycleResult r = run_cycle(model, states[i], ws);
      verdicts.push_back(r.verdict);
      f.stop = f.stop || r.verdict == Verdict::Stop;
      f.min_distance = std::min(f.min_distance, r.min_distance);
    }
  }
  if (!broadphase) return f;
  for (const bool near : {false, true}) {
    CycleOptions options;
    options.refine_below = near ? kNearDistance : model.safety_distance();
    Workspace ws(model);
    const Timing t = time_cycles(model, states, ws, options, time_ms);
    if (near) {
      f.dist_near = t.dist, f.total_near = t.total, f.refined_near = t.refined;
    } else {
      f.sv = t.sv, f.dist_broad = t.dist, f.total_broad = t.total, f.refined_broad = t.refined;
      f.total_broad_wall = t.total_wall;
    }
    for (std::size_t i = 0; i < states.size(); i += kCheckEvery)
      if (run_cycle(model, states[i], ws, options).verdict != verdicts[i / kCheckEvery]) *verdicts_agree = false;
  }
  return f;
}

void print_json_figures(std::FILE* out, const Figures& f) {
  std::fprintf(out,
               "\"bodies\": %d, \"pairs\": %d, \"volumes\": %d, \"points\": %zu, \"max_points_per_volume\": %zu, "
               "\"sv_us\": %.2f, \"dist_us\": %.2f, \"total_us\": %.2f, "
               "\"dist_broadphase_us\": %.2f, \"total_broadphase_us\": %.2f, \"pairs_refined_broadphase\": %.2f, "
               "\"dist_near_us\": %.2f, \"total_near_us\": %.2f, \"pairs_refined_near\": %.2f, "
               "\"total_wall_us\": %.2f, \"total_broadphase_wall_us\": %.2f, \"samples\": %d, \"batch\": %d, "
               "\"verdict\": \"%s\", \"min_distance\": %.6g",
               f.bodies, f.pairs, f.volumes, f.points, f.max_points, f.sv, f.dist_exact, f.total_exact, f.dist_broad,
               f.total_broad, f.refined_broad, f.dist_near, f.total_near, f.refined_near, f.total_exact_wall,
               f.total_broad_wall, f.samples, f.batch, f.stop ? "STOP" : "SAFE",
               std::isfinite(f.min_distance) ? f.min_distance : -1.0);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  const char* json_path = nullptr;
  double time_ms = 600;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) {
      quick = true;
    } else if (!std::strcmp(argv[i], "--json") && i + 1 < argc) {
      json_path = argv[++i];
    } else if (!std::strcmp(argv[i], "--time-ms") && i + 1 < argc) {
      time_ms = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: %s [--quick] [--json FILE] [--time-ms T]\n", argv[0]);
      return 2;
    }
  }
  if (quick) time_ms = std::min(time_ms, 20.0);
  const std::vector<int> body_counts = quick ? std::vector<int>{8, 16, 32} : std::vector<int>{8, 16, 32, 64, 128, 256, 512, 1000};
  const std::vector<int> depths = quick ? std::vector<int>{1, 2, 4, 8} : std::vector<int>{1, 2, 4, 8, 16, 32, 64, 100};
  const char* arm_op = "circ2";
  bool agree = true;

  try {
    std::vector<Figures> cells;
    std::printf("kinsweep scaling: medians per cycle [us of thread CPU time], safety distance %.2f m, at most 64 points per volume\n\n",
                kSafetyDistance);
    std::printf("Bodies: cells of one 6-joint arm (%s) at work over a table + pedestal, 8 bodies each, 2.5 m apart\n", arm_op);
    std::printf("%6s %8s %8s %9s %10s %10s %9s %9s %7s %9s %9s %7s %7s\n", "bodies", "pairs", "points", "sv", "dist",
                "total", "dist_bp", "total_bp", "gjk_bp", "dist_nr", "total_nr", "gjk_nr", "samples");
    for (int n : body_counts) {
      const Model m = build_cells(n / 8, arm_op);
      const Figures f = measure(m, working_trajectory(m, 1000 + n), time_ms, true, &agree);
      cells.push_back(f);
      std::printf("%6d %8d %8zu %9.1f %10.1f %10.1f %9.1f %9.1f %7.1f %9.1f %9.1f %7.1f %7d\n", f.bodies, f.pairs,
                  f.points, f.sv, f.dist_exact, f.total_exact, f.dist_broad, f.total_broad, f.refined_broad, f.dist_near,
                  f.total_near, f.refined_near, f.samples);
    }
    std::printf("(dist = total - sv. dist, total: every pair exact; _bp: refine_below = safety distance; _nr: refine_below\n"
                " = %.2f m; gjk: pairs refined by GJK per cycle, mean)\n\n", kNearDistance);

    struct DepthRow {
      std::string op;
      int depth;
      Figures f;
    };
    std::vector<DepthRow> chain;
    std::printf("Depth: one serial chain, one capsule link per revolute joint, every pair exact\n");
    std::printf("%6s %6s %8s %8s %8s %8s %10s %10s %10s %7s\n", "op", "depth", "pairs", "volumes", "max_pts", "points",
                "sv", "dist", "total", "samples");
    for (const char* op : {"circ1", "circ2"})
      for (int d : depths) {
        const Model m = build_chain(d, op);
        const auto states = trajectory(m, [](std::size_t) { return Interval{-0.4, 0.4}; }, 2000 + d);
        const Figures f = measure(m, states, time_ms, false, &agree);
        chain.push_back({op, d, f});
        std::printf("%6s %6d %8d %8d %8zu %8zu %10.1f %10.1f %10.1f %7d\n", op, d, f.pairs, f.volumes, f.max_points,
                    f.points, f.sv, f.dist_exact, f.total_exact, f.samples);
      }

    if (json_path) {
      std::FILE* out = std::fopen(json_path, "w");
      if (!out) throw Error(std::string("cannot write --json file '") + json_path + "'");
      std::fprintf(out,
                   "{\"quick\": %s, \"safety_distance\": %g, \"near_distance\": %g, \"max_points_per_volume\": %zu, "
                   "\"arm_op\": \"%s\", \"clock\": \"thread_cpu\",\n",
                   quick ? "true" : "false", kSafetyDistance, kNearDistance, WorkspaceOptions{}.max_points_per_volume, arm_op);
      std::fprintf(out, " \"bodies\": [\n");
      for (std::size_t i = 0; i < cells.size(); ++i) {
        std::fprintf(out, "  {\"arms\": %d, ", cells[i].bodies / 8);
        print_json_figures(out, cells[i]);
        std::fprintf(out, "}%s\n", i + 1 < cells.size() ? "," : "");
      }
      std::fprintf(out, " ],\n \"depth\": [\n");
      for (std::size_t i = 0; i < chain.size(); ++i) {
        std::fprintf(out, "  {\"op\": \"%s\", \"depth\": %d, ", chain[i].op.c_str(), chain[i].depth);
        print_json_figures(out, chain[i].f);
        std::fprintf(out, "}%s\n", i + 1 < chain.size() ? "," : "");
      }
      std::fprintf(out, " ]}\n");
      std::fclose(out);
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  if (!agree) {
    std::fprintf(stderr, "error: a broadphase verdict differs from the exact verdict\n");
    return 1;
  }
  return 0;
}
