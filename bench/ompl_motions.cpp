// Certified against sampled motion validation in OMPL planning (docs/ompl.md): for each
// robot and scene, seeded queries planned with RRT-Connect under kinsweep's
// CertifiedMotionValidator and OMPL's DiscreteMotionValidator at its default resolution
// and 4x finer. Accepted motions are judged by an independent dense check, exact static
// distances at equally spaced configurations: --dense + 1 for a uniform sample of --judge
// of all accepted motions per query, --path-dense + 1 for every solution-path motion.
//
//   kinsweep_ompl_motions [--small] [--queries N] [--dense N] [--path-dense N] [--judge K] [--time S] [--seed S]
//                         [--robot NAME] [--scene NAME]
//
// --small: panda, shelf and table, 2 queries each, 1 s limit, 1000 and 200 configurations
// per judged motion (the ctest run).
// Exit 1 when a motion kinsweep accepted collides; 2 on an input error.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "kinsweep/core/error.hpp"
#include "kinsweep/geometry/primitives.hpp"
#include "kinsweep/io/model_file.hpp"
#include "kinsweep/monitor/frame_poses.hpp"
#include "kinsweep/ompl/motion_validator.hpp"
#include "kinsweep/ompl/state_validity_checker.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace kinsweep;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// ---------------------------------------------------------------------------------------
// Robots and scenes. Scene boxes are given in the robot's base frame around a work point
// (forward distance, height) so one description fits both robots.

struct Box {
  Vec3 p_base_center;
  Vec3 size;
};

struct Region {  // axis-aligned, base frame
  Vec3 lo, hi;
  bool contains(const Vec3& p) const { return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all(); }
};

struct Scene {
  std::string name;
  std::vector<Box> boxes;
  Region goal;  ///< the goal's tool frame lies here (the start's anywhere)
};

struct Robot {
  std::string name;
  std::string path;        ///< model file, relative to the repository root
  std::string base_frame;  ///< the frame scene boxes are attached to
  std::string tool_frame;
  double forward, height;  ///< work point in the base frame [m]
  double table_top;        ///< z of the table top in the base frame [m]
  bool add_table;          ///< false: the model's room has the table
  double gap;              ///< window width of the narrow-gap scene [m]
  std::map<std::string, PlanarBounds> planar = {};  ///< planned planar inputs
};

std::vector<Robot> robots() {
  return {
      {"panda", "bench/ompl_panda.yaml", "scene", "panda_hand", 0.45, 0.45, 0.0, true, 0.36},
      // The vehicle input is held at the origin (yaw 0): the arms and torso plan, the base
      // stays, as justin_like_fixed of bench/false_stops.cpp.
      {"justin_like_fixed", "models/justin_like/justin_like.yaml", "world", "right_hand", 0.6, 1.1, 0.75, false, 0.44},
      // The base plans too: x, y in a 0.6 x 1 m patch in front of the scene, yaw free
      // (OMPL's SE2 space; an omnidirectional base).
      {"justin_like_base", "models/justin_like/justin_like.yaml", "world", "right_hand", 0.6, 1.1, 0.75, false, 0.44,
       {{"vehicle", PlanarBounds{{-0.6, 0.0}, {-0.5, 0.5}}}}},
  };
}

