// Static distance Jacobians: central finite differences on random configurations of
// every shared robot, random trees and a floating base (non-differentiable samples
// detected and counted), a closed form, the flags where d has no gradient, bad
// configurations, no allocation.
#include <gtest/gtest.h>

#include <random>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/joints/operation_registry.hpp"
#include "kinsweep/monitor/batch.hpp"
#include "kinsweep/monitor/distance_jacobian.hpp"
#include "kinsweep/monitor/frame_poses.hpp"
#include "support/allocation_count.hpp"
#include "support/random_tree.hpp"
#include "support/sampling.hpp"

namespace kinsweep {
namespace {

using testing::Rng;
using testing::uniform;

// A random configuration: 1-DOF inputs within their limits ([-π, π] without), poses
// within 1 m and any heading.
std::vector<double> random_configuration(Rng& rng, const Model& model) {
  std::vector<double> q;
  for (const Input& input : model.inputs()) {
    if (input.kind == InputKind::OneDof) {
      const Interval l = input.limits.value_or(Interval{-M_PI, M_PI});
      q.push_back(uniform(rng, std::max(l.lo, -M_PI), std::min(l.hi, M_PI)));
      continue;
    }
    const int n = input.kind == InputKind::Planar ? 3 : 6;
    for (int k = 0; k < n; ++k) q.push_back(k < (n == 3 ? 2 : 3) ? uniform(rng, -1, 1) : uniform(rng, -M_PI, M_PI));
  }
  return q;
}

struct FdStats {
  long candidates = 0;     // (configuration, pair) samples with a defined gradient
  long checked = 0;        // ... whose every coordinate passed the differentiability test
  long skipped = 0;        // ... where d is not smooth within the step (detected)
  long penetration = 0, not_unique = 0, not_converged = 0;  // samples flagged undefined
  long entries = 0;        // gradient entries compared
  double worst = 0.0;      // worst relative error of a checked sample
};

// Central differences of every pair's distance, each coordinate at steps h and h/2.
// A sample counts as non-differentiable (skipped, not failed) when a perturbed
// configuration is not Defined or the two steps disagree: a feature change within h.
void check_against_differences(const Model& model, JacobianWorkspace& jws, JacobianWorkspace& fd,
                               const std::vector<double>& q, FdStats& stats) {
  ASSERT_EQ(distance_jacobians(model, q, jws).error, StateError::None);
  const std::size_t n = jws.coordinates(), pairs = model.pairs().size();
  // The distances themselves: GJK from scratch on the bodies placed by frame_poses.
  const std::vector<Isometry> X_root_frame = frame_poses(model, configuration_state(model, q));
  for (std::size_t p = 0; p < pairs; ++p) {
    const PairJacobian& r = jws.pairs()[p];
    if (r.status != JacobianStatus::Defined) continue;
    const Body& a = model.bodies()[model.pairs()[p].a];
    const Body& b = model.bodies()[model.pairs()[p].b];
    const Ssch sa = transformed(X_root_frame[a.frame], a.shape), sb = transformed(X_root_frame[b.frame], b.shape);
    EXPECT_NEAR(r.distance, ssch_distance(sa.view(), sb.view()).distance, 1e-10) << a.name << " - " << b.name;
    EXPECT_NEAR((r.p_root_a - r.p_root_b).norm(), r.distance, 1e-10);
  }
  // Rounding of d (~1e-16 m) over the step stays near 1e-11, and the truncation error
  // (h^2/6 times the third derivative) as small for the curvatures met here.
  const double h = 1e-5;
  // diff[s][p * n + k]: the central difference of pair p along k with step h / (s + 1).
  std::vector<double> diff[2] = {std::vector<double>(pairs * n), std::vector<double>(pairs * n)};
  std::vector<char> smooth(pairs * n, 1);
  std::vector<double> x = q;
  for (std::size_t k = 0; k < n; ++k) {
    for (int s = 0; s < 2; ++s) {
      const double step = h / (s + 1);
      std::vector<double> d_plus(pairs), d_minus(pairs);
      for (int sign : {1, -1}) {
        x[k] = q[k] + sign * step;
        ASSERT_EQ(distance_jacobians(model, x, fd).error, StateError::None);
        for (std::size_t p = 0; p < pairs; ++p) {
          const PairJacobian& r = fd.pairs()[p];
          if (r.status != JacobianStatus::Defined) smooth[p * n + k] = 0;
          (sign > 0 ? d_plus : d_minus)[p] = r.distance;
        }
      }
      x[k] = q[k];
      for (std::size_t p = 0; p < pairs; ++p) diff[s][p * n + k] = (d_plus[p] - d_minus[p]) / (2 * step);
    }
  }
  const double floor = 1e-3;  // [m/rad, m/m]: entries below it are compared absolutely
  for (const PairIndex p : indices<PairIndex>(pairs)) {
    const JacobianStatus status = jws.pairs()[p].status;
    if (status != JacobianStatus::Defined) {
      stats.penetration += status == JacobianStatus::Penetration;
      stats.not_unique += status == JacobianStatus::NotUnique;
      stats.not_converged += status == JacobianStatus::NotConverged;
      for (double g : jws.gradient(p)) EXPECT_TRUE(std::isnan(g)) << "no value where undefined";
      continue;
    }
    ++stats.candidates;
    bool ok = true;
    for (std::size_t k = 0; k < n; ++k) {
      const double d1 = diff[0][p * n + k], d2 = diff[1][p * n + k];
      const double scale = std::max({std::abs(d1), std::abs(d2), floor});
      if (!smooth[p * n + k] || std::abs(d1 - d2) > 2e-7 * scale) ok = false;
    }
    if (!ok) {
      ++stats.skipped;
      continue;
    }
    ++stats.checked;
    const auto g = jws.gradient(p);
    for (std::size_t k = 0; k < n; ++k) {
      const double fdk = diff[1][p * n + k];
      const double err = std::abs(g[k] - fdk) / std::max({std::abs(g[k]), std::abs(fdk), floor});
      stats.worst = std::max(stats.worst, err);
      ++stats.entries;
      EXPECT_LE(err, 1e-6) << model.name() << ": pair " << model.bodies()[model.pairs()[p].a].name << " - "
                           << model.bodies()[model.pairs()[p].b].name << ", coordinate " << k << ": analytic " << g[k]
                           << ", differences " << fdk;
    }
  }
}

void expect_mostly_checked(const std::string& what, const FdStats& s, long min_checked) {
  std::printf("%-13s %5ld defined samples: %5ld checked, %3ld skipped (not smooth within the step); "
              "flagged: %4ld penetration, %3ld not unique, %ld not converged; %6ld entries, worst relative error %.1e\n",
              what.c_str(), s.candidates, s.checked, s.skipped, s.penetration, s.not_unique, s.not_converged, s.entries,
              s.worst);
  EXPECT_GE(s.checked, min_checked) << what;
  EXPECT_GE(s.checked, 0.95 * static_cast<double>(s.candidates)) << what << ": too many samples skipped";
}

struct Robot {
  const char* name;
  std::string path;
  int configurations;
};

TEST(DistanceJacobian, MatchesCentralDifferencesOnEveryRobot) {
  const std::string data = KINSWEEP_TEST_DATA;
  const Robot robots[] = {
      {"panda", data + "/panda/panda.fitted.yaml", 20},
      {"ur5", data + "/ur5/ur5.fitted.yaml", 20},
      {"stretch", data + "/stretch/stretch_re2.fitted.yaml", 15},
      {"talos", data + "/talos/talos.fitted.yaml", 4},
      {"justin_like", std::string(KINSWEEP_SOURCE_DIR) + "/models/justin_like/justin_like.yaml", 8},
  };
  Rng rng(14);
  for (const Robot& robot : robots) {
    std::vector<std::string> warnings;
    LoadOptions options;
    options.warnings = &warnings;
    const Model model = load_model(robot.path, options);
    JacobianWorkspace jws(model), fd(model);
    FdStats stats;
    for (int c = 0; c < robot.configurations; ++c)
      check_against_differences(model, jws, fd, random_configuration(rng, model), stats);
    expect_mostly_checked(robot.name, stats, 10 * robot.configurations);
  }
}

// Location + orientation driven by one floating input (6 coordinates), as a URDF
// floating joint expands, an arm on it and obstacles in the room.
Model floating_base() {
  ModelBuilder b("world", "floating");
  ModelBuilder::JointSpec loc{"free/location", JointKind::Location, "world", "free/location"};
  loc.op = make_operation(OperationSpec{"trans3d1"}, Vec3::UnitZ(), std::nullopt);
  loc.child_is_link = false;
  b.add_joint(loc);
  ModelBuilder::JointSpec ori{"free/orientation", JointKind::Orientation, "free/location", "body"};
  ori.op = make_operation(OperationSpec{"rot3d1"}, Vec3::UnitZ(), std::nullopt);
  b.add_joint(ori);
  const Vec3 axis = Vec3(0.3, -0.2, 1.0).normalized();
  b.add_joint({"elbow", JointKind::Revolute, "body", "forearm", Isometry(Eigen::Translation3d(0.3, 0.1, 0.2)), axis,
               Interval{-2, 2}, make_operation(OperationSpec{"circ2"}, axis, Interval{-2, 2})});
  b.add_joint({"slide", JointKind::Prismatic, "world", "carriage", Isometry(Eigen::Translation3d(0, 1.5, 0)),
               Vec3::UnitX(), Interval{-1, 1}, make_operation(OperationSpec{"trans1"}, Vec3::UnitX(), Interval{-1, 1})});
  b.add_input("free", InputKind::Floating, {{"free/location"}, {"free/orientation"}});
  b.add_input("elbow", InputKind::OneDof, {{"elbow"}}, Interval{-2, 2});
  b.add_input("slide", InputKind::OneDof, {{"slide"}}, Interval{-1, 1});
  Rng rng(3);
  const auto blob = [&](const Vec3& c, double size, int count, double radius) {
    Ssch s;
    for (int k = 0; k < count; ++k) s.points.push_back(c + size * Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)));
    s.radius = radius;
    return s;
  };
  b.add_body("body", "body", blob(Vec3::Zero(), 0.15, 8, 0.02));
  b.add_body("forearm", "forearm", blob(Vec3(0.3, 0, 0), 0.1, 6, 0.01));
  b.add_body("pillar", "world", blob(Vec3(1.2, 0, 0), 0.2, 10, 0.0));
  b.add_body("wall", "world", blob(Vec3(0, -1.5, 0), 0.5, 12, 0.05));
  b.add_body("carriage", "carriage", blob(Vec3::Zero(), 0.2, 7, 0.03));
  return b.build();
}

