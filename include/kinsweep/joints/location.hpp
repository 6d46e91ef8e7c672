// Location joint operation (Sec. III-C4): a measured 3D translation with an error bound.
#pragma once

#include <string>

#include "kinsweep/joints/pointwise_operation.hpp"

namespace kinsweep {

/// Trans3D1, eq. (17). Motion set: JointMotion::translation = nominal translation t
/// [m], JointMotion::position_error = Δ [m] >= 0,
///   { p + t' : ‖t' − t‖ <= Δ }   (closed ball; the paper writes < Δ).
/// Result: the point p + t with radius Δ, exact. max_points() = 1.
class Trans3D1 final : public PointwiseOperation {
 public:
  JointKind motion_kind() const override { return JointKind::Location; }
  std::string name() const override { return "trans3d1"; }
  int max_points() const override { return 1; }
  PointSweep apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const override;
  std::optional<double> point_flops(const JointMotion& motion, const Vec3& p_child) const override;
  bool invert(JointMotion& m) const override { m = inverse_location_motion(m); return true; }
};

}  // namespace kinsweep
