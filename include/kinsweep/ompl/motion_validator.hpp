// An ompl::base::MotionValidator that certifies the whole straight segment between two
// states with swept volumes (certify_motion), instead of checking samples of it.
// Background, proof and measurements: docs/ompl.md.
#pragma once

#include <mutex>
#include <utility>

#include <ompl/base/MotionValidator.h>

#include "kinsweep/monitor/batch.hpp"
#include "kinsweep/ompl/motion_certification.hpp"
#include "kinsweep/ompl/planning_space.hpp"

namespace kinsweep {

/// Counters over every motion checked since construction or reset_statistics().
struct MotionValidatorStatistics {
  long motions = 0;
  long certified = 0;
  long contact = 0;      ///< rejected with a configuration in contact
  long unresolved = 0;   ///< rejected at min_step without contact (conservative)
  long invalid = 0;      ///< rejected for a non-finite state
  long segment_cycles = 0;
  long static_cycles = 0;
};

class CertifiedMotionValidator : public ompl::base::MotionValidator {
 public:
  /// `space` maps the states of `si` (its make_state_space()) to configurations; it must
  /// outlive the validator. `threads`: BatchChecker workers (the caller included) that
  /// share each round of pieces. Throws Error for a negative or non-finite margin or
  /// min_step.
  CertifiedMotionValidator(const ompl::base::SpaceInformationPtr& si, const PlanningSpace& space,
                           const MotionCertificationOptions& options = {}, int threads = 1);

  /// True iff the whole segment s1 -> s2 is certified (every configuration on it has
  /// distance > margin).
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  /// As above; on false, lastValid gets the end of the certified prefix: every
  /// configuration between s1 and it is certified (s1 itself when none is).
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& lastValid) const override;

  /// The full result for one motion (what checkMotion decides on).
  MotionCertification certify(const ompl::base::State* s1, const ompl::base::State* s2,
                              bool want_last_valid = true) const;

  MotionValidatorStatistics statistics() const;
  void reset_statistics();
  const MotionCertificationOptions& options() const { return options_; }

 private:
  const PlanningSpace& space_;
  MotionCertificationOptions options_;
  mutable std::mutex mutex_;  // OMPL requires thread safety; the checker takes one call at a time
  mutable BatchChecker checker_;
  mutable MotionValidatorStatistics statistics_;
};

}  // namespace kinsweep
