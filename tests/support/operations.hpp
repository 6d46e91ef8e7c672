// Every built-in joint operation, and motions from every regime the operations branch on:
// shared by the tests that hold all operations to one contract.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "kinsweep/joints/joint_motion.hpp"
#include "kinsweep/joints/joint_operation.hpp"
#include "kinsweep/joints/pointwise_operation.hpp"

namespace kinsweep::testing {

/// One instance of every type operation_types() names (axis (0, 0.6, 0.8)), plus the
/// parameters the defaults do not reach: CircN with 8 points and one sub-arc, the vehicle
/// operations with L = 3 and more capacity.
std::vector<JointOperationPtr> every_operation();

/// The six vehicle operations the vehicle tests sweep (vehicle_circ with L = 1, 2 and 4,
/// vehicle_x, and the omnidirectional two), with their labels.
struct LabelledOperation {
  const char* label;
  JointOperationPtr op;
};
const std::vector<LabelledOperation>& vehicle_operations();

/// One motion per interval width 0, 1e-9, 1, π, 4, 2π and 20 (rad, m or both), every
/// field set, so that each operation meets its point, arc, fallback and ball regimes.
std::vector<JointMotion> every_regime();

/// A user operation whose point does not move: one point, a fixed radius, the kind and
/// name given (JointKind::Custom reads q only). It counts no flops.
class StillOperation final : public PointwiseOperation {
 public:
  explicit StillOperation(JointKind kind = JointKind::Custom, double radius = 0.0, std::string name = "test_still")
      : kind_(kind), radius_(radius), name_(std::move(name)) {}
  std::string name() const override { return name_; }
  JointKind motion_kind() const override { return kind_; }
  int max_points() const override { return 1; }
  PointSweep apply_point(const JointMotion&, const Vec3& p, Vec3* out) const override {
    out[0] = p;
    return {1, radius_};
  }

 private:
  JointKind kind_;
  double radius_;
  std::string name_;
};

}  // namespace kinsweep::testing