std::vector<Scene> scenes(const Robot& r) {
  const double f = r.forward, h = r.height, t = r.table_top;
  std::vector<Scene> out;
  // Shelf: three boards, back and sides; the goal inside the middle compartment.
  Scene shelf{"shelf", {}, {}};
  for (double z : {h - 0.3, h, h + 0.3}) shelf.boxes.push_back({{f + 0.17, 0.0, z}, {0.34, 0.8, 0.02}});
  shelf.boxes.push_back({{f + 0.35, 0.0, h}, {0.02, 0.8, 0.64}});
  shelf.boxes.push_back({{f + 0.17, 0.41, h}, {0.34, 0.02, 0.64}});
  shelf.boxes.push_back({{f + 0.17, -0.41, h}, {0.34, 0.02, 0.64}});
  shelf.goal = {{f + 0.05, -0.3, h + 0.05}, {f + 0.3, 0.3, h + 0.25}};
  out.push_back(shelf);
  // Table with objects: five blocks of different heights; the goal just above the top.
  Scene table{"table", {}, {}};
  if (r.add_table) table.boxes.push_back({{f + 0.1, 0.0, t - 0.02}, {0.8, 1.2, 0.04}});
  const double blocks[5][4] = {{0.0, -0.25, 0.08, 0.25}, {0.2, -0.05, 0.06, 0.15}, {0.05, 0.2, 0.10, 0.3},
                               {0.3, 0.3, 0.08, 0.2},    {0.35, -0.3, 0.12, 0.1}};  // x, y, side, height
  for (const auto& b : blocks) table.boxes.push_back({{f + b[0], b[1], t + b[3] / 2}, {b[2], b[2], b[3]}});
  table.goal = {{f - 0.05, -0.35, t + 0.08}, {f + 0.4, 0.35, t + 0.25}};
  out.push_back(table);
  // Narrow gap: a wall across the work space with a square window; the goal behind it.
  Scene gap{"narrow_gap", {}, {}};
  const double x = f + 0.05, g = r.gap / 2, half_width = 0.7, z_lo = t, z_hi = t + 1.3;
  gap.boxes.push_back({{x, 0.0, (z_lo + h - g) / 2}, {0.03, 2 * half_width, h - g - z_lo}});  // below
  gap.boxes.push_back({{x, 0.0, (h + g + z_hi) / 2}, {0.03, 2 * half_width, z_hi - h - g}});  // above
  gap.boxes.push_back({{x, (g + half_width) / 2, h}, {0.03, half_width - g, 2 * g}});          // left
  gap.boxes.push_back({{x, -(g + half_width) / 2, h}, {0.03, half_width - g, 2 * g}});         // right
  gap.goal = {{x + 0.06, -g, h - g}, {x + 0.25, g, h + g}};
  out.push_back(gap);
  return out;
}

Model scene_model(const Robot& r, const Scene& s) {
  ModelFile file = read_model_file(r.path);
  for (std::size_t i = 0; i < s.boxes.size(); ++i) {
    const Isometry X_base_box(Eigen::Translation3d(s.boxes[i].p_base_center));
    file.builder.add_body(s.name + "_" + std::to_string(i), r.base_frame,
                          transformed(X_base_box, box_ssch(s.boxes[i].size)));
  }
  file.builder.set_pair_filter(std::move(file.pairs));
  return file.builder.build();
}

// ---------------------------------------------------------------------------------------
// The independent judge: exact static distances at dense configurations of a motion.

struct Motion {
  std::vector<double> q_from, q_to;
};

// The motion OMPL interpolates between two states, as a straight configuration segment.
Motion motion_of(const PlanningSpace& space, const ob::State* s1, const ob::State* s2) {
  Motion m{space.fixed_configuration(), space.fixed_configuration()};
  space.motion(s1, s2, m.q_from, m.q_to);
  return m;
}

class DenseJudge {
 public:
  explicit DenseJudge(const Model& model) : model_(model), checker_(model, 1) {
    options_.refine_below = 0.0;  // only "in contact or not" matters
  }
  /// True when some configuration q(s / n), s = 0..n, has distance <= 0.
  bool collides(const Motion& m, int n) {
    const Clock::time_point t0 = Clock::now();
    const bool hit = search(m, n);
    seconds_ += seconds_since(t0);
    return hit;
  }
  double seconds() const { return seconds_; }
  long configurations() const { return configurations_; }