TEST(DistanceJacobian, MatchesCentralDifferencesOnFloatingBasesAndRandomTrees) {
  Rng rng(21);
  {
    const Model model = floating_base();
    ASSERT_EQ(configuration_size(model), 8u);
    JacobianWorkspace jws(model), fd(model);
    FdStats stats;
    for (int c = 0; c < 60; ++c) check_against_differences(model, jws, fd, random_configuration(rng, model), stats);
    expect_mostly_checked("floating base", stats, 150);
  }
  FdStats stats;
  for (int t = 0; t < 40; ++t) {
    const testing::RandomTree tree = testing::make_tree(rng, 6, t % 2 == 1);
    JacobianWorkspace jws(tree.model), fd(tree.model);
    for (int c = 0; c < 3; ++c) check_against_differences(tree.model, jws, fd, random_configuration(rng, tree.model), stats);
  }
  expect_mostly_checked("random trees", stats, 200);
}

// Two balls: a on an arm of length L turning about z, b fixed at (0, c, 0):
// d(q) = |(L cos q, L sin q) − (0, c)| − r_a − r_b, so ∂d/∂q = −L c cos q / |·|.
// A second arm joint above both bodies' common frame gives exactly 0.
TEST(DistanceJacobian, ClosedFormOfTwoBalls) {
  ModelBuilder b("world", "balls");
  const auto circ2 = make_operation(OperationSpec{"circ2"}, Vec3::UnitZ(), std::nullopt);
  b.add_joint({"base", JointKind::Revolute, "world", "shoulder", Isometry::Identity(), Vec3::UnitX(), std::nullopt,
               make_operation(OperationSpec{"circ2"}, Vec3::UnitX(), std::nullopt)});
  b.add_joint({"arm", JointKind::Revolute, "shoulder", "arm", Isometry::Identity(), Vec3::UnitZ(), std::nullopt, circ2});
  b.add_joint({"mount", JointKind::Fixed, "shoulder", "post", Isometry(Eigen::Translation3d(0, 2, 0))});
  b.add_input("base", InputKind::OneDof, {{"base"}});
  b.add_input("arm", InputKind::OneDof, {{"arm"}});
  b.add_body("ball", "arm", Ssch{{Vec3(1.5, 0, 0)}, 0.1});
  b.add_body("post", "post", Ssch{{Vec3::Zero()}, 0.2});
  PairFilter filter;
  filter.skip_adjacent = false;
  b.set_pair_filter(filter);
  const Model model = b.build();
  ASSERT_EQ(model.pairs().size(), 1u);
  JacobianWorkspace jws(model);
  for (const double q : {-2.5, -1.0, 0.0, 0.4, 1.2, 3.0}) {
    const double base = 0.7;
    const std::vector<double> x = {base, q};
    ASSERT_EQ(distance_jacobians(model, x, jws).error, StateError::None);
    const double L = 1.5, c = 2.0, rho = std::hypot(L * std::cos(q), L * std::sin(q) - c);
    const PairJacobian& r = jws.pairs()[0];
    ASSERT_EQ(r.status, JacobianStatus::Defined);
    EXPECT_NEAR(r.distance, rho - 0.3, 1e-14);
    EXPECT_EQ(jws.gradient(PairIndex(0))[0], 0.0) << "a joint above the common frame moves both bodies alike";
    EXPECT_NEAR(jws.gradient(PairIndex(0))[1], -L * c * std::cos(q) / rho, 1e-14);
    EXPECT_NEAR((r.p_root_a - r.p_root_b).norm(), r.distance, 1e-14);
    EXPECT_NEAR(r.n_root_ba.norm(), 1.0, 1e-15);
  }
}

