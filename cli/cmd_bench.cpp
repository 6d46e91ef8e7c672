// `kinsweep bench BENCH.json`: the rows of the paper's Fig. 8 (swept-volume, distance
// and cycle times, flops of the swept-volume step) and the exact SSCH distance beside
// Bullet and FCL on the benchmark's own pairs. Method and figures: docs/performance.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "baselines/bullet_distance.hpp"
#include "baselines/fcl_distance.hpp"
#ifdef KINSWEEP_BENCH_CLOUD
#include "bench_cloud.hpp"
#endif
#include "bench_stats.hpp"
#include "common.hpp"
#include "registry.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/simd/point_kernels.hpp"

namespace kinsweep::cli {
namespace {

using json = nlohmann::json;
using bench_stats::Clock;
using bench_stats::median;
using bench_stats::percentile;
using bench_stats::round_to;
using bench_stats::us_between;
namespace fs = std::filesystem;
using bench::bullet_available;
using bench::BulletSschDistance;
using bench::fcl_available;
using bench::FclSschDistance;

json read_json(const fs::path& path) {
  std::ifstream in(path);
  require(in.good(), path.string() + ": cannot open");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw Error(path.string() + ": invalid JSON: " + e.what());
  }
}

// "vehicle_op": "vehicle_circ:2" or {"type": "vehicle_circ", "L": 2}.
std::string vehicle_op_spec(const json& v, const std::string& where) {
  if (v.is_string()) return v.get<std::string>();
  require(v.is_object() && v.contains("type") && v["type"].is_string(),
          where + ": 'vehicle_op' must be a string or {\"type\": ..., \"L\": ...}");
  std::string spec = v["type"].get<std::string>();
  if (v.contains("L")) {
    require(v["L"].is_number_integer(), where + ": 'vehicle_op.L' must be an integer");
    spec += ":" + std::to_string(v["L"].get<int>());
  }
  return spec;
}

struct Row {
  std::string name;
  int circ1 = 0, circ2 = 0, circn = 0, vehicle = 0;
  std::size_t bodies = 0, pairs = 0;
  double sv_us = 0, dist_us = 0, dist_cold_us = 0, total_us = 0, p99_us = 0;
  SweepFlops flops, flops_uncapped;
  bool stop = false;
  double min_distance = 0.0;
  int stop_pairs = 0;  // pairs at or below the safety distance in the last cycle
  // Lifted pairs (docs/realtime.md#lifted-pairs), all exact, against the same pairs checked
  // in their common frame: count, mean distance each way, pairs the lifted check finds nearer.
  int lifted = 0, lifted_nearer = 0;
  double lifted_mean = 0, forward_mean = 0, lifted_worst = 0;
  std::string lifted_worst_pair;
  // The verdict cycle: exact distances only for pairs the broadphase cannot clear of the
  // safety distance (CycleOptions::refine_below); the same verdict, certified bounds elsewhere.
  double verdict_dist_us = 0, verdict_total_us = 0, verdict_p99_us = 0;
  int verdict_exact = 0, verdict_bounded = 0;
  bool verdict_stop = false;
  // The SIMD kernels (simd/point_kernels.hpp): the verdict and the all-exact cycle on the
  // best target and on the scalar path, interleaved cycle by cycle in one run.
  std::string simd_target;
  double simd_verdict_us = 0, scalar_verdict_us = 0, simd_exact_us = 0, scalar_exact_us = 0;
  // --budget-us B: cycles whose exact distances stop when B is spent.
  double budget_us = 0, budget_dist_median_us = 0, budget_dist_p999_us = 0, budget_total_p999_us = 0, budget_dist_max_us = 0;
  double budget_exact_median = 0;
  json paper;  // the row's paper_* figures
};

// The pairs of one row, as owned copies of their two volumes in the common frame.
struct PairVolumes {
  std::string a, b, frame;
  Ssch va, vb;
};

struct Loaded {
  Model model;
  State state;
};

Loaded load_row(const fs::path& model_path, const json& bench, const json& state_doc, const json& row,
                const std::string& where) {
  LoadOptions options;
  options.revolute_op = "circ1";
  if (row.contains("circ2")) {
    require(row["circ2"].is_array(), where + ": 'circ2' must be an array of joint names");
    for (const json& j : row["circ2"]) options.joint_ops[j.get<std::string>()] = "circ2";
  }
  const bool vehicle = row.value("vehicle", false);
  if (vehicle) {
    if (bench.contains("vehicle_op")) options.vehicle_op = vehicle_op_spec(bench["vehicle_op"], where);
  } else {
    options.hold_planar_fixed = true;  // a .urdf and a (fitted) model file alike
  }
  if (bench.contains("safety_distance")) options.safety_distance = bench["safety_distance"].get<double>();
  Model model = load_model(model_path.string(), options);

  json state = state_doc;
  if (state.contains("joints") && state["joints"].is_object()) {
    // A planar joint held fixed is no input any more: its key is dropped.
    std::vector<std::string> fixed;
    for (const auto& [name, value] : state["joints"].items()) {
      const auto j = model.find_joint(name);
      if (model.find_input(name) < 0 && j >= 0 && model.joint(j).kind == JointKind::Fixed)
        fixed.push_back(name);
    }
    for (const std::string& name : fixed) state["joints"].erase(name);
  }
  State parsed = parse_state(state, model, where + ": state");
  return {std::move(model), std::move(parsed)};
}

// The verdict and the all-exact cycle on the best SIMD target and on the scalar path, one
// cycle of each in turn, so that both see the same load. Ends on the best target.
void time_simd(const Model& model, const State& state, Workspace& ws, const CycleOptions& exact,
               const CycleOptions& verdict, std::size_t cycles, Row& r) {
  simd::set_target("");
  r.simd_target = simd::target();
  std::vector<double> t[4];
  for (std::vector<double>& v : t) v.resize(cycles);
  const auto time = [&](const std::string& target, const CycleOptions& o) {
    simd::set_target(target);
    run_cycle(model, state, ws, o);  // the other target's warm start is as good: one cycle to settle
    const auto t0 = Clock::now();
    run_cycle(model, state, ws, o);
    return us_between(t0, Clock::now());
  };
  for (std::size_t i = 0; i < cycles; ++i) {
    t[0][i] = time("", verdict);
    t[1][i] = time("scalar", verdict);
    t[2][i] = time("", exact);
    t[3][i] = time("scalar", exact);
  }
  simd::set_target("");
  r.simd_verdict_us = median(t[0]);
  r.scalar_verdict_us = median(t[1]);
  r.simd_exact_us = median(t[2]);
  r.scalar_exact_us = median(t[3]);
}

Row run_row(const Model& model, const State& state, const BenchOptions& options, std::vector<PairVolumes>* keep_pairs) {
  const int cycles = options.cycles;
  Row r;
  for (const Joint& j : model.joints()) {
    if (!j.op) continue;
    const std::string op = j.op->name();
    if (j.kind == JointKind::Revolute) {
      if (op == "circ1") ++r.circ1;
      else if (op == "circ2") ++r.circ2;
      else ++r.circn;
    }
    if (j.kind == JointKind::Vehicle) ++r.vehicle;
  }
  r.bodies = model.bodies().size();
  r.pairs = model.pairs().size();

  WorkspaceOptions wo;
  wo.max_points_per_volume = options.max_points;
  wo.reduction_hull_queries = options.reduction_queries;
  wo.lift_fixed_bodies = options.lift;
  Workspace ws(model, wo);
  CycleOptions co;
  co.refine_below = options.refine_below;
  const int warmup = std::max(10, cycles / 10);
  for (int i = 0; i < warmup; ++i) {
    const CycleResult c = run_cycle(model, state, ws, co);
    if (c.error != StateError::None) throw Error(describe_error(model, c));
  }
  std::vector<double> sv(static_cast<std::size_t>(cycles)), dist(sv.size()), cold(sv.size()), total(sv.size());
  CycleResult last;
  for (std::size_t i = 0; i < sv.size(); ++i) {
    // Steps 1+2 and step 3 timed apart; the distances warm-start from the last cycle.
    const auto t0 = Clock::now();
    compute_motions(model, state, ws, nullptr);
    sweep(model, ws);
    const auto t1 = Clock::now();
    update_distances(model, ws, co);
    const auto t2 = Clock::now();
    // The whole cycle as a controller calls it.
    last = run_cycle(model, state, ws, co);
    const auto t3 = Clock::now();
    // Distances from scratch (as the paper measured): warm starts cleared first.
    for (PairResult& p : ws.pairs()) p.cache = DistanceCache{};
    const auto t4 = Clock::now();
    update_distances(model, ws, co);
    const auto t5 = Clock::now();
    sv[i] = us_between(t0, t1);
    dist[i] = us_between(t1, t2);
    total[i] = us_between(t2, t3);
    cold[i] = us_between(t4, t5);
  }
  r.sv_us = median(sv);
  r.dist_us = median(dist);
  r.total_us = median(total);
  r.p99_us = percentile(total, 0.99);
  r.dist_cold_us = median(cold);
  r.stop = last.verdict == Verdict::Stop;
  r.min_distance = last.min_distance;
  for (const PairResult& p : ws.pairs())
    if (!(p.distance.lower_bound > model.safety_distance())) ++r.stop_pairs;
  if (options.lift) {
    WorkspaceOptions fo = wo;
    fo.lift_fixed_bodies = false;
    Workspace lifted_ws(model, wo), forward_ws(model, fo);
    run_cycle(model, state, lifted_ws);
    run_cycle(model, state, forward_ws);
    for (const PairIndex p : indices<PairIndex>(static_cast<std::size_t>(r.pairs))) {
      if (!lifted_ws.pair_lifted(p)) continue;
      const double dl = lifted_ws.pairs()[p].distance.lower_bound, df = forward_ws.pairs()[p].distance.lower_bound;
      ++r.lifted;
      r.lifted_mean += dl;
      r.forward_mean += df;
      if (dl < df) ++r.lifted_nearer;
      if (df - dl > r.lifted_worst) {
        r.lifted_worst = df - dl;
        const BodyPair& bp = model.pairs()[static_cast<std::size_t>(p)];
        r.lifted_worst_pair = model.body(bp.a).name + "/" + model.body(bp.b).name;
      }
    }
    if (r.lifted) r.lifted_mean /= r.lifted, r.forward_mean /= r.lifted;
  }

  if (options.verdict) {
    CycleOptions verdict = co;
    verdict.refine_below = std::min(co.refine_below, model.safety_distance());
    std::vector<double> vd(sv.size()), vt(sv.size());
    CycleResult v;
    for (int i = 0; i < warmup; ++i) run_cycle(model, state, ws, verdict);
    for (std::size_t i = 0; i < vd.size(); ++i) {
      const auto t0 = Clock::now();
      v = run_cycle(model, state, ws, verdict);
      const auto t1 = Clock::now();
      update_distances(model, ws, verdict);
      const auto t2 = Clock::now();
      vt[i] = us_between(t0, t1);
      vd[i] = us_between(t1, t2);
    }
    r.verdict_dist_us = median(vd);
    r.verdict_total_us = median(vt);
    r.verdict_p99_us = percentile(vt, 0.99);
    r.verdict_exact = v.pairs_converged;
    r.verdict_bounded = v.pairs_bounded;
    r.verdict_stop = v.verdict == Verdict::Stop;
    // The last cycle leaves the exact distances for the flop count and the baselines.
    run_cycle(model, state, ws, co);
    time_simd(model, state, ws, co, verdict, sv.size(), r);
  }
  if (options.budget_us > 0) {
    CycleOptions budgeted = co;
    budgeted.budget_us = options.budget_us;
    std::vector<double> bd(sv.size()), bt(sv.size()), exact(sv.size());
    for (std::size_t i = 0; i < bd.size(); ++i) {
      const auto t0 = Clock::now();
      run_cycle(model, state, ws, budgeted);
      const auto t1 = Clock::now();
      const CycleResult c = update_distances(model, ws, budgeted);
      const auto t2 = Clock::now();
      bt[i] = us_between(t0, t1);
      bd[i] = us_between(t1, t2);
      exact[i] = c.pairs_converged;
    }
    r.budget_us = options.budget_us;
    r.budget_dist_median_us = median(bd);
    r.budget_dist_p999_us = percentile(bd, 0.999);
    r.budget_total_p999_us = percentile(bt, 0.999);
    r.budget_dist_max_us = *std::max_element(bd.begin(), bd.end());
    r.budget_exact_median = median(exact);
    run_cycle(model, state, ws, co);
  }

  // Flops of the sweep the cycle runs, counted by the code it calls (Workspace::count_flops),
  // on the last cycle's motions; and of the same sweep with every point kept.
  ws.count_flops(&r.flops);
  sweep(model, ws);
  ws.count_flops(nullptr);
  try {
    WorkspaceOptions uncapped = wo;
    uncapped.max_points_per_volume = 0;
    Workspace ws_uncapped(model, uncapped);
    compute_motions(model, state, ws_uncapped, nullptr);
    ws_uncapped.count_flops(&r.flops_uncapped);
    sweep(model, ws_uncapped);
  } catch (const Error& e) {
    r.flops_uncapped.known = false;
    r.flops_uncapped.unknown_operation = e.what();
  }

  if (keep_pairs) {
    keep_pairs->clear();
    const auto pairs = model.pairs();
    for (const PairIndex p : indices<PairIndex>(pairs.size())) {
      const SschView a = ws.pair_volume_a(p);
      const SschView b = ws.pair_volume_b(p);
      keep_pairs->push_back({model.body(pairs[p].a).name,
                             model.body(pairs[p].b).name,
                             model.frame(ws.pair_frame(p)).name,
                             Ssch{{a.points.begin(), a.points.end()}, a.radius},
                             Ssch{{b.points.begin(), b.points.end()}, b.radius}});
    }
  }
  return r;
}

// ---- distance baselines ------------------------------------------------------------

volatile double g_sink = 0.0;

constexpr int kBatch = 8;        // queries per timing sample
constexpr int kSamples = 15;     // timing samples per pair and library
constexpr double kAgree = 1e-6;  // [m] larger differences are disagreements

// ns per query of f on one pair: median of kSamples means of kBatch queries.
template <class F>
double time_query(F&& f, std::vector<double>& scratch) {
  scratch.clear();
  for (int s = 0; s < kSamples; ++s) {
    double sum = 0.0;
    const auto t0 = Clock::now();
    for (int k = 0; k < kBatch; ++k) sum += f();
    const auto t1 = Clock::now();
    g_sink = g_sink + sum;
    scratch.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / kBatch);
  }
  return median(scratch);
}

