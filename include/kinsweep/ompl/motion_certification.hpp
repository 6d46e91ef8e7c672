// Adaptive certification of one straight joint-space motion: the segment is split until
// every piece's swept volume clears the obstacles, or an exact static check finds a
// configuration in contact. Planner-agnostic (no OMPL type); the OMPL validators are
// built on it. Proof and algorithm: docs/ompl.md.
#pragma once

#include <limits>
#include <span>
#include <string>

#include "kinsweep/monitor/batch.hpp"

namespace kinsweep {

struct MotionCertificationOptions {
  /// Required clearance [m], >= 0. A piece is certified when its swept distance
  /// (min_distance of segment_state) exceeds it; a configuration is in contact when its
  /// exact static distance is at most it.
  double margin = 0.0;
  /// Pieces whose largest coordinate change is below this [rad or m] are not split
  /// further: an uncertified one rejects the motion as unresolved (conservative).
  double min_step = 1e-4;
};

struct MotionCertification {
  enum class Outcome {
    Certified,   ///< every configuration of the segment clears `margin`
    Contact,     ///< a configuration at distance <= margin was found (at contact_time)
    Unresolved,  ///< a piece of min_step could neither be certified nor shown in contact
    Invalid      ///< a non-finite coordinate or an invalid state; `error` names the joint
  };
  Outcome outcome = Outcome::Invalid;
  /// [0, last_valid_time] is covered by certified pieces (1 when Certified; 0 when no
  /// prefix was certified). Only computed in full when asked for (want_last_valid).
  double last_valid_time = 0.0;
  /// t of the earliest contact configuration found (Contact), else NaN.
  double contact_time = std::numeric_limits<double>::quiet_NaN();
  /// Smallest certified swept distance over the pieces (Certified), else NaN.
  double min_distance = std::numeric_limits<double>::quiet_NaN();
  int pieces = 0;          ///< certified pieces
  int segment_cycles = 0;  ///< swept-volume cycles run
  int static_cycles = 0;   ///< static (configuration) cycles run
  std::string error;       ///< Invalid: which joint and why

  bool certified() const { return outcome == Outcome::Certified; }
};

/// Certifies q(t) = (1 - t) q_from + t q_to, t in [0, 1]. A static check of q_to comes
/// first; then rounds of pieces go to `checker` in one batch each (so its threads share a
/// round); uncertified pieces get a static check at their midpoint, then are halved,
/// pieces past the earliest contact dropped. With want_last_valid false the first contact or
/// unresolved piece ends the search. Sizes as configuration_size; throws Error on a
/// wrong size, never on values (non-finite ones give Invalid).
MotionCertification certify_motion(BatchChecker& checker, std::span<const double> q_from,
                                   std::span<const double> q_to, const MotionCertificationOptions& options = {},
                                   bool want_last_valid = true);

/// The exact static distance of one configuration (every pair refined to convergence
/// below `refine_below`, see CycleOptions), as a CycleResult of configuration_state.
CycleResult check_configuration(BatchChecker& checker, std::span<const double> q,
                                double refine_below = std::numeric_limits<double>::infinity());

}  // namespace kinsweep