// Flat hulls (4 points in a plane, a lozenge with a large radius, as the fitter makes) and
// boxes at random poses: where the gradient is Defined, its distance is GJK's. A witness
// projected onto a face's plane outside the face would come out nearer.
TEST(DistanceJacobian, DefinedDistancesAreGjksOnFlatHulls) {
  ModelBuilder b("world", "flat");
  b.add_joint({"turn", JointKind::Revolute, "world", "arm", Isometry::Identity(), Vec3::UnitZ(), std::nullopt,
               make_operation(OperationSpec{"circ2"}, Vec3::UnitZ(), std::nullopt)});
  b.add_input("turn", InputKind::OneDof, {{"turn"}});
  std::mt19937_64 rng(20261223);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Ssch lozenge;
  for (const Vec3& p : {Vec3(0.6, 0.05, 0.2), Vec3(0.9, 0.05, 0.2), Vec3(0.9, -0.05, 0.2), Vec3(0.6, -0.05, 0.2)})
    lozenge.points.push_back(p);
  lozenge.radius = 0.064;
  b.add_body("lozenge", "arm", lozenge);
  Ssch box;
  for (int i = 0; i < 8; ++i) box.points.emplace_back(i & 1 ? 0.83 : 0.77, i & 2 ? 0.03 : -0.03, i & 4 ? 0.55 : 0.45);
  b.add_body("box", "world", box);
  PairFilter filter;
  filter.skip_adjacent = false;
  b.set_pair_filter(filter);
  const Model model = b.build();
  JacobianWorkspace jws(model);
  int defined = 0, not_unique = 0;
  for (int k = 0; k < 20000; ++k) {
    const std::vector<double> q = {0.2 * u(rng)};
    ASSERT_EQ(distance_jacobians(model, q, jws).error, StateError::None);
    const PairJacobian& r = jws.pairs()[0];
    const std::vector<Isometry> X = frame_poses(model, configuration_state(model, q));
    const Ssch sa = transformed(X[model.bodies()[0].frame], model.bodies()[0].shape);
    const Ssch sb = transformed(X[model.bodies()[1].frame], model.bodies()[1].shape);
    const double gjk = ssch_distance(sa.view(), sb.view()).distance;
    if (r.status == JacobianStatus::NotUnique) ++not_unique;
    if (r.status != JacobianStatus::Defined) continue;
    ++defined;
    ASSERT_NEAR(r.distance, gjk, 1e-10) << "q " << q[0];
  }
  std::printf("flat hulls: %d defined, %d not unique\n", defined, not_unique);
  EXPECT_GT(defined, 1000);
}

