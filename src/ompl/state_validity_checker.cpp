// The exact static check of one OMPL state (docs/ompl.md).
#include "kinsweep/ompl/state_validity_checker.hpp"

#include <cmath>
#include <limits>

#include "kinsweep/core/error.hpp"
#include "kinsweep/ompl/motion_certification.hpp"

namespace kinsweep {

ExactStateValidityChecker::ExactStateValidityChecker(const ompl::base::SpaceInformationPtr& si,
                                                     const PlanningSpace& space, double margin)
    : ompl::base::StateValidityChecker(si), space_(space), margin_(margin), checker_(space.model(), 1) {
  require(std::isfinite(margin) && margin >= 0.0, "ExactStateValidityChecker: margin must be finite and >= 0");
  specs_.clearanceComputationType = ompl::base::StateValidityCheckerSpecs::EXACT;
}

CycleResult ExactStateValidityChecker::check(const ompl::base::State* state, double refine_below) const {
  const std::vector<double> q = space_.configuration(state);
  std::lock_guard<std::mutex> lock(mutex_);
  CycleResult c = check_configuration(checker_, q, refine_below);
  if (c.error != StateError::None) last_error_ = describe_error(space_.model(), c);
  return c;
}

bool ExactStateValidityChecker::isValid(const ompl::base::State* state) const {
  // Pairs whose lower bound clears the margin need no exact distance for the verdict.
  const CycleResult c = check(state, margin_);
  return c.error == StateError::None && c.min_distance > margin_;
}

double ExactStateValidityChecker::clearance(const ompl::base::State* state) const {
  const CycleResult c = check(state, std::numeric_limits<double>::infinity());
  return c.error == StateError::None ? c.min_distance : -std::numeric_limits<double>::infinity();
}

std::string ExactStateValidityChecker::last_error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_error_;
}

}  // namespace kinsweep
