// The independent check of `kinsweep sweep --json` on every bundled robot: random
// states, then brute force. Sampled configurations inside the intervals are pushed
// through forward kinematics; every collision point must lie inside its reported
// volume in every frame, and every reported pair distance must equal the exact SSCH
// distance of the two reported volumes and be at most every sampled true distance.
#include <gtest/gtest.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "support/sampling.hpp"

namespace kinsweep {
namespace {

using json = nlohmann::json;
using namespace kinsweep::testing;

struct Robot {
  const char* urdf;
  const char* srdf;
};

const Robot kRobots[] = {
    {"panda/panda.urdf", "panda/panda.srdf"},
    {"panda/panda_primitives.urdf", ""},
    {"panda/panda.fitted.yaml", ""},  // `kinsweep fit` output: fitted SSCHs, the SRDF named inside
    {"ur5/ur5.urdf", "ur5/ur5.srdf"},
    {"stretch/stretch_re2.urdf", "stretch/stretch_description_standard.srdf"},
    {"talos/talos.urdf", "talos/talos.srdf"},
    {"justin_like/justin_like.urdf", ""},
    {"ur5/ur5.fitted.yaml", ""},
    {"stretch/stretch_re2.fitted.yaml", ""},
    {"talos/talos.fitted.yaml", ""},
};

std::string data(const std::string& rel) { return std::string(KINSWEEP_TEST_DATA) + "/" + rel; }

json random_state(Rng& rng, const Model& model) {
  json joints = json::object();
  for (const Input& in : model.inputs()) {
    if (in.kind == InputKind::OneDof) {
      const Interval lim = in.limits.value_or(Interval{-M_PI, M_PI});
      const double w = std::min(lim.width(), (rng() % 6 == 0) ? 0.0 : uniform(rng, 0, 0.3));
      const double lo = lim.lo + uniform(rng, 0, 1) * (lim.width() - w);
      joints[in.name] = {{"interval", {lo, lo + w}}};
    } else if (in.kind == InputKind::Planar) {
      const double s0 = uniform(rng, -0.3, 0.3), a0 = uniform(rng, -0.2, 0.2);
      joints[in.name] = {{"pose", {uniform(rng, -0.2, 0.2), uniform(rng, -0.2, 0.2), uniform(rng, -1, 1)}},
                         {"position_error", uniform(rng, 0, 0.03)},
                         {"angle_error", uniform(rng, 0, 0.03)},
                         {"s", {s0, s0 + uniform(rng, 0, 0.1)}},
                         {"alpha", {a0, a0 + uniform(rng, 0, 0.1)}}};
    }
  }
  return {{"joints", joints}};
}

std::vector<Vec3> points_of(const json& volume) {
  std::vector<Vec3> p;
  for (const json& x : volume["points"]) p.emplace_back(x[0].get<double>(), x[1].get<double>(), x[2].get<double>());
  return p;
}

Vec3 centroid(const std::vector<Vec3>& points) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : points) c += x;
  return c / static_cast<double>(points.size());
}

// The diagonal of the points' bounding box.
double extent(const std::vector<Vec3>& points) {
  Vec3 lo = points.front(), hi = points.front();
  for (const Vec3& x : points) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  return (hi - lo).norm();
}

class SweepCheck : public ::testing::TestWithParam<Robot> {};

