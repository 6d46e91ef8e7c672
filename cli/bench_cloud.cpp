// The cloud section of `kinsweep bench`: see bench_cloud.hpp and docs/performance.md#sensed-clouds.
#include "bench_cloud.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "baselines/fcl_octree.hpp"
#include "bench_stats.hpp"
#include "cloud_options.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/monitor/sensed_world.hpp"
#include "kinsweep/sensing/cloud_distance.hpp"
#include "kinsweep/sensing/cloud_filter.hpp"
#include "kinsweep/sensing/obstacle_cloud.hpp"
#include "kinsweep/sensing/snapshot_buffer.hpp"
#include "kinsweep/sensor_io/cloud_file.hpp"
#include "kinsweep/sensor_io/depth_image.hpp"

namespace kinsweep::cli {
namespace {

using json = nlohmann::json;
using bench_stats::Clock;
using bench_stats::median;
using bench_stats::percentile;
using bench_stats::round_to;
using bench_stats::us_between;
namespace fs = std::filesystem;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kIngestTargetMs = 5.0;
constexpr double kCycleTargetUs = 20.0;
// Verdict mode stops once a body is certified beyond this: justin_like.yaml's safety
// distance, used when the benchmark's own is 0 (Fig. 8 has none).
constexpr double kDefaultSafety = 0.02;

volatile double g_sink = 0.0;

double ms_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

json stats(const std::vector<double>& v, int decimals) {
  return {{"median", round_to(median(v), decimals)}, {"p99", round_to(percentile(v, 0.99), decimals)}, {"samples", v.size()}};
}

// The camera: a room camera 3 m in front of the robot at 1.3 m, looking back at it
// (along -x of world) and 10° down. The Kinect frames see a scene 0.67–1.71 m deep, so
// their points lie between camera and robot, 1.3–2.3 m in front of the base: an obstacle
// in front of the robot at a realistic distance, never through it.
struct Camera {
  Vec3 position{3.0, 0.0, 1.3};
  double yaw_deg = 180.0, pitch_deg = 10.0;
  Isometry X_world_camera() const {
    const double yaw = yaw_deg * M_PI / 180.0, pitch = pitch_deg * M_PI / 180.0;
    const Vec3 z(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), -std::sin(pitch));
    const Vec3 x = z.cross(Vec3::UnitZ()).normalized();
    Mat3 R;
    // Columns: the optical axes (x right, y down, z forward) in world coordinates.
    R.col(0) = x;
    R.col(1) = z.cross(x);
    R.col(2) = z;
    Isometry X = Isometry::Identity();
    X.linear() = R;
    X.translation() = position;
    return X;
  }
};

// The bodies checked against a world-fixed camera's cloud: every body with a moving joint
// between its link and the root, at its root-frame volume.
struct Bodies {
  std::vector<BodyIndex> index;
  std::vector<int> level;
  std::vector<std::string> name;
  int skipped = 0;  // moving bodies the sweep gives no root-frame volume (no environment pair)
};

Bodies moving_bodies(const Model& model, const Workspace& ws) {
  Bodies b;
  for (const BodyIndex i : indices<BodyIndex>(model.bodies().size())) {
    const int level = ws.levels(i) - 1;
    if (!model.moves_in_root(i)) continue;
    if (!ws.has_volume(i, level)) {
      ++b.skipped;
      continue;
    }
    b.index.push_back(i);
    b.level.push_back(level);
    b.name.push_back(model.body(i).name);
  }
  return b;
}

// One frame's ingest buffers, reused frame after frame as a sensor feed would.
struct Ingest {
  Isometry X_check_sensor = Isometry::Identity();
  CloudFilter filter;
  CloudBuildOptions build;
  std::vector<Vec3> kept;
  SnapshotBuffer<ObstacleCloud> buffer;
  CloudFilterStats stats;
  double filter_ms = 0, rebuild_ms = 0;
  std::vector<Vec3> scratch;

  // filter_cloud without the self filter, for the profile of the ingest.
  double filter_without_self_ms(const std::vector<Vec3>& p_sensor) {
    CloudFilter f = filter;
    f.self_bodies = {};
    const auto t0 = Clock::now();
    filter_cloud(p_sensor, X_check_sensor, f, scratch);
    return ms_between(t0, Clock::now());
  }

