// Parameter checks shared by the joint operations' constructors (set-up time only).
#pragma once

#include <cmath>
#include <sstream>

#include "kinsweep/core/error.hpp"
#include "kinsweep/core/types.hpp"

namespace kinsweep::detail {

/// The axis, renormalised; Error naming `op` unless it is finite and of unit length
/// within 1e-6.
inline Vec3 checked_unit_axis(const Vec3& axis, const char* op) {
  const double n = axis.norm();
  if (!axis.allFinite() || !(std::abs(n - 1.0) <= 1e-6)) {
    std::ostringstream msg;
    msg << op << ": axis must be a unit vector, got (" << axis.x() << ", " << axis.y() << ", " << axis.z() << ")";
    throw Error(msg.str());
  }
  return axis / n;
}

}  // namespace kinsweep::detail
