// A Panda plans from the lower to the upper compartment of a shelf with OMPL's
// RRT-Connect, every motion certified by the swept volume of its joint box
// (docs/ompl.md). The path is then rechecked independently: exact static distances at
// 1000 configurations per motion. Exit 1 when no path is found or the recheck fails.
//
//   example_ompl_panda [MODEL.yaml]   (default: panda_shelf.yaml beside this file)
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <ompl/base/ScopedState.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "kinsweep/core/error.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/monitor/frame_poses.hpp"
#include "kinsweep/ompl/motion_validator.hpp"
#include "kinsweep/ompl/state_validity_checker.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace kinsweep;

namespace {

// A seeded valid configuration whose hand lies in the box [lo, hi] of the base frame:
// the example needs no inverse kinematics.
std::vector<double> hand_in(const PlanningSpace& space, BatchChecker& checker, const Vec3& lo, const Vec3& hi,
                            unsigned seed) {
  const Model& model = space.model();
  const auto hand = model.find_frame("panda_hand");
  std::mt19937 rng(seed);
  std::vector<double> q = space.fixed_configuration();
  for (int attempt = 0; attempt < 2000000; ++attempt) {
    for (std::size_t i = 0; i < space.dimension(); ++i) {
      const Interval& range = *model.inputs()[static_cast<std::size_t>(space.input(i))].limits;
      q[i] = std::uniform_real_distribution<double>(range.lo, range.hi)(rng);
    }
    const Vec3 p = frame_poses(model, configuration_state(model, q))[static_cast<std::size_t>(hand)].translation();
    if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all() &&
        check_configuration(checker, q).min_distance > 0.01)
      return q;
  }
  throw Error("no configuration with the hand in the region");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string path = argc > 1 ? argv[1] : KINSWEEP_EXAMPLE_DIR "/panda_shelf.yaml";
    const Model model = load_model(path);
    // The seven arm joints are planned (the first coordinates of q); the fingers stay closed.
    const PlanningSpace space(model, {"panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4",
                                      "panda_joint5", "panda_joint6", "panda_joint7"});

    og::SimpleSetup setup(space.make_state_space());
    const ob::SpaceInformationPtr si = setup.getSpaceInformation();
    setup.setStateValidityChecker(std::make_shared<ExactStateValidityChecker>(si, space));
    auto validator = std::make_shared<CertifiedMotionValidator>(si, space);
    si->setMotionValidator(validator);
    setup.setPlanner(std::make_shared<og::RRTConnect>(si));

    BatchChecker checker(model, 1);
    const std::vector<double> q_start = hand_in(space, checker, {0.50, -0.3, 0.27}, {0.70, 0.3, 0.43}, 1);
    const std::vector<double> q_goal = hand_in(space, checker, {0.50, -0.3, 0.57}, {0.70, 0.3, 0.73}, 2);
    ob::ScopedState<> start(setup.getStateSpace()), goal(setup.getStateSpace());
    space.to_state(q_start, start.get());
    space.to_state(q_goal, goal.get());
    setup.setStartAndGoalStates(start, goal);

    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    if (setup.solve(20.0) != ob::PlannerStatus::EXACT_SOLUTION) {
      std::printf("example_ompl_panda: no path found\n");
      return 1;
    }
    setup.simplifySolution();  // shortcuts are checked by the same validator
    og::PathGeometric& solution = setup.getSolutionPath();
    const MotionValidatorStatistics stats = validator->statistics();
    std::printf("path: %zu waypoints, %.2f rad long, planned and simplified in %.3f s\n",
                solution.getStateCount(), solution.length(), setup.getLastPlanComputationTime() +
                setup.getLastSimplificationTime());
    std::printf("motions checked: %ld (%ld certified, %ld in contact, %ld unresolved); %ld swept and %ld static cycles\n",
                stats.motions, stats.certified, stats.contact, stats.unresolved, stats.segment_cycles,
                stats.static_cycles);

    // Independent recheck of the path, motion by motion.
    int failures = 0;
    for (std::size_t k = 0; k + 1 < solution.getStateCount(); ++k) {
      const std::vector<double> a = space.configuration(solution.getState(k));
      const std::vector<double> b = space.configuration(solution.getState(k + 1));
      double closest = INFINITY;
      for (int s = 0; s <= 1000; ++s) {
        std::vector<double> q(a.size());
        for (std::size_t i = 0; i < q.size(); ++i) q[i] = a[i] + (b[i] - a[i]) * (s / 1000.0);
        closest = std::min(closest, check_configuration(checker, q).min_distance);
      }
      const MotionCertification c = validator->certify(solution.getState(k), solution.getState(k + 1));
      std::printf("  motion %zu: certified %s, swept distance %.2e m <= sampled %.2e m\n", k,
                  c.certified() ? "yes" : "NO", c.min_distance, closest);
      if (!c.certified() || !(c.min_distance <= closest) || closest <= 0.0) ++failures;
    }
    std::printf("%s\n", failures ? "example_ompl_panda: FAILED" : "example_ompl_panda: ok");
    return failures ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "example_ompl_panda: %s\n", e.what());
    return 2;
  }
}