struct Baseline {
  std::string library;  // "bullet" or "fcl"
  bool available = false;
  std::string reason;
  std::vector<double> ns, distance;
};

struct BaselineReport {
  std::string row;
  std::vector<double> kinsweep_ns, kinsweep_d, reference_d;
  std::vector<int> kinsweep_iterations;
  Baseline bullet{"bullet"}, fcl{"fcl"};
};

BaselineReport run_baselines(const std::string& row, const std::vector<PairVolumes>& pairs, bool wanted) {
  BaselineReport rep;
  rep.row = row;
  std::vector<BulletSschDistance> bullet;
  std::vector<FclSschDistance> fcl;
  rep.bullet.available = bullet_available();
  rep.fcl.available = fcl_available();
  if (!rep.bullet.available) rep.bullet.reason = "kinsweep was built without Bullet (libbullet-dev)";
  if (!rep.fcl.available) rep.fcl.reason = "kinsweep was built without FCL (libfcl-dev)";
  if (!wanted || pairs.empty()) {
    for (Baseline* bl : {&rep.bullet, &rep.fcl}) {
      bl->available = false;
      bl->reason = !wanted ? "not run (--no-baselines)" : "row '" + row + "' has no pairs or was not run";
    }
    return rep;
  }
  try {
    if (rep.bullet.available)
      for (const PairVolumes& p : pairs) bullet.emplace_back(p.va.view(), p.vb.view());
  } catch (const std::exception& e) {
    rep.bullet.available = false;
    rep.bullet.reason = e.what();
  }
  try {
    if (rep.fcl.available)
      for (const PairVolumes& p : pairs) fcl.emplace_back(p.va.view(), p.vb.view());
  } catch (const std::exception& e) {
    rep.fcl.available = false;
    rep.fcl.reason = e.what();
  }
  std::vector<double> scratch;
  scratch.reserve(kSamples);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const SschView a = pairs[i].va.view(), b = pairs[i].vb.view();
    // Every library from scratch: no warm start, identity transforms.
    const DistanceResult d = ssch_distance(a, b);
    rep.kinsweep_d.push_back(d.status == DistanceStatus::IterationLimit ? d.lower_bound : d.distance);
    rep.kinsweep_iterations.push_back(d.iterations);
    const ReferenceResult ref = reference_hull_distance(a.points, b.points);
    rep.reference_d.push_back(std::max(0.0, ref.distance - a.radius - b.radius));
    rep.kinsweep_ns.push_back(time_query([&] { return ssch_distance(a, b).distance; }, scratch));
    if (rep.bullet.available) {
      rep.bullet.distance.push_back(bullet[i].query());
      rep.bullet.ns.push_back(time_query([&] { return bullet[i].query(); }, scratch));
    }
    if (rep.fcl.available) {
      rep.fcl.distance.push_back(fcl[i].query());
      rep.fcl.ns.push_back(time_query([&] { return fcl[i].query(); }, scratch));
    }
  }
  return rep;
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