  double run(const std::vector<Vec3>& p_sensor) {
    const auto t0 = Clock::now();
    stats = filter_cloud(p_sensor, X_check_sensor, filter, kept);  // transformed while filtered
    const auto t1 = Clock::now();
    buffer.back().rebuild(kept, build);
    buffer.publish();
    const auto t2 = Clock::now();
    filter_ms = ms_between(t0, t1);
    rebuild_ms = ms_between(t1, t2);
    return ms_between(t0, t2);
  }
};

struct CheckTimes {
  std::vector<double> exact_us, verdict_us;
  std::vector<CloudDistance> exact, verdict;
  double cells_exact = 0, cells_verdict = 0, nodes_exact = 0, nodes_verdict = 0;  // per cycle, all bodies
};

// The cycle's cloud step: cloud_distance for every body, exact and in verdict mode, timed
// apart; a full run_cycle between samples so the caches hold what a real cycle leaves.
CheckTimes time_checks(const Model& model, const State& state, Workspace& ws, const Bodies& bodies, const ObstacleCloud& cloud,
                       double stop_above, int cycles, bool with_cycle) {
  CheckTimes r;
  CloudQueryScratch scratch(std::max(64, cloud.depth()));
  CloudQueryOptions exact, verdict;
  verdict.stop_above = stop_above;
  r.exact.resize(bodies.index.size());
  r.verdict.resize(bodies.index.size());
  const int warmup = std::max(5, cycles / 10);
  for (int i = -warmup; i < cycles; ++i) {
    if (with_cycle) run_cycle(model, state, ws);
    double sum = 0.0;
    int ce = 0, cv = 0, ne = 0, nv = 0;
    const auto t0 = Clock::now();
    for (std::size_t k = 0; k < bodies.index.size(); ++k) {
      r.exact[k] = cloud_distance(ws.volume(bodies.index[k], bodies.level[k]), cloud, exact, scratch);
      sum += r.exact[k].distance;
    }
    const auto t1 = Clock::now();
    for (std::size_t k = 0; k < bodies.index.size(); ++k) {
      r.verdict[k] = cloud_distance(ws.volume(bodies.index[k], bodies.level[k]), cloud, verdict, scratch);
      sum += r.verdict[k].distance;
    }
    const auto t2 = Clock::now();
    g_sink = g_sink + sum;
    if (i < 0) continue;
    for (std::size_t k = 0; k < bodies.index.size(); ++k) {
      ce += r.exact[k].cells_checked, cv += r.verdict[k].cells_checked;
      ne += r.exact[k].nodes_visited, nv += r.verdict[k].nodes_visited;
    }
    r.exact_us.push_back(us_between(t0, t1));
    r.verdict_us.push_back(us_between(t1, t2));
    r.cells_exact = ce;
    r.cells_verdict = cv;
    r.nodes_exact = ne;
    r.nodes_verdict = nv;
  }
  return r;
}

// Exact distance from each body to the point balls, by brute force: every point against
// every body with the independent point-to-hull reference (Wolfe, long double).
std::vector<double> brute_force(const std::vector<Ssch>& bodies, const std::vector<Vec3>& points, double point_radius) {
  std::vector<double> out;
  std::vector<std::pair<double, std::size_t>> order(points.size());
  for (const Ssch& b : bodies) {
    Vec3 lo = b.points[0], hi = b.points[0];
    for (const Vec3& p : b.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    // Points by their distance to the body's box, a lower bound of the distance to its
    // hull: once it reaches the best found, no later point can be nearer.
    for (std::size_t i = 0; i < points.size(); ++i)
      order[i] = {(lo - points[i]).cwiseMax(points[i] - hi).cwiseMax(Vec3::Zero()).norm(), i};
    std::sort(order.begin(), order.end());
    double best = kInf;  // distance to the hull, before the radii
    for (const auto& [gap, i] : order) {
      if (gap >= best) break;
      best = std::min(best, reference_point_hull_distance(b.points, points[i]).distance);
    }
    out.push_back(points.empty() ? kInf : std::max(0.0, best - b.radius - point_radius));
  }
  return out;
}

struct FclRun {
  bool available = false;
  std::string reason;
  double build_ms = 0, cycle_us = 0;
  std::size_t leaves = 0;
  std::vector<double> distance;
};

FclRun run_fcl(const std::vector<Vec3>& points, double h, double point_radius, const std::vector<Ssch>& bodies, int samples) {
  FclRun r;
  r.available = bench::fcl_octree_available();
  if (!r.available) {
    r.reason = "kinsweep was built without FCL's OctoMap support (libfcl-dev, liboctomap-dev)";
    return r;
  }
  try {
    bench::FclOctreeDistance fcl(points, h, point_radius);
    fcl.set_bodies(bodies);
    r.build_ms = fcl.build_ms();
    r.leaves = fcl.leaves();
    r.distance.resize(bodies.size());
    std::vector<double> t;
    for (int s = -1; s < samples; ++s) {  // one untimed pass first
      const auto t0 = Clock::now();
      for (std::size_t k = 0; k < bodies.size(); ++k) r.distance[k] = fcl.query(k);
      const auto t1 = Clock::now();
      if (s >= 0) t.push_back(us_between(t0, t1));
    }
    r.cycle_us = median(t);
  } catch (const std::exception& e) {
    r.available = false;
    r.reason = e.what();
  }
  return r;
}

// n points drawn from `base`: every (base/n)-th for n <= base, else every point replicated
// with a uniform jitter of ±jitter per axis (a denser sensor seeing the same scene).
std::vector<Vec3> resample(const std::vector<Vec3>& base, std::size_t n, double jitter, std::mt19937& rng) {
  std::vector<Vec3> out;
  out.reserve(n);
  if (n <= base.size()) {
    for (std::size_t i = 0; i < n; ++i) out.push_back(base[i * base.size() / n]);
    return out;
  }
  std::uniform_real_distribution<double> u(-jitter, jitter);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = base[i % base.size()];
    out.push_back(i < base.size() ? p : Vec3(p.x() + u(rng), p.y() + u(rng), p.z() + u(rng)));
  }
  return out;
}

std::vector<std::string> default_frames() {
  const fs::path dir = fs::path(KINSWEEP_SOURCE_DIR) / "tests/data/sensors/pcl_kinect_sequence";
  std::vector<std::string> frames;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".pcd") frames.push_back(e.path().string());
  std::sort(frames.begin(), frames.end());
  return frames;
}

