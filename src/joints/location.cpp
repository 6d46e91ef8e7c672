// Location operation Trans3D1 (eq. (17)).
#include "kinsweep/joints/location.hpp"

#include <cmath>

namespace kinsweep {

PointSweep Trans3D1::apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const {
  out[0] = p_child + motion.translation;
  return {1, std::abs(motion.position_error)};
}

std::optional<double> Trans3D1::point_flops(const JointMotion&, const Vec3&) const { return 3; }

}  // namespace kinsweep