 private:
  bool search(const Motion& m, int n_) {
    constexpr int kChunk = 512;
    std::vector<State> states;
    for (int s0 = 0; s0 <= n_; s0 += kChunk) {
      states.clear();
      for (int s = s0; s < std::min(n_ + 1, s0 + kChunk); ++s) {
        std::vector<double> q(m.q_from.size());
        const double t = static_cast<double>(s) / n_;
        for (std::size_t i = 0; i < q.size(); ++i) q[i] = m.q_from[i] + (m.q_to[i] - m.q_from[i]) * t;
        states.push_back(configuration_state(model_, q));
      }
      configurations_ += static_cast<long>(states.size());
      for (const CycleResult& c : checker_.check(states, options_))
        if (c.min_distance <= 0.0) return true;
    }
    return false;
  }

  const Model& model_;
  BatchChecker checker_;
  CycleOptions options_;
  double seconds_ = 0.0;
  long configurations_ = 0;
};

// ---------------------------------------------------------------------------------------
// A motion validator wrapper that times the wrapped one and keeps a uniform sample of the
// motions it accepted (reservoir sampling), a failed motion's valid prefix included.

class Recording : public ob::MotionValidator {
 public:
  Recording(const ob::SpaceInformationPtr& si, ob::MotionValidatorPtr inner, const PlanningSpace& space, int keep,
            unsigned seed)
      : ob::MotionValidator(si), inner_(std::move(inner)), space_(space), keep_(keep), rng_(seed) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const Clock::time_point t0 = Clock::now();
    const bool ok = inner_->checkMotion(s1, s2);
    seconds_ += seconds_since(t0);
    ++calls_;
    (ok ? valid_ : invalid_)++;
    if (ok) accept(s1, s2);
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last) const override {
    const Clock::time_point t0 = Clock::now();
    const bool ok = inner_->checkMotion(s1, s2, last);
    seconds_ += seconds_since(t0);
    ++calls_;
    (ok ? valid_ : invalid_)++;
    if (ok) {
      accept(s1, s2);
    } else if (last.first && last.second > 0.0) {
      accept(s1, last.first);
    }
    return ok;
  }

  void reset() {
    sample_.clear();
    accepted_ = 0;
  }
  const std::vector<Motion>& sample() const { return sample_; }
  long accepted() const { return accepted_; }
  long calls() const { return calls_; }
  double seconds() const { return seconds_; }

 private:
  void accept(const ob::State* s1, const ob::State* s2) const {
    ++accepted_;
    Motion m = motion_of(space_, s1, s2);
    if (static_cast<long>(sample_.size()) < keep_) {
      sample_.push_back(std::move(m));
    } else {
      const long j = std::uniform_int_distribution<long>(0, accepted_ - 1)(rng_);
      if (j < keep_) sample_[static_cast<std::size_t>(j)] = std::move(m);
    }
  }

  ob::MotionValidatorPtr inner_;
  const PlanningSpace& space_;
  long keep_;
  mutable std::mt19937 rng_;
  mutable std::vector<Motion> sample_;
  mutable long accepted_ = 0, calls_ = 0;
  mutable double seconds_ = 0.0;
};

// ---------------------------------------------------------------------------------------

struct Settings {
  int queries = 100;
  int dense = 10000;
  int path_dense = 1000;
  int judge = 1;
  double time_limit = 5.0;
  unsigned seed = 1;
  std::string only, only_scene;
};

struct Query {
  std::vector<double> q_start, q_goal;
};