// The depth image beside a PCD frame (<stem>_depth.tiff), if any.
std::string depth_image_of(const std::string& pcd) {
  fs::path p(pcd);
  p.replace_filename(p.stem().string() + "_depth.tiff");
  return fs::exists(p) ? p.string() : std::string();
}

std::vector<Vec3> finite_points(const std::vector<Vec3>& in) {
  std::vector<Vec3> out;
  for (const Vec3& p : in)
    if (p.allFinite()) out.push_back(p);
  return out;
}

// The whole cycle with one sensor against the same cycle without, in verdict mode
// (refine_below = the safety distance), alternating: what the sensor adds per cycle, the
// check-frame volumes swept on demand (FrameVolumes) included.
json time_sensed_cycle(const Model& model, const State& state, const WorkspaceOptions& workspace, SensedWorld& world,
                       double safety, int cycles, double budget_us = 0.0) {
  Workspace ws(model, workspace);
  SensedWorkspace sws(world, ws);
  CycleOptions verdict;
  verdict.refine_below = safety;
  SensedOptions sensed;
  sensed.now = 0.0;
  sensed.budget_us = budget_us;
  // The same step with every body tried on its own (no clusters), alternating: the clusters' gain.
  SensedOptions single = sensed;
  single.clusters = false;
  std::vector<double> plain_us, with_us, single_us;
  SensedResult last, last_single;
  const int warmup = std::max(5, cycles / 10);
  for (int i = -warmup; i < cycles; ++i) {
    const auto t0 = Clock::now();
    const CycleResult a = run_cycle(model, state, ws, verdict);
    const auto t1 = Clock::now();
    const CycleResult b = run_cycle(model, state, ws, world, sws, verdict, sensed);
    const auto t2 = Clock::now();
    last = sws.result();
    const CycleResult c = run_cycle(model, state, ws, world, sws, verdict, single);
    const auto t3 = Clock::now();
    last_single = sws.result();
    g_sink = g_sink + a.min_distance + b.min_distance + c.min_distance;
    if (i < 0) continue;
    plain_us.push_back(us_between(t0, t1));
    with_us.push_back(us_between(t1, t2));
    single_us.push_back(us_between(t2, t3));
  }
  std::vector<double> added(plain_us.size()), added_single(plain_us.size());
  for (std::size_t i = 0; i < added.size(); ++i) {
    added[i] = with_us[i] - plain_us[i];
    added_single[i] = single_us[i] - plain_us[i];
  }
  return {{"check_frame", model.frame(world.check_frame(0)).name},
          {"bodies", world.checked_bodies(0).size()},
          {"cycle_us", stats(plain_us, 2)},
          {"with_sensor_us", stats(with_us, 2)},
          {"added_us", stats(added, 2)},
          {"added_without_clusters_us", stats(added_single, 2)},
          {"cluster_cleared", last.cluster_cleared},
          {"full_volumes", last.full_volumes},
          {"full_volumes_without_clusters", last_single.full_volumes},
          {"min_distance", last.min_distance},
          {"verdict", last.verdict == Verdict::Stop ? "STOP" : "SAFE"},
          {"verdict_without_clusters", last_single.verdict == Verdict::Stop ? "STOP" : "SAFE"}};
}