json baseline_json(const BaselineReport& rep, const Baseline& bl, const std::vector<PairVolumes>& pairs) {
  const std::string ns_key = bl.library + "_ns";
  json j;
  j["row"] = rep.row;
  j["pairs"] = pairs.size();
  j["available"] = bl.available;
  if (!bl.available) {
    j["reason"] = bl.reason;
    for (const char* k : {"ratio", "max_abs_diff"}) j[k] = nullptr;
    j[ns_key] = nullptr;
    j["kinsweep_ns"] = rep.kinsweep_ns.empty() ? json(nullptr) : json(round_to(median(rep.kinsweep_ns), 1));
    return j;
  }
  const double k_ns = median(rep.kinsweep_ns), b_ns = median(bl.ns);
  j["kinsweep_ns"] = round_to(k_ns, 1);
  j[ns_key] = round_to(b_ns, 1);
  j["ratio"] = round_to(b_ns / k_ns, 2);
  j["kinsweep_mean_ns"] = round_to(mean(rep.kinsweep_ns), 1);
  double iterations = 0.0;
  for (int it : rep.kinsweep_iterations) iterations += it;
  j["kinsweep_mean_iterations"] = round_to(iterations / static_cast<double>(rep.kinsweep_iterations.size()), 2);
  j[bl.library + "_mean_ns"] = round_to(mean(bl.ns), 1);
  j["ratio_mean"] = round_to(mean(bl.ns) / mean(rep.kinsweep_ns), 2);
  double max_diff = 0.0, k_err = 0.0, b_err = 0.0;
  int disagreements = 0, kinsweep_right = 0, baseline_right = 0;
  json examples = json::array();
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const double dk = rep.kinsweep_d[i], db = bl.distance[i], dr = rep.reference_d[i];
    max_diff = std::max(max_diff, std::abs(dk - db));
    k_err = std::max(k_err, std::abs(dk - dr));
    b_err = std::max(b_err, std::abs(db - dr));
    if (std::abs(dk - db) > kAgree) {
      ++disagreements;
      const bool k_right = std::abs(dk - dr) <= std::abs(db - dr);
      k_right ? ++kinsweep_right : ++baseline_right;
      if (examples.size() < 20)
        examples.push_back({{"a", pairs[i].a}, {"b", pairs[i].b}, {"frame", pairs[i].frame},
                            {"points", {pairs[i].va.points.size(), pairs[i].vb.points.size()}},
                            {"kinsweep", dk}, {bl.library, db}, {"reference", dr}});
    }
  }
  j["max_abs_diff"] = max_diff;
  std::vector<double> sizes;
  for (const PairVolumes& p : pairs) sizes.insert(sizes.end(), {double(p.va.points.size()), double(p.vb.points.size())});
  j["volume_points"] = {{"min", *std::min_element(sizes.begin(), sizes.end())},
                        {"median", median(sizes)},
                        {"max", *std::max_element(sizes.begin(), sizes.end())}};
  j["disagreements"] = {{"threshold", kAgree}, {"count", disagreements}, {"kinsweep_right", kinsweep_right},
                        {bl.library + "_right", baseline_right}, {"examples", examples}};
  j["max_err_vs_reference"] = {{"kinsweep", k_err}, {bl.library, b_err}};
  return j;
}