// Seeded queries: a valid start anywhere, a valid goal with the tool in the scene's goal
// region, and a straight line between them that collides (so planning is needed).
std::vector<Query> make_queries(const PlanningSpace& space, const Robot& r, const Scene& s, int count, unsigned seed,
                                DenseJudge& judge) {
  const Model& model = space.model();
  BatchChecker checker(model, 1);
  const auto tool = model.find_frame(r.tool_frame);
  require(tool >= 0, "no frame '" + r.tool_frame + "'");
  std::mt19937 rng(seed);
  auto sample = [&](bool in_goal) {
    std::vector<double> q = space.fixed_configuration();
    for (long attempt = 0; attempt < 20000000; ++attempt) {
      for (std::size_t i = 0; i < space.dimension(); ++i)
        q[space.coordinate(i)] = std::uniform_real_distribution<double>(space.bounds(i).lo, space.bounds(i).hi)(rng);
      if (in_goal &&
          !s.goal.contains(frame_poses(model, configuration_state(model, q))[static_cast<std::size_t>(tool)].translation()))
        continue;
      if (check_configuration(checker, q).min_distance > 0.005) return q;
    }
    throw Error(r.name + "/" + s.name + ": no configuration for a query");
  };
  std::vector<Query> out;
  while (static_cast<int>(out.size()) < count) {
    Query q{sample(false), sample(true)};
    if (judge.collides({q.q_start, q.q_goal}, 200)) out.push_back(std::move(q));
  }
  return out;
}

struct Row {
  std::string robot, scene, validator;
  int queries = 0, solved = 0;
  std::vector<double> plan_seconds;
  long calls = 0;
  double validator_seconds = 0.0;
  long judged = 0, judged_colliding = 0;
  long path_motions = 0, path_colliding = 0;
};