// A box on a slide and a turn, and a wall: face to face the closest points are a whole face
// (NotUnique); turned a little, a vertex is nearest (Defined); overlapping, Penetration.
TEST(DistanceJacobian, FlagsWhereTheGradientIsNotDefined) {
  ModelBuilder b("world", "boxes");
  b.add_joint({"slide", JointKind::Prismatic, "world", "cart", Isometry::Identity(), Vec3::UnitX(), std::nullopt,
               make_operation(OperationSpec{"trans1"}, Vec3::UnitX(), std::nullopt)});
  // Turned about a skew axis, one vertex of the box comes nearest.
  const Vec3 axis = Vec3(0.3, 0.2, 1.0).normalized();
  b.add_joint({"turn", JointKind::Revolute, "cart", "box", Isometry::Identity(), axis, std::nullopt,
               make_operation(OperationSpec{"circ2"}, axis, std::nullopt)});
  b.add_input("slide", InputKind::OneDof, {{"slide"}});
  b.add_input("turn", InputKind::OneDof, {{"turn"}});
  Ssch box;
  for (int i = 0; i < 8; ++i) box.points.emplace_back(i & 1 ? 0.1 : -0.1, i & 2 ? 0.1 : -0.1, i & 4 ? 0.1 : -0.1);
  b.add_body("box", "box", box);
  Ssch wall = box;
  for (Vec3& p : wall.points) p.x() += 1.0;
  b.add_body("wall", "world", wall);
  const Model model = b.build();
  ASSERT_EQ(model.pairs().size(), 1u);
  JacobianWorkspace jws(model);
  const auto at = [&](double slide, double turn) {
    const std::vector<double> q = {slide, turn};
    EXPECT_EQ(distance_jacobians(model, q, jws).error, StateError::None);
    return jws.pairs()[0];
  };
  EXPECT_EQ(at(0.0, 0.0).status, JacobianStatus::NotUnique);
  EXPECT_NEAR(at(0.0, 0.0).distance, 0.8, 1e-12);
  EXPECT_TRUE(std::isnan(jws.gradient(PairIndex(0))[0]));
  const PairJacobian turned = at(0.0, 0.3);
  EXPECT_EQ(turned.status, JacobianStatus::Defined);
  EXPECT_NEAR(jws.gradient(PairIndex(0))[0], -1.0, 1e-12) << "sliding towards the wall closes the gap one to one";
  EXPECT_EQ(at(0.85, 0.0).status, JacobianStatus::Penetration);
  EXPECT_EQ(jws.pairs()[0].distance, 0.0);
  EXPECT_TRUE(std::isnan(jws.gradient(PairIndex(0))[1]));
  JacobianOptions far;
  far.refine_below = 0.1;
  const std::vector<double> q = {-2.0, 0.3};
  const JacobianResult r = distance_jacobians(model, q, jws, far);
  EXPECT_EQ(r.pairs_skipped, 1);
  EXPECT_EQ(jws.pairs()[0].status, JacobianStatus::NotComputed);
}

