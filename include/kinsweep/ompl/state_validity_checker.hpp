// An ompl::base::StateValidityChecker on kinsweep's exact static check: a state is valid
// when every checked pair's exact SSCH distance exceeds the margin (docs/ompl.md).
#pragma once

#include <mutex>
#include <string>

#include <ompl/base/StateValidityChecker.h>

#include "kinsweep/monitor/batch.hpp"
#include "kinsweep/ompl/planning_space.hpp"

namespace kinsweep {

class ExactStateValidityChecker : public ompl::base::StateValidityChecker {
 public:
  /// `space` maps the states of `si` (its make_state_space()) to configurations; it must
  /// outlive the checker. `margin` [m], >= 0: the clearance a valid state needs.
  ExactStateValidityChecker(const ompl::base::SpaceInformationPtr& si, const PlanningSpace& space,
                            double margin = 0.0);

  /// Exact static distance > margin. False for a state with a NaN or infinite
  /// coordinate; last_error() then names the joint.
  bool isValid(const ompl::base::State* state) const override;
  /// The exact distance of the closest pair [m] (every pair refined); -infinity for a
  /// non-finite state.
  double clearance(const ompl::base::State* state) const override;

  /// Why the last state with an invalid value was rejected ("joint 'panda_joint3': NaN
  /// or infinite value"); "" if none was.
  std::string last_error() const;
  double margin() const { return margin_; }

 private:
  CycleResult check(const ompl::base::State* state, double refine_below) const;

  const PlanningSpace& space_;
  double margin_;
  mutable std::mutex mutex_;     // OMPL may call from several threads
  mutable BatchChecker checker_;  // one worker: the caller
  mutable std::string last_error_;
};

}  // namespace kinsweep