TEST_P(SweepCheck, ReportedVolumesAndDistancesAreConservativeAndExact) {
  const Robot robot = GetParam();
  LoadOptions options;
  if (*robot.srdf) options.srdf = data(robot.srdf);
  std::vector<std::string> warnings;
  options.warnings = &warnings;
  const Model model = load_model(data(robot.urdf), options);
  Rng rng(7 + std::hash<std::string>{}(robot.urdf) % 1000);
  long point_checks = 0, pair_checks = 0, near = 0, caught = 0;
  for (int trial = 0; trial < 2; ++trial) {
    const json state_doc = random_state(rng, model);
    const std::string state_path = write_temp("state.json", state_doc.dump());
    const CliRun run = run_cli("sweep " + data(robot.urdf) + (*robot.srdf ? " --srdf " + data(robot.srdf) : "") +
                               " --state " + state_path + " --json");
    ASSERT_TRUE(run.exit_code == 0 || run.exit_code == 3) << run.err;
    const json out = json::parse(run.out);
    ASSERT_EQ(out["bodies"].size(), model.bodies().size());

    // The motions the CLI used, from the same state, for brute-force sampling.
    const State state = parse_state(state_doc, model);
    Workspace ws(model);
    ASSERT_EQ(compute_motions(model, state, ws, nullptr), StateError::None);
    const auto joints = model.joints();

    // 1. Every collision point of every body, in every sampled configuration, inside
    //    its reported volume in every frame on the way to the root.
    for (int s = 0; s < 6; ++s) {
      std::vector<Isometry> config(joints.size());
      for (std::size_t j = 0; j < joints.size(); ++j) config[j] = sample_joint(rng, joints[j], ws.motions()[j]);
      for (std::size_t b = 0; b < model.bodies().size(); ++b) {
        const Body& body = model.bodies()[b];
        const json& volumes = out["bodies"][b]["volumes"];
        const auto path = model.body_path(BodyIndex(static_cast<int>(b)));
        ASSERT_EQ(volumes.size(), path.size());
        for (std::size_t level = 0; level < path.size(); ++level) {
          ASSERT_EQ(volumes[level]["frame"], model.frames()[path[level]].name);
          const std::vector<Vec3> hull = points_of(volumes[level]);
          const double radius = volumes[level]["radius"].get<double>();
          for (int k = 0; k < 4; ++k) {
            const Vec3 p_body = k < 2 ? body.shape.points[rng() % body.shape.points.size()] : sample_body_point(rng, body.shape);
            const Vec3 p = forward(model, path, static_cast<int>(level), config, p_body);
            const double d = reference_point_hull_distance(hull, p).distance;
            ASSERT_LE(d - radius, 1e-9 * (1 + radius)) << robot.urdf << " body " << body.name << " frame "
                                                       << volumes[level]["frame"];
            // Within 2 % of the volume's size (its radius and its hull's extent) of the boundary.
            const double size = radius + extent(hull);
            near += d - radius > -0.02 * size;
            // Negative control: the volume scaled by 0.9 about its centroid must miss some
            // samples, or the check could not fail (p is in it iff c + (p − c)/0.9 is in V).
            const Vec3 c = centroid(hull);
            caught += reference_point_hull_distance(hull, c + (p - c) / 0.9).distance > radius;
            ++point_checks;
          }
        }
      }
    }

    // 2. Pair distances: exact for the reported volumes, and below the true distances.
    const json& pairs = out["pairs"];
    ASSERT_EQ(pairs.size(), model.pairs().size());
    for (int k = 0; k < 25 && !pairs.empty(); ++k) {
      const std::size_t p = rng() % pairs.size();
      const BodyPair& bp = model.pairs()[p];
      ASSERT_EQ(pairs[p]["a"], model.bodies()[bp.a].name);
      const auto volume_in = [&](int body) -> const json& {
        if (pairs[p].contains("lifted") && pairs[p]["lifted"]["body"] == model.bodies()[body].name)
          return pairs[p]["lifted"];  // swept up into the pair's frame
        for (const json& v : out["bodies"][body]["volumes"])
          if (v["frame"] == pairs[p]["frame"]) return v;
        throw std::runtime_error("pair frame not on the body's path");
      };
      const json& va = volume_in(bp.a);
      const json& vb = volume_in(bp.b);
      const double exact = std::max(0.0, reference_hull_distance(points_of(va), points_of(vb)).distance -
                                             va["radius"].get<double>() - vb["radius"].get<double>());
      const double reported = pairs[p]["distance"].get<double>();
      EXPECT_NEAR(reported, exact, 1e-9 * (1 + exact)) << robot.urdf << " pair " << pairs[p].dump();
      // True distance of the two static bodies in one sampled configuration.
      std::vector<Isometry> config(joints.size());
      for (std::size_t j = 0; j < joints.size(); ++j) config[j] = sample_joint(rng, joints[j], ws.motions()[j]);
      const auto place = [&](BodyIndex body) {
        const auto path = model.body_path(body);
        const int level = static_cast<int>(std::find(path.begin(), path.end(), bp.frame) - path.begin());
        std::vector<Vec3> pts;  // in the common frame
        for (const Vec3& x : model.bodies()[body].shape.points) pts.push_back(forward(model, path, level, config, x));
        return pts;
      };
      const double truth = std::max(0.0, reference_hull_distance(place(bp.a), place(bp.b)).distance -
                                             model.bodies()[bp.a].shape.radius - model.bodies()[bp.b].shape.radius);
      EXPECT_LE(reported, truth + 1e-9) << robot.urdf << " pair " << pairs[p].dump();
      ++pair_checks;
    }
  }
  std::printf("%s: %ld point checks (%.1f %% within 2 %% of the boundary, %.1f %% outside the shrunk volume), %ld pair "
              "checks\n",
              robot.urdf, point_checks, 100.0 * double(near) / double(point_checks),
              100.0 * double(caught) / double(point_checks), pair_checks);
  // Not vacuous: every body in every frame was sampled, and the samples reach the boundary.
  long levels = 0;
  for (std::size_t b = 0; b < model.bodies().size(); ++b) levels += long(model.body_path(BodyIndex(static_cast<int>(b))).size());
  EXPECT_EQ(point_checks, 2 * 6 * 4 * levels);
  EXPECT_EQ(pair_checks, model.pairs().empty() ? 0 : 2 * 25);
  // Measured on the ten robots: 10–63 % near the boundary, 11–56 % outside the shrunk volume.
  EXPECT_GE(double(near), 0.05 * double(point_checks));
  EXPECT_GE(double(caught), 0.05 * double(point_checks));
}

INSTANTIATE_TEST_SUITE_P(Robots, SweepCheck, ::testing::ValuesIn(kRobots), [](const auto& info) {
  std::string n = info.param.urdf;
  n = n.substr(n.find('/') + 1);
  n = n.substr(0, n.rfind('.'));
  std::replace(n.begin(), n.end(), '.', '_');
  return n;
});

}  // namespace
}  // namespace kinsweep
