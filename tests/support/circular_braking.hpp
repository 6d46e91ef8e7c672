// An independent reference of circular braking (eq. (21)) for the vehicle tests: the
// reference point runs on a circle about the instantaneous centre, not through
// vehicle_transform's sinc form.
#pragma once

#include "kinsweep/core/types.hpp"

namespace kinsweep::testing {

/// p rotated by a about the z axis.
Vec3 rot_z(double a, const Vec3& p);

/// Where p goes when the vehicle drives an arc of length s turning by a, travelling in
/// direction phi of its frame (eq. (23); phi = 0: eq. (20)). ICR form: the reference
/// point runs on a circle of radius s/a tangent to direction phi; for tiny a, the Taylor
/// series.
Vec3 circular(double phi, double s, double a, const Vec3& p);

}  // namespace kinsweep::testing