json agreement(const std::vector<CloudDistance>& k, const std::vector<double>& brute, const FclRun& fcl, double tightness) {
  double gap = 0.0, over = 0.0, fcl_err = 0.0;
  int certified = 0;
  for (std::size_t i = 0; i < k.size(); ++i) {
    // Certified: never above the exact distance (1e-9 m for the reference's own rounding).
    if (k[i].distance <= brute[i] + 1e-9) ++certified;
    over = std::max(over, k[i].distance - brute[i]);
    gap = std::max(gap, brute[i] - k[i].distance);
    if (fcl.available) fcl_err = std::max(fcl_err, std::abs(fcl.distance[i] - brute[i]));
  }
  json j = {{"bodies", k.size()},
            {"certified_bodies", certified},
            {"max_above_brute_m", over},
            {"max_below_brute_m", gap},
            {"tightness_m", tightness},
            {"within_tightness", gap <= tightness}};
  j["fcl_max_abs_err_m"] = fcl.available ? json(fcl_err) : json(nullptr);
  return j;
}

}  // namespace

json run_cloud_bench(const Model& model, const State& state, const WorkspaceOptions& workspace, const CloudBenchOptions& options) {
  require(options.reps >= 1 && options.cycles >= 1, "cloud bench: --cloud-reps and --cycles must be at least 1");
  const std::vector<std::string> frames = options.frames.empty() ? default_frames() : options.frames;
  require(!frames.empty(), "cloud bench: no frames (tests/data/sensors not found; give --cloud-frame)");
  const double h = options.resolution, pr = options.point_radius;
  const double safety = model.safety_distance() > 0.0 ? model.safety_distance() : kDefaultSafety;

  // The robot's root-frame volumes: the row's sweep with no environment pair lifted, so
  // every moving body is swept down to the root (where table, shelf and wall are).
  WorkspaceOptions wo = workspace;
  wo.lift_fixed_bodies = false;
  Workspace ws(model, wo);
  {
    const CycleResult c = run_cycle(model, state, ws);
    if (c.error != StateError::None) throw Error(describe_error(model, c));
  }
  const Bodies bodies = moving_bodies(model, ws);
  std::vector<Ssch> volumes;
  for (std::size_t k = 0; k < bodies.index.size(); ++k) {
    const SschView v = ws.volume(bodies.index[k], bodies.level[k]);
    volumes.push_back(Ssch{{v.points.begin(), v.points.end()}, v.radius});
  }
  // What the cloud step adds to the sweep: the root-frame volumes (no lifting) against
  // the row's own sweep (lifting as the row has it).
  std::vector<double> sweep_every, sweep_checked;
  {
    Workspace checked(model, workspace);
    const int n = std::max(20, std::min(options.cycles, 500));
    for (int i = 0; i < n; ++i) {
      const auto t0 = Clock::now();
      compute_motions(model, state, ws, nullptr);
      sweep(model, ws);
      const auto t1 = Clock::now();
      compute_motions(model, state, checked, nullptr);
      sweep(model, checked);
      const auto t2 = Clock::now();
      sweep_every.push_back(us_between(t0, t1));
      sweep_checked.push_back(us_between(t1, t2));
    }
  }

  Ingest ingest;
  const Camera camera;
  ingest.X_check_sensor = camera.X_world_camera();
  ingest.build = {h, pr};
  // Filters as a sensor feed would set them: a region of interest (the room in front of
  // the robot), the floor, and the robot's own points (its swept volumes, a superset of
  // the bodies at capture).
  RegionBox region;
  region.X_cloud_box.translation() = Vec3(1.5, 0.0, 1.25);
  region.half_extents = Vec3(3.0, 3.0, 1.25);
  ingest.filter.region = region;
  ingest.filter.ground = GroundFilter{Vec3::UnitZ(), 0.0, 0.02};
  ingest.filter.self_bodies = volumes;
  ingest.filter.self_padding = 0.02;

  json out;
  out["frames"] = json::array();
  std::vector<double> decode_pcd, decode_tiff, ingest_all, filter_all, rebuild_all, filter_no_self;
  std::vector<Vec3> sensor0, kept0;
  std::string tiff_error;
  const int decode_reps = std::max(3, options.reps / 3);
  for (const std::string& path : frames) {
    PointCloud pc;
    std::vector<double> dp, dt, in;
    for (int r = 0; r < decode_reps; ++r) {
      const auto t0 = Clock::now();
      pc = read_pcd(path);
      dp.push_back(ms_between(t0, Clock::now()));
    }
    const std::string tiff = depth_image_of(path);
    if (!tiff.empty() && tiff_error.empty()) {
      const DepthIntrinsics K{640, 480, 525.0, 525.0, 320.0, 240.0, {}};
      try {
        for (int r = 0; r < decode_reps; ++r) {
          const auto t0 = Clock::now();
          const PointCloud d = read_depth_image(tiff, K, DepthOptions{0.001, 0.0, 1e9});
          dt.push_back(ms_between(t0, Clock::now()));
          g_sink = g_sink + static_cast<double>(d.points.size());
        }
      } catch (const std::exception& e) {
        tiff_error = e.what();
        dt.clear();
      }
    }
    ingest.run(pc.points);  // warm: the buffers reach their size
    for (int r = 0; r < options.reps; ++r) {
      in.push_back(ingest.run(pc.points));
      filter_all.push_back(ingest.filter_ms);
      rebuild_all.push_back(ingest.rebuild_ms);
      filter_no_self.push_back(ingest.filter_without_self_ms(pc.points));
    }
    json f = {{"path", path},
              {"width", pc.width},
              {"height", pc.height},
              {"points", pc.points.size()},
              {"decode_pcd_ms", stats(dp, 3)},
              {"ingest_ms", stats(in, 3)},
              {"non_finite", ingest.stats.non_finite},
              {"outside_region", ingest.stats.outside_region},
              {"ground", ingest.stats.ground},
              {"self_filtered", ingest.stats.self_filtered},
              {"points_used", ingest.stats.points_used}};
    f["decode_tiff_ms"] = dt.empty() ? json(nullptr) : stats(dt, 3);
    if (!tiff.empty()) f["depth_image"] = tiff;
    out["frames"].push_back(f);
    decode_pcd.insert(decode_pcd.end(), dp.begin(), dp.end());
    decode_tiff.insert(decode_tiff.end(), dt.begin(), dt.end());
    ingest_all.insert(ingest_all.end(), in.begin(), in.end());
    if (sensor0.empty()) {
      sensor0 = pc.points;
      kept0 = ingest.kept;
    }
  }
  const ObstacleCloud cloud = ObstacleCloud::build(kept0, ingest.build);
  out["frames"][0]["cells"] = cloud.cells().size();
  const Vec3 cam = camera.position;
  out["camera"] = {{"frame", model.frames()[0].name},
                   {"position", {cam.x(), cam.y(), cam.z()}},
                   {"yaw_deg", camera.yaw_deg},
                   {"pitch_down_deg", camera.pitch_deg},
                   {"about", "room camera 3 m in front of the robot, looking back at it; the scene lies between"}};
  out["filter"] = {{"region_center", {1.5, 0.0, 1.25}}, {"region_half_extents", {3.0, 3.0, 1.25}},
                   {"ground_height", 0.02}, {"self_bodies", volumes.size()}, {"self_padding", 0.02}};
  out["resolution"] = h;
  out["point_radius"] = pr;
  out["tightness"] = cloud.tightness();
  out["decode_ms"] = {{"pcd", stats(decode_pcd, 3)}, {"tiff", decode_tiff.empty() ? json(nullptr) : stats(decode_tiff, 3)}};
  if (!tiff_error.empty()) out["decode_ms"]["tiff_error"] = tiff_error;
  out["ingest_ms"] = stats(ingest_all, 3);
  out["ingest_ms"]["filter_median"] = round_to(median(filter_all), 3);
  out["ingest_ms"]["rebuild_median"] = round_to(median(rebuild_all), 3);
  out["ingest_ms"]["filter_without_self_median"] = round_to(median(filter_no_self), 3);
  out["ingest_ms"]["target"] = kIngestTargetMs;

  // Per cycle, on the first frame.
  const CheckTimes check = time_checks(model, state, ws, bodies, cloud, safety, options.cycles, true);
  const auto b0 = Clock::now();
  const std::vector<double> brute = brute_force(volumes, kept0, pr);
  const double brute_ms = ms_between(b0, Clock::now());
  const FclRun fcl = options.baselines ? run_fcl(kept0, h, pr, volumes, 5) : FclRun{false, "not run (--no-baselines)"};

  const double exact_us = median(check.exact_us), verdict_us = median(check.verdict_us);
  double min_d = kInf;
  for (const CloudDistance& d : check.exact) min_d = std::min(min_d, d.distance);
  out["cycle"] = {{"bodies", bodies.index.size()},
                  {"model_bodies", model.bodies().size()},
                  {"moving_bodies_skipped", bodies.skipped},
                  {"stop_above", safety},
                  {"exact_us", stats(check.exact_us, 2)},
                  {"verdict_us", stats(check.verdict_us, 2)},
                  {"cells_checked_exact", check.cells_exact},
                  {"cells_checked_verdict", check.cells_verdict},
                  {"nodes_visited_exact", check.nodes_exact},
                  {"nodes_visited_verdict", check.nodes_verdict},
                  {"min_distance", min_d},
                  {"sweep_root_us", round_to(median(sweep_every), 2)},
                  {"sweep_row_us", round_to(median(sweep_checked), 2)},
                  {"target_us", kCycleTargetUs}};
  out["brute_force"] = {{"cycle_ms", round_to(brute_ms, 2)}, {"points", kept0.size()}};
  out["fcl"] = {{"available", fcl.available}};
  if (fcl.available) {
    out["fcl"]["cycle_us"] = round_to(fcl.cycle_us, 1);
    out["fcl"]["build_ms"] = round_to(fcl.build_ms, 2);
    out["fcl"]["leaves"] = fcl.leaves;
    out["fcl"]["ratio_exact"] = round_to(fcl.cycle_us / exact_us, 1);
    out["fcl"]["ratio_verdict"] = round_to(fcl.cycle_us / verdict_us, 1);
  } else {
    out["fcl"]["reason"] = fcl.reason;
  }
  out["agreement"] = agreement(check.exact, brute, fcl, cloud.tightness());
  int verdict_certified = 0;
  for (std::size_t k = 0; k < check.verdict.size(); ++k) verdict_certified += check.verdict[k].distance <= brute[k] + 1e-9;
  out["agreement"]["verdict_certified_bodies"] = verdict_certified;
  // The sensor in the whole cycle: the room camera (checked in the root) and, on a model
  // with a head, the head camera seeing the same frame (checked below the mobile base).
  {
    json sensed = json::array();
    SensorSpec room;
    room.name = "room camera";
    room.frame = model.frames()[0].name;
    room.X_frame_sensor = camera.X_world_camera();
    room.cells = {h, pr};
    SensedWorld room_world(model, {room});
    room_world.feed(0).ingest(sensor0, state, 0.0);
    json r = time_sensed_cycle(model, state, workspace, room_world, safety, options.cycles);
    r["sensor"] = room.name;
    sensed.push_back(r);
    const fs::path head = fs::path(KINSWEEP_SOURCE_DIR) / "models/justin_like/head_camera.json";
    if (model.find_frame("head") >= 0 && fs::exists(head)) {
      CloudOptions co;
      co.cloud = frames[0];
      co.camera = head.string();
      co.resolution = h;
      co.point_radius = pr;
      LoadedCloud loaded = load_cloud(model, state, co);
      json t = time_sensed_cycle(model, state, workspace, *loaded.world, safety, options.cycles);
      t["sensor"] = "head camera";
      sensed.push_back(t);
      // A STOP cycle need not find every body's distance: the budget bounds the step, and
      // the bodies past it keep certified lower bounds.
      json b = time_sensed_cycle(model, state, workspace, *loaded.world, safety, options.cycles, kCycleTargetUs);
      b["sensor"] = "head camera, " + std::to_string(static_cast<int>(kCycleTargetUs)) + " us budget";
      sensed.push_back(b);
    }
    out["sensed_cycle"] = sensed;
  }
  out["bodies"] = json::array();
  for (std::size_t k = 0; k < bodies.index.size(); ++k) {
    json b = {{"name", bodies.name[k]},
              {"points", volumes[k].points.size()},
              {"kinsweep", check.exact[k].distance},
              {"kinsweep_verdict", check.verdict[k].distance},
              {"verdict_exact", check.verdict[k].exact},
              {"cells_checked", check.exact[k].cells_checked},
              {"nodes_visited", check.exact[k].nodes_visited},
              {"brute_force", brute[k]}};
    b["fcl"] = fcl.available ? json(fcl.distance[k]) : json(nullptr);
    out["bodies"].push_back(b);
  }

  if (options.scaling) {
    std::mt19937 rng(12345);
    const std::vector<Vec3> base = finite_points(sensor0);
    json pts = json::array();
    const int cyc = std::max(20, std::min(options.cycles, 300));
    for (std::size_t n : {std::size_t{1000}, std::size_t{3000}, std::size_t{10000}, std::size_t{30000}, std::size_t{100000},
                          std::size_t{300000}, std::size_t{1000000}}) {
      const std::vector<Vec3> p = resample(base, n, 0.005, rng);
      Ingest sc;
      sc.X_check_sensor = ingest.X_check_sensor;
      sc.build = ingest.build;
      sc.filter = ingest.filter;
      sc.run(p);
      const int reps = std::clamp(static_cast<int>(3e6 / static_cast<double>(n)), 3, options.reps);
      std::vector<double> t, tf, tr;
      for (int r = 0; r < reps; ++r) {
        t.push_back(sc.run(p));
        tf.push_back(sc.filter_ms);
        tr.push_back(sc.rebuild_ms);
      }
      const ObstacleCloud c = ObstacleCloud::build(sc.kept, sc.build);
      const CheckTimes ct = time_checks(model, state, ws, bodies, c, safety, cyc, false);
      pts.push_back({{"points", n},
                     {"points_used", sc.stats.points_used},
                     {"cells", c.cells().size()},
                     {"ingest_ms", round_to(median(t), 3)},
                     {"filter_ms", round_to(median(tf), 3)},
                     {"rebuild_ms", round_to(median(tr), 3)},
                     {"exact_us", round_to(median(ct.exact_us), 2)},
                     {"verdict_us", round_to(median(ct.verdict_us), 2)},
                     {"cells_checked_exact", ct.cells_exact},
                     {"nodes_visited_exact", ct.nodes_exact}});
    }
    json res = json::array();
    for (double hr : {0.01, 0.02, 0.05, 0.1}) {
      Ingest sc;
      sc.X_check_sensor = ingest.X_check_sensor;
      sc.build = {hr, pr};
      sc.filter = ingest.filter;
      sc.run(sensor0);
      std::vector<double> t;
      for (int r = 0; r < std::max(3, options.reps / 2); ++r) t.push_back(sc.run(sensor0));
      const ObstacleCloud c = ObstacleCloud::build(sc.kept, sc.build);
      const CheckTimes ct = time_checks(model, state, ws, bodies, c, safety, cyc, false);
      const FclRun f = options.baselines ? run_fcl(sc.kept, hr, pr, volumes, 3) : FclRun{};
      double gap = 0.0;
      bool certified = true;
      for (std::size_t k = 0; k < brute.size(); ++k) {
        gap = std::max(gap, brute[k] - ct.exact[k].distance);
        certified &= ct.exact[k].distance <= brute[k] + 1e-9;
      }
      json row = {{"resolution", hr},
                  {"cells", c.cells().size()},
                  {"ingest_ms", round_to(median(t), 3)},
                  {"exact_us", round_to(median(ct.exact_us), 2)},
                  {"verdict_us", round_to(median(ct.verdict_us), 2)},
                  {"max_below_brute_m", gap},
                  {"tightness_m", c.tightness()},
                  {"certified", certified}};
      row["fcl_us"] = f.available ? json(round_to(f.cycle_us, 1)) : json(nullptr);
      row["fcl_build_ms"] = f.available ? json(round_to(f.build_ms, 1)) : json(nullptr);
      res.push_back(row);
    }
    out["scaling"] = {{"points", pts}, {"resolution", res}, {"check_cycles", cyc}};
  }
  return out;
}