std::string thousands(double x) {
  const long long v = std::llround(x);
  std::string s = std::to_string(v < 0 ? -v : v), out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i > 0 && (s.size() - i) % 3 == 0) out += ',';
    out += s[i];
  }
  return v < 0 ? "-" + out : out;
}

double paper(const Row& r, const char* key) {
  return r.paper.contains(key) && r.paper[key].is_number() ? r.paper[key].get<double>() : std::nan("");
}

// The cloud section on one row's model and state: --row's first, else the baseline row.
json run_cloud_section(const fs::path& model_path, const json& bench, const json& state_doc, const std::string& baseline_row,
                       const BenchOptions& options, const std::string& path) {
#ifdef KINSWEEP_BENCH_CLOUD
  const std::string name = options.rows.empty() ? baseline_row : options.rows.front();
  for (std::size_t i = 0; i < bench["rows"].size(); ++i) {
    const json& row = bench["rows"][i];
    if (row.value("name", "row " + std::to_string(i + 1)) != name) continue;
    const Loaded loaded = load_row(model_path, bench, state_doc, row, path + ": row '" + name + "'");
    WorkspaceOptions wo;
    wo.max_points_per_volume = options.max_points;
    wo.reduction_hull_queries = options.reduction_queries;
    wo.lift_fixed_bodies = options.lift;
    CloudBenchOptions co;
    co.frames = options.cloud_frames;
    co.reps = options.cloud_reps;
    co.cycles = options.cycles;
    co.scaling = options.cloud_scaling;
    co.baselines = options.baselines;
    json cloud = run_cloud_bench(loaded.model, loaded.state, wo, co);
    cloud["row"] = name;
    return cloud;
  }
  throw Error(path + ": no row matches --row");
#else
  (void)model_path, (void)bench, (void)state_doc, (void)baseline_row, (void)options, (void)path;
  throw Error("--cloud: this binary was built without the cloud section (kinsweep-rt); use kinsweep");
#endif
}

