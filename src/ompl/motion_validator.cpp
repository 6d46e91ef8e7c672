// OMPL's motion check through certify_motion (docs/ompl.md).
#include "kinsweep/ompl/motion_validator.hpp"

#include <cmath>

#include <ompl/base/SpaceInformation.h>

#include "kinsweep/core/error.hpp"

namespace kinsweep {

CertifiedMotionValidator::CertifiedMotionValidator(const ompl::base::SpaceInformationPtr& si,
                                                   const PlanningSpace& space,
                                                   const MotionCertificationOptions& options, int threads)
    : ompl::base::MotionValidator(si), space_(space), options_(options), checker_(space.model(), threads) {
  require(std::isfinite(options.margin) && options.margin >= 0.0,
          "CertifiedMotionValidator: margin must be finite and >= 0");
  require(std::isfinite(options.min_step) && options.min_step > 0.0,
          "CertifiedMotionValidator: min_step must be finite and > 0");
}

MotionCertification CertifiedMotionValidator::certify(const ompl::base::State* s1, const ompl::base::State* s2,
                                                      bool want_last_valid) const {
  // The straight segment between q1 and q2 is the motion the space interpolates (a
  // planar yaw turns the short way round).
  const std::size_t n = space_.fixed_configuration().size();
  std::vector<double> q1(n), q2(n);
  space_.motion(s1, s2, q1, q2);
  std::lock_guard<std::mutex> lock(mutex_);
  MotionCertification c = certify_motion(checker_, q1, q2, options_, want_last_valid);
  MotionValidatorStatistics& s = statistics_;
  ++s.motions;
  s.segment_cycles += c.segment_cycles;
  s.static_cycles += c.static_cycles;
  switch (c.outcome) {
    case MotionCertification::Outcome::Certified: ++s.certified; ++valid_; break;
    case MotionCertification::Outcome::Contact: ++s.contact; ++invalid_; break;
    case MotionCertification::Outcome::Unresolved: ++s.unresolved; ++invalid_; break;
    case MotionCertification::Outcome::Invalid: ++s.invalid; ++invalid_; break;
  }
  return c;
}

bool CertifiedMotionValidator::checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const {
  return certify(s1, s2, false).certified();
}

bool CertifiedMotionValidator::checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                                           std::pair<ompl::base::State*, double>& lastValid) const {
  const MotionCertification c = certify(s1, s2, true);
  if (c.certified()) return true;  // OMPL: lastValid untouched on success
  lastValid.second = c.last_valid_time;
  if (lastValid.first) {
    // t = 0 copies s1: interpolating towards a non-finite s2 would not give it.
    if (c.last_valid_time == 0.0)
      si_->copyState(lastValid.first, s1);
    else
      si_->getStateSpace()->interpolate(s1, s2, c.last_valid_time, lastValid.first);
  }
  return false;
}

MotionValidatorStatistics CertifiedMotionValidator::statistics() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return statistics_;
}

void CertifiedMotionValidator::reset_statistics() {
  std::lock_guard<std::mutex> lock(mutex_);
  statistics_ = {};
  resetMotionCounter();
}

}  // namespace kinsweep