void print_cloud_bench(const json& c) {
  std::printf("\nSensed cloud (%zu frames, resolution %.3f m, point radius %.3f m, tightness %.4f m)\n", c["frames"].size(),
              c["resolution"].get<double>(), c["point_radius"].get<double>(), c["tightness"].get<double>());
  const json& cam = c["camera"];
  std::printf("camera in %s at (%.2f, %.2f, %.2f), yaw %.0f deg, %.0f deg down\n", cam["frame"].get<std::string>().c_str(),
              cam["position"][0].get<double>(), cam["position"][1].get<double>(), cam["position"][2].get<double>(),
              cam["yaw_deg"].get<double>(), cam["pitch_down_deg"].get<double>());
  for (const json& f : c["frames"])
    std::printf("  %s: %zux%zu, %zu points used (non-finite %zu, outside %zu, ground %zu, self %zu)\n",
                fs::path(f["path"].get<std::string>()).filename().c_str(), f["width"].get<std::size_t>(),
                f["height"].get<std::size_t>(), f["points_used"].get<std::size_t>(), f["non_finite"].get<std::size_t>(),
                f["outside_region"].get<std::size_t>(), f["ground"].get<std::size_t>(), f["self_filtered"].get<std::size_t>());
  const auto ms = [](const json& s) { return s.is_null() ? std::string("-") : std::to_string(s["median"].get<double>()).substr(0, 6); };
  const json& in = c["ingest_ms"];
  std::printf("\n%-44s %10s %10s\n", "", "median", "p99");
  std::printf("%-44s %10s %10s\n", "decode PCD [ms] (not in ingest)", ms(c["decode_ms"]["pcd"]).c_str(),
              std::to_string(c["decode_ms"]["pcd"]["p99"].get<double>()).substr(0, 6).c_str());
  std::printf("%-44s %10s\n", "decode depth TIFF [ms] (not in ingest)", ms(c["decode_ms"]["tiff"]).c_str());
  std::printf("%-44s %10.3f %10.3f   (target <= %.0f ms)\n", "ingest: filter+rebuild [ms]", in["median"].get<double>(),
              in["p99"].get<double>(), in["target"].get<double>());
  std::printf("%-44s %10.3f / %.3f   (filter without the self filter %.3f)\n", "  of which transform+filter / rebuild",
              in["filter_median"].get<double>(), in["rebuild_median"].get<double>(),
              in["filter_without_self_median"].get<double>());
  const json& cy = c["cycle"];
  std::printf("%-44s %10.2f %10.2f   (target <= %.0f us)\n",
              ("cycle check, " + std::to_string(cy["bodies"].get<int>()) + " bodies, exact [us]").c_str(),
              cy["exact_us"]["median"].get<double>(), cy["exact_us"]["p99"].get<double>(), cy["target_us"].get<double>());
  std::printf("%-44s %10.2f %10.2f\n", ("cycle check, verdict (stop_above " + std::to_string(cy["stop_above"].get<double>()).substr(0, 4) + " m) [us]").c_str(),
              cy["verdict_us"]["median"].get<double>(), cy["verdict_us"]["p99"].get<double>());
  std::printf("%-44s %10.2f   (the row's own sweep: %.2f)\n", "sweep with the root-frame volumes [us]", cy["sweep_root_us"].get<double>(),
              cy["sweep_row_us"].get<double>());
  if (c.contains("sensed_cycle"))
    for (const json& sc : c["sensed_cycle"])
      std::printf("%-44s %10.2f %10.2f   (cycle %.2f -> %.2f us; %d of %d cleared by clusters, %d full check-frame "
                  "volumes; %s; each body on its own: %.2f us)\n",
                  ("sensor in the cycle, " + sc["sensor"].get<std::string>() + " in " + sc["check_frame"].get<std::string>() +
                   " [us]").c_str(),
                  sc["added_us"]["median"].get<double>(), sc["added_us"]["p99"].get<double>(),
                  sc["cycle_us"]["median"].get<double>(), sc["with_sensor_us"]["median"].get<double>(),
                  sc["cluster_cleared"].get<int>(), sc["bodies"].get<int>(), sc["full_volumes"].get<int>(),
                  sc["verdict"].get<std::string>().c_str(), sc["added_without_clusters_us"]["median"].get<double>());
  const json& f = c["fcl"];
  if (f["available"].get<bool>())
    std::printf("%-44s %10.1f   (%.1fx exact, %.1fx verdict; OcTree build %.1f ms, %zu leaves)\n", "FCL OcTree distance, same bodies [us]",
                f["cycle_us"].get<double>(), f["ratio_exact"].get<double>(), f["ratio_verdict"].get<double>(),
                f["build_ms"].get<double>(), f["leaves"].get<std::size_t>());
  else
    std::printf("FCL OcTree distance: unavailable: %s\n", f["reason"].get<std::string>().c_str());
  std::printf("%-44s %10.1f   (%zu points)\n", "brute force, every point ball [ms]", c["brute_force"]["cycle_ms"].get<double>(),
              c["brute_force"]["points"].get<std::size_t>());
  const json& a = c["agreement"];
  std::printf("\nnearest body %.4f m; kinsweep <= brute force for %d of %d bodies (by at most %.2e m above); at most %.4f m below it "
              "(tightness %.4f m)",
              cy["min_distance"].get<double>(), a["certified_bodies"].get<int>(), a["bodies"].get<int>(),
              a["max_above_brute_m"].get<double>(), a["max_below_brute_m"].get<double>(), a["tightness_m"].get<double>());
  if (!a["fcl_max_abs_err_m"].is_null()) std::printf("; FCL's largest error %.4f m", a["fcl_max_abs_err_m"].get<double>());
  std::printf("\n");
  if (c.contains("scaling")) {
    std::printf("\nScaling against points (resolution %.3f m):\n%10s %10s %8s %10s %10s %10s %10s\n", c["resolution"].get<double>(),
                "points", "used", "cells", "ingest ms", "rebuild ms", "exact us", "verdict us");
    for (const json& r : c["scaling"]["points"])
      std::printf("%10zu %10zu %8zu %10.3f %10.3f %10.2f %10.2f\n", r["points"].get<std::size_t>(), r["points_used"].get<std::size_t>(),
                  r["cells"].get<std::size_t>(), r["ingest_ms"].get<double>(), r["rebuild_ms"].get<double>(),
                  r["exact_us"].get<double>(), r["verdict_us"].get<double>());
    std::printf("\nScaling against resolution (first frame):\n%10s %8s %10s %10s %10s %10s %12s %10s\n", "h [m]", "cells",
                "ingest ms", "exact us", "verdict us", "FCL us", "below brute", "tightness");
    for (const json& r : c["scaling"]["resolution"])
      std::printf("%10.3f %8zu %10.3f %10.2f %10.2f %10s %12.4f %10.4f\n", r["resolution"].get<double>(), r["cells"].get<std::size_t>(),
                  r["ingest_ms"].get<double>(), r["exact_us"].get<double>(), r["verdict_us"].get<double>(),
                  r["fcl_us"].is_null() ? "-" : std::to_string(r["fcl_us"].get<double>()).substr(0, 8).c_str(),
                  r["max_below_brute_m"].get<double>(), r["tightness_m"].get<double>());
  }
}

}  // namespace kinsweep::cli