void print_cloud(const json& cloud) {
#ifdef KINSWEEP_BENCH_CLOUD
  print_cloud_bench(cloud);
#else
  (void)cloud;
#endif
}

}  // namespace

int run_bench(const std::string& path, const BenchOptions& options) {
  const bool as_json = options.json;
  const int cycles = options.cycles;
  require(cycles >= 1, "--cycles must be at least 1");
  const fs::path bench_path(path);
  const json bench = read_json(bench_path);
  require(bench.is_object() && bench.contains("model") && bench["model"].is_string(),
          path + ": expected an object with a 'model' path");
  require(bench.contains("rows") && bench["rows"].is_array() && !bench["rows"].empty(),
          path + ": expected a non-empty 'rows' array");
  // Paths inside a benchmark file are relative to the file.
  fs::path model_path(bench["model"].get<std::string>());
  if (model_path.is_relative()) model_path = bench_path.parent_path() / model_path;
  model_path = model_path.lexically_normal();

  // "state": a STATE.json object, or the path of one (relative to the benchmark file).
  json state_doc = bench.value("state", json::object());
  if (state_doc.is_string()) {
    fs::path state_path(state_doc.get<std::string>());
    if (state_path.is_relative()) state_path = bench_path.parent_path() / state_path;
    state_doc = read_json(state_path);
  }

  // The baselines run on the pairs of `baseline_row` (default: the last row).
  const std::string baseline_row =
      bench.value("baseline_row", bench["rows"].back().value("name", std::string("row ") + std::to_string(bench["rows"].size())));

  if (options.cloud_only) {
    const json cloud = run_cloud_section(model_path, bench, state_doc, baseline_row, options, path);
    if (as_json) std::cout << json{{"benchmark", path}, {"model", model_path.string()}, {"cloud", cloud}}.dump() << "\n";
    else print_cloud(cloud);
    return kSafe;
  }

  std::vector<Row> rows;
  std::vector<PairVolumes> pairs;
  for (std::size_t i = 0; i < bench["rows"].size(); ++i) {
    const json& row = bench["rows"][i];
    const std::string name = row.value("name", "row " + std::to_string(i + 1));
    const std::string where = path + ": row '" + name + "'";
    if (!options.rows.empty() && std::find(options.rows.begin(), options.rows.end(), name) == options.rows.end())
      continue;
    const Loaded loaded = load_row(model_path, bench, state_doc, row, where);
    const bool keep = options.baselines && name == baseline_row;
    Row r = run_row(loaded.model, loaded.state, options, keep ? &pairs : nullptr);
    r.name = name;
    r.paper = json::object();
    for (const auto& [key, value] : row.items())
      if (key.rfind("paper_", 0) == 0) r.paper[key.substr(6)] = value;
    rows.push_back(std::move(r));
  }
  require(!rows.empty(), path + ": no row matches --row");
  const BaselineReport rep = run_baselines(baseline_row, pairs, options.baselines);
  const json cloud = options.cloud ? run_cloud_section(model_path, bench, state_doc, baseline_row, options, path) : json();

  if (as_json) {
    json out;
    out["benchmark"] = path;
    out["model"] = model_path.string();
    out["cycles"] = cycles;
    out["max_points_per_volume"] = options.max_points;
    out["reduction_hull_queries"] = options.reduction_queries;
    out["rows"] = json::array();
    for (const Row& r : rows) {
      json j = {{"name", r.name},
                {"circ1", r.circ1},
                {"circ2", r.circ2},
                {"vehicle", r.vehicle},
                {"bodies", r.bodies},
                {"pairs", r.pairs},
                {"sv_us", round_to(r.sv_us, 2)},
                {"dist_us", round_to(r.dist_us, 2)},
                {"total_us", round_to(r.total_us, 2)},
                {"p99_us", round_to(r.p99_us, 2)},
                {"flops_sv", r.flops.known ? json(std::llround(r.flops.total())) : json(nullptr)}};
      if (r.circn) j["circn"] = r.circn;
      j["dist_cold_us"] = round_to(r.dist_cold_us, 2);
      j["flops_sv_parts"] = {{"operations", std::llround(r.flops.operations)},
                             {"transforms", std::llround(r.flops.transforms)},
                             {"reductions", std::llround(r.flops.reductions)},
                             {"bounds", std::llround(r.flops.bounds)},
                             {"radii", std::llround(r.flops.radii)},
                             {"operation_inputs", r.flops.operation_inputs},
                             {"points_out", r.flops.points_out},
                             {"volumes", r.flops.volumes},
                             {"reduced_volumes", r.flops.reduced_volumes},
                             {"one_point_substitutions", r.flops.one_point_substitutions}};
      j["flops_sv_uncapped"] = r.flops_uncapped.known ? json(std::llround(r.flops_uncapped.total())) : json(nullptr);
      if (!r.flops_uncapped.known) j["flops_sv_uncapped_unknown"] = r.flops_uncapped.unknown_operation;
      if (!r.flops.known) j["flops_unknown_operation"] = r.flops.unknown_operation;
      j["verdict"] = r.stop ? "STOP" : "SAFE";
      j["min_distance"] = r.min_distance;
      j["stop_pairs"] = r.stop_pairs;
      if (r.lifted)
        j["lifted_pairs"] = {{"pairs", r.lifted}, {"mean_distance", r.lifted_mean}, {"mean_distance_no_lift", r.forward_mean},
                             {"nearer", r.lifted_nearer}, {"worst_loss", r.lifted_worst}};
      j["paper"] = r.paper;
      const double pt = paper(r, "total_ms");
      if (!std::isnan(pt)) j["speedup"] = round_to(1000.0 * pt / r.total_us, 1);
      j["verdict_cycle"] = {{"dist_us", round_to(r.verdict_dist_us, 2)},
                            {"total_us", round_to(r.verdict_total_us, 2)},
                            {"p99_us", round_to(r.verdict_p99_us, 2)},
                            {"pairs_exact", r.verdict_exact},
                            {"pairs_bounded", r.verdict_bounded},
                            {"verdict", r.verdict_stop ? "STOP" : "SAFE"}};
      if (!std::isnan(pt)) j["verdict_cycle"]["speedup"] = round_to(1000.0 * pt / r.verdict_total_us, 1);
      j["simd"] = {{"target", r.simd_target},
                   {"verdict_us", round_to(r.simd_verdict_us, 2)},
                   {"verdict_scalar_us", round_to(r.scalar_verdict_us, 2)},
                   {"exact_us", round_to(r.simd_exact_us, 2)},
                   {"exact_scalar_us", round_to(r.scalar_exact_us, 2)}};
      if (r.budget_us > 0)
        j["budget_cycle"] = {{"budget_us", r.budget_us},
                             {"dist_median_us", round_to(r.budget_dist_median_us, 2)},
                             {"dist_p999_us", round_to(r.budget_dist_p999_us, 2)},
                             {"dist_max_us", round_to(r.budget_dist_max_us, 2)},
                             {"total_p999_us", round_to(r.budget_total_p999_us, 2)},
                             {"overhead_p999_us", round_to(r.budget_dist_p999_us - r.budget_us, 2)},
                             {"pairs_exact_median", r.budget_exact_median}};
      out["rows"].push_back(std::move(j));
    }
    out["distance_vs_bullet"] = baseline_json(rep, rep.bullet, pairs);
    out["distance_vs_fcl"] = baseline_json(rep, rep.fcl, pairs);
    if (options.cloud) out["cloud"] = cloud;
    std::cout << out.dump() << "\n";
    return kSafe;
  }

  std::printf("kinsweep bench %s\nmodel %s, at most %zu points per volume, %d cycles per row after warm-up;\n"
              "medians in us, the paper's figures in parentheses (Intel i7 @ 2.67 GHz, distances from scratch)\n\n",
              path.c_str(), model_path.string().c_str(), options.max_points, cycles);
  std::printf("%-18s %5s %5s %3s %6s %5s  %-22s %-15s %-15s %-10s %-15s %8s %8s\n", "row", "circ1", "circ2", "veh",
              "bodies", "pairs", "flops sv", "sv", "dist", "dist cold", "total", "p99", "speedup");
  for (const Row& r : rows) {
    char flops[64], sv[32], dist[32], total[32], speedup[32];
    std::snprintf(flops, sizeof flops, "%s (%s)", r.flops.known ? thousands(r.flops.total()).c_str() : "?",
                  std::isnan(paper(r, "flops_sv")) ? "-" : thousands(paper(r, "flops_sv")).c_str());
    const auto with_paper = [&](char* buf, std::size_t n, double us, const char* key) {
      const double ms = paper(r, key);
      if (std::isnan(ms)) std::snprintf(buf, n, "%.1f (-)", us);
      else std::snprintf(buf, n, "%.1f (%.0f)", us, 1000.0 * ms);
    };
    with_paper(sv, sizeof sv, r.sv_us, "sv_ms");
    with_paper(dist, sizeof dist, r.dist_us, "dist_ms");
    with_paper(total, sizeof total, r.total_us, "total_ms");
    if (std::isnan(paper(r, "total_ms"))) std::snprintf(speedup, sizeof speedup, "-");
    else std::snprintf(speedup, sizeof speedup, "%.1fx", 1000.0 * paper(r, "total_ms") / r.total_us);
    std::printf("%-18s %5d %5d %3d %6zu %5zu  %-22s %-15s %-15s %-10.1f %-15s %8.1f %8s\n", r.name.c_str(), r.circ1,
                r.circ2, r.vehicle, r.bodies, r.pairs, flops, sv, dist, r.dist_cold_us, total, r.p99_us, speedup);
  }
  std::printf("\nsv = compute_motions + sweep, dist = update_distances (warm start from the previous cycle),\n"
              "dist cold = update_distances from scratch, total = run_cycle, p99 of total. speedup = paper total / "
              "total.\n");
  std::printf("\nVerdict cycle (refine only pairs whose broadphase bound is at most the safety distance; the\n"
              "same verdict, exact distances there, certified lower bounds for the rest):\n");
  std::printf("%-18s %-15s %-15s %8s %8s %8s %8s\n", "row", "dist", "total", "p99", "exact", "bounded", "speedup");
  for (const Row& r : rows) {
    char total[32], speedup[32];
    const double ms = paper(r, "total_ms");
    std::snprintf(total, sizeof total, std::isnan(ms) ? "%.1f (-)" : "%.1f (%.0f)", r.verdict_total_us, 1000.0 * ms);
    if (std::isnan(ms)) std::snprintf(speedup, sizeof speedup, "-");
    else std::snprintf(speedup, sizeof speedup, "%.1fx", 1000.0 * ms / r.verdict_total_us);
    std::printf("%-18s %-15.1f %-15s %8.1f %8d %8d %8s\n", r.name.c_str(), r.verdict_dist_us, total, r.verdict_p99_us,
                r.verdict_exact, r.verdict_bounded, speedup);
  }
  if (!rows.empty() && options.verdict) {
    std::printf("\nSIMD kernels (docs/performance.md#simd), target %s against the scalar path, one cycle of each in\n"
                "turn; the same results bit for bit. Medians [us]:\n", rows.front().simd_target.c_str());
    std::printf("%-18s %10s %10s %8s   %10s %10s %8s\n", "row", "verdict", "scalar", "speedup", "all exact", "scalar",
                "speedup");
    for (const Row& r : rows)
      std::printf("%-18s %10.1f %10.1f %7.2fx   %10.1f %10.1f %7.2fx\n", r.name.c_str(), r.simd_verdict_us,
                  r.scalar_verdict_us, r.scalar_verdict_us / r.simd_verdict_us, r.simd_exact_us, r.scalar_exact_us,
                  r.scalar_exact_us / r.simd_exact_us);
  }
  if (options.budget_us > 0) {
    std::printf("\nBudgeted cycle (--budget-us %.1f: exact distances until the budget is spent, smallest bound first):\n",
                options.budget_us);
    std::printf("%-18s %12s %12s %12s %12s %12s %12s\n", "row", "dist median", "dist p99.9", "dist max", "overhead",
                "total p99.9", "exact pairs");
    for (const Row& r : rows)
      std::printf("%-18s %12.1f %12.1f %12.1f %12.1f %12.1f %12.0f\n", r.name.c_str(), r.budget_dist_median_us, r.budget_dist_p999_us,
                  r.budget_dist_max_us, r.budget_dist_p999_us - r.budget_us, r.budget_total_p999_us,
                  r.budget_exact_median);
  }
  for (const Row& r : rows)
    if (r.lifted)
      std::printf("\nrow %s: %d environment pairs checked below the mobile base (lifted); all exact, their mean distance "
                  "%.4f m lifted against %.4f m in the root frame (--no-lift), lifted nearer in %d, by at most %.4f m (%s)",
                  r.name.c_str(), r.lifted, r.lifted_mean, r.forward_mean, r.lifted_nearer, r.lifted_worst,
                  r.lifted_worst_pair.c_str());
  std::printf("\n\nflops sv without the point cap (every point kept, as in the paper):");
  for (const Row& r : rows) std::printf(" %s %s", r.name.c_str(), r.flops_uncapped.known ? thousands(r.flops_uncapped.total()).c_str() : "?");
  std::printf("\n");

  if (pairs.empty()) {
    std::printf("\ndistance baselines: %s\n", rep.bullet.reason.c_str());
  } else {
    std::printf("\nExact SSCH distance on the %zu pairs of row '%s' (the volumes each is checked with), every "
                "library\nfrom scratch at identity transforms; ns per query, median over pairs (mean in parentheses):\n",
                pairs.size(), rep.row.c_str());
    std::printf("  %-10s %8.0f (%.0f)\n", "kinsweep", median(rep.kinsweep_ns), mean(rep.kinsweep_ns));
    for (const Baseline* bl : {&rep.bullet, &rep.fcl}) {
      const char* label = bl == &rep.bullet ? "Bullet" : "FCL";
      if (!bl->available) {
        std::printf("  %-10s unavailable: %s\n", label, bl->reason.c_str());
        continue;
      }
      const json j = baseline_json(rep, *bl, pairs);
      const json& d = j["disagreements"];
      std::printf("  %-10s %8.0f (%.0f)  %.2fx kinsweep's time (mean %.2fx)\n", label, median(bl->ns), mean(bl->ns),
                  j["ratio"].get<double>(), j["ratio_mean"].get<double>());
      std::printf("  %-10s max |d - d_kinsweep| %.2e m; %d pairs differ by > 1e-6 m, kinsweep nearer the exact reference "
                  "in %d;\n  %-10s max error vs reference %.2e m (kinsweep %.2e m)\n",
                  "", j["max_abs_diff"].get<double>(), d["count"].get<int>(), d["kinsweep_right"].get<int>(), "",
                  j["max_err_vs_reference"][bl->library].get<double>(),
                  j["max_err_vs_reference"]["kinsweep"].get<double>());
    }
  }
  if (options.cloud) print_cloud(cloud);
  std::printf("\nAbsolute times on a shared machine are noisy; ratios within one run are the robust figures.\n");
  return kSafe;
}