void print_row(const Row& r) {
  std::printf("| %s | %s | %s | %d/%d | %.3f | %.1f | %ld | %ld / %ld (%.1f %%) | %ld / %ld |\n", r.robot.c_str(),
              r.scene.c_str(), r.validator.c_str(), r.solved, r.queries, median(r.plan_seconds),
              r.calls ? 1e6 * r.validator_seconds / static_cast<double>(r.calls) : 0.0, r.calls, r.judged_colliding,
              r.judged, r.judged ? 100.0 * static_cast<double>(r.judged_colliding) / static_cast<double>(r.judged) : 0.0,
              r.path_colliding, r.path_motions);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  Settings set;
  bool small = false;
  for (int i = 1; i < argc; ++i) {
    auto next = [&] { return i + 1 < argc ? argv[++i] : (std::fprintf(stderr, "missing value\n"), std::exit(2), ""); };
    if (!std::strcmp(argv[i], "--small")) small = true;
    else if (!std::strcmp(argv[i], "--queries")) set.queries = std::atoi(next());
    else if (!std::strcmp(argv[i], "--dense")) set.dense = std::atoi(next());
    else if (!std::strcmp(argv[i], "--judge")) set.judge = std::atoi(next());
    else if (!std::strcmp(argv[i], "--path-dense")) set.path_dense = std::atoi(next());
    else if (!std::strcmp(argv[i], "--time")) set.time_limit = std::atof(next());
    else if (!std::strcmp(argv[i], "--seed")) set.seed = static_cast<unsigned>(std::strtoul(next(), nullptr, 10));
    else if (!std::strcmp(argv[i], "--robot")) set.only = next();
    else if (!std::strcmp(argv[i], "--scene")) set.only_scene = next();
    else {
      std::fprintf(stderr, "usage: %s [--small] [--queries N] [--dense N] [--path-dense N] [--judge K] [--time S] [--seed S] [--robot NAME] [--scene NAME]\n", argv[0]);
      return 2;
    }
  }
  if (small) {
    set.queries = 2;
    set.dense = 1000;
    set.path_dense = 200;
    set.judge = 3;
    set.time_limit = 1.0;
    if (set.only.empty()) set.only = "panda";
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(set.seed);

  std::printf("RRT-Connect, %d queries per scene, %.0f s limit; judged by exact static distances at %d configurations "
              "per motion for %d uniformly sampled accepted motion(s) per query, at %d for every solution-path motion\n\n",
              set.queries, set.time_limit, set.dense + 1, set.judge, set.path_dense + 1);
  std::printf("| robot | scene | validator | solved | planning time, median [s] | time per motion [µs] | motions checked | "
              "sampled accepted motions colliding (dense) | path motions colliding (path-dense) |\n|---|---|---|---|---|---|---|---|---|\n");
  long kinsweep_colliding = 0;
  try {
    for (const Robot& robot : robots()) {
      if (!set.only.empty() && robot.name != set.only) continue;
      for (const Scene& scene : scenes(robot)) {
        if (!set.only_scene.empty() ? scene.name != set.only_scene : small && scene.name == "narrow_gap") continue;
        const Model model = scene_model(robot, scene);
        const PlanningSpace space(model, {}, {}, robot.planar);
        DenseJudge judge(model);
        const std::vector<Query> queries = make_queries(space, robot, scene, set.queries, set.seed, judge);
        for (const char* validator : {"kinsweep", "discrete", "discrete/4"}) {
          og::SimpleSetup setup(space.make_state_space());
          const ob::SpaceInformationPtr si = setup.getSpaceInformation();
          setup.setStateValidityChecker(std::make_shared<ExactStateValidityChecker>(si, space));
          ob::MotionValidatorPtr inner;
          if (!std::strcmp(validator, "kinsweep")) {
            inner = std::make_shared<CertifiedMotionValidator>(si, space);
          } else {
            // OMPL's default: states every 1 % of the space's extent; "/4" every 0.25 %.
            if (!std::strcmp(validator, "discrete/4"))
              si->setStateValidityCheckingResolution(0.25 * si->getStateValidityCheckingResolution());
            inner = std::make_shared<ob::DiscreteMotionValidator>(si);
          }
          auto recording = std::make_shared<Recording>(si, inner, space, set.judge, set.seed);
          si->setMotionValidator(recording);
          setup.setPlanner(std::make_shared<og::RRTConnect>(si));
          setup.setup();
          Row row;
          row.robot = robot.name;
          row.scene = scene.name;
          row.validator = validator;
          for (const Query& q : queries) {
            setup.clear();
            recording->reset();
            ob::ScopedState<> start(setup.getStateSpace()), goal(setup.getStateSpace());
            space.to_state(q.q_start, start.get());
            space.to_state(q.q_goal, goal.get());
            setup.setStartAndGoalStates(start, goal);
            const Clock::time_point t0 = Clock::now();
            const ob::PlannerStatus status = setup.solve(set.time_limit);
            const double plan = seconds_since(t0);
            ++row.queries;
            if (status == ob::PlannerStatus::EXACT_SOLUTION) {
              ++row.solved;
              row.plan_seconds.push_back(plan);
              const og::PathGeometric& path = setup.getSolutionPath();
              for (std::size_t k = 0; k + 1 < path.getStateCount(); ++k) {
                ++row.path_motions;
                if (judge.collides(motion_of(space, path.getState(k), path.getState(k + 1)), set.path_dense))
                  ++row.path_colliding;
              }
            }
            for (const Motion& m : recording->sample()) {
              ++row.judged;
              if (judge.collides(m, set.dense)) ++row.judged_colliding;
            }
          }
          row.calls = recording->calls();
          row.validator_seconds = recording->seconds();
          print_row(row);
          if (!std::strcmp(validator, "kinsweep")) kinsweep_colliding += row.judged_colliding + row.path_colliding;
        }
        std::fprintf(stderr, "%s/%s: judge %.1f s for %ld configurations (%.1f us each)\n", robot.name.c_str(),
                     scene.name.c_str(), judge.seconds(), judge.configurations(),
                     1e6 * judge.seconds() / static_cast<double>(std::max(1L, judge.configurations())));
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kinsweep_ompl_motions: %s\n", e.what());
    return 2;
  }
  std::printf("\nkinsweep: %ld accepted motions found colliding%s\n", kinsweep_colliding,
              kinsweep_colliding ? " -- FAILED" : "");
  return kinsweep_colliding ? 1 : 0;
}