TEST(DistanceJacobian, NonFiniteConfigurationNamesTheInput) {
  const Model model = load_model(std::string(KINSWEEP_TEST_DATA) + "/panda/panda.fitted.yaml");
  JacobianWorkspace jws(model);
  const std::vector<std::string> names = configuration_names(model);
  ASSERT_EQ(names.size(), jws.coordinates());
  const int joint3 = model.find_input("panda_joint3");
  ASSERT_GE(joint3, 0);
  std::vector<double> q(jws.coordinates(), 0.1);
  ASSERT_EQ(distance_jacobians(model, q, jws).error, StateError::None);
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    q[static_cast<std::size_t>(joint3)] = bad;  // 1-DOF inputs only: coordinate = input index
    const JacobianResult r = distance_jacobians(model, q, jws);
    EXPECT_EQ(r.error, StateError::NonFinite);
    EXPECT_EQ(r.error_input, joint3);
    EXPECT_EQ(describe_error(model, r), "joint 'panda_joint3': NaN or infinite value");
    for (const PairJacobian& p : jws.pairs()) EXPECT_EQ(p.status, JacobianStatus::NotComputed);
    for (double g : jws.jacobian()) EXPECT_TRUE(std::isnan(g));
  }
  State state = State::null(model);
  state.inputs[static_cast<std::size_t>(joint3)].mode = InputState::Mode::PositionVelocity;
  state.inputs[static_cast<std::size_t>(joint3)].position = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(describe_error(model, distance_jacobians(model, state, jws)), "joint 'panda_joint3': NaN or infinite value");
  EXPECT_EQ(distance_jacobians(model, std::vector<double>(3, 0.0), jws).error, StateError::WrongSize);
}