namespace {

struct BenchCommand {
  std::string file;
  BenchOptions options;
  bool no_baselines = false;
};

const RegisterCommand registration{[](CLI::App& app) {
  auto command = std::make_shared<BenchCommand>();
  BenchOptions& o = command->options;
  CLI::App* sub = app.add_subcommand("bench", "Reproduce the paper's Fig. 8 from a benchmark file, with Bullet and FCL distance baselines");
  sub->add_option("bench", command->file, "Benchmark file (e.g. bench/fig8.json)")->required();
  sub->add_flag("--json", o.json, "Print JSON (docs/performance.md)");
  sub->add_option("--cycles", o.cycles, "Timed cycles per row, after warm-up")->check(CLI::PositiveNumber);
  sub->add_option("--row", o.rows, "Run only this row (repeatable)");
  sub->add_flag("--no-baselines", command->no_baselines, "Skip the Bullet and FCL distance baselines");
  sub->add_option("--max-points", o.max_points, "Point cap per swept volume (0: none)");
  sub->add_option("--reduction-queries", o.reduction_queries,
                  "Exact hull queries per point reduction (0: the triangle bound only; docs/point-reduction.md)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--refine-below", o.refine_below, "Refine only pairs whose lower bound is below this [m]");
  sub->add_flag("!--no-verdict", o.verdict, "Skip the verdict-cycle timings");
  sub->add_flag("!--no-lift", o.lift, "Check every pair in its common frame (no environment lifted through the mobile base)");
  sub->add_option("--budget-us", o.budget_us, "Also time cycles with this distance budget [us] and report p99.9")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--cloud", o.cloud, "Also run the sensed-cloud section (docs/performance.md#sensed-clouds)");
  sub->add_flag("--cloud-only", o.cloud_only, "Run only the sensed-cloud section");
  sub->add_option("--cloud-frame", o.cloud_frames, "PCD frame for the cloud section (repeatable)");
  sub->add_option("--cloud-reps", o.cloud_reps, "Timed ingests per frame")->check(CLI::PositiveNumber);
  sub->add_flag("!--no-cloud-scaling", o.cloud_scaling, "Skip the cloud scaling sweeps");
  return std::pair<CLI::App*, CommandRunner>{sub, [command] {
    BenchOptions options = command->options;
    options.baselines = !command->no_baselines;
    return run_bench(command->file, options);
  }};
}};

}  // namespace

}  // namespace kinsweep::cli