TEST(DistanceJacobian, StateGivesTheConfigurationOfItsPositions) {
  Rng rng(5);
  const Model model = floating_base();
  JacobianWorkspace from_state(model), from_q(model);
  const std::vector<double> q = random_configuration(rng, model);
  State s = State::null(model);
  s.inputs[0].mode = InputState::Mode::Pose;
  s.inputs[0].xyz = Vec3(q[0], q[1], q[2]);
  s.inputs[0].rpy = Vec3(q[3], q[4], q[5]);
  s.inputs[1].mode = InputState::Mode::PositionVelocity;
  s.inputs[1].position = q[6];
  s.inputs[1].velocity = 1.0;
  s.inputs[2].mode = InputState::Mode::Interval;
  s.inputs[2].interval = {q[7] - 0.1, q[7] + 0.1};
  ASSERT_EQ(distance_jacobians(model, s, from_state).error, StateError::None);
  ASSERT_EQ(distance_jacobians(model, q, from_q).error, StateError::None);
  for (std::size_t i = 0; i < from_q.jacobian().size(); ++i) {
    const double a = from_state.jacobian()[i], b = from_q.jacobian()[i];
    EXPECT_TRUE((std::isnan(a) && std::isnan(b)) || std::abs(a - b) <= 1e-12 * (1 + std::abs(b)));
  }
  EXPECT_EQ(configuration_names(model),
            (std::vector<std::string>{"free.x", "free.y", "free.z", "free.roll", "free.pitch", "free.yaw", "elbow", "slide"}));
}

// With refined_in, exactly the pairs the cycle refined, with the values of the full call.
TEST(DistanceJacobian, RefinedPairsAreTheCyclesExactOnes) {
  const Model model = load_model(std::string(KINSWEEP_SOURCE_DIR) + "/models/justin_like/justin_like.yaml");
  const State state = load_state(std::string(KINSWEEP_TEST_DATA) + "/justin_like_fig8_state.json", model);
  Workspace ws(model);
  CycleOptions cycle;
  cycle.refine_below = model.safety_distance();
  ASSERT_EQ(run_cycle(model, state, ws, cycle).error, StateError::None);
  JacobianWorkspace refined(model), every(model);
  JacobianOptions options;
  options.refined_in = &ws;
  const JacobianResult r = distance_jacobians(model, state, refined, options);
  ASSERT_EQ(distance_jacobians(model, state, every).error, StateError::None);
  int exact = 0;
  for (const PairIndex p : indices<PairIndex>(model.pairs().size())) {
    const bool was_refined = is_exact(ws.pairs()[p].distance.status);
    exact += was_refined;
    EXPECT_EQ(refined.pairs()[p].status == JacobianStatus::NotComputed, !was_refined);
    if (!was_refined) continue;
    EXPECT_EQ(refined.pairs()[p].status, every.pairs()[p].status);
    EXPECT_EQ(refined.pairs()[p].distance, every.pairs()[p].distance);
    for (std::size_t k = 0; k < refined.coordinates(); ++k) {
      const double a = refined.gradient(p)[k], b = every.gradient(p)[k];
      EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b)));
    }
  }
  EXPECT_GT(exact, 0);
  EXPECT_LT(exact, static_cast<int>(model.pairs().size()) / 2);
  EXPECT_EQ(r.pairs_skipped, static_cast<int>(model.pairs().size()) - exact);
  EXPECT_EQ(r.pairs_defined + r.pairs_undefined, exact);
}

TEST(DistanceJacobian, DoesNotAllocate) {
  Rng rng(8);
  const Model model = load_model(std::string(KINSWEEP_SOURCE_DIR) + "/models/justin_like/justin_like.yaml");
  JacobianWorkspace jws(model);
  std::vector<std::vector<double>> qs;
  for (int k = 0; k < 20; ++k) qs.push_back(random_configuration(rng, model));
  State state = State::null(model);
  distance_jacobians(model, qs[0], jws);
  const long before = testing::allocations.load();
  int defined = 0;
  for (const auto& q : qs) defined += distance_jacobians(model, q, jws).pairs_defined;
  defined += distance_jacobians(model, state, jws).pairs_defined;
  EXPECT_EQ(testing::allocations.load() - before, 0);
  EXPECT_GT(defined, 0);
}

}  // namespace
}  // namespace kinsweep
