// Every built-in joint operation, and motions from every regime the operations branch on:
// shared by the tests that hold all operations to one contract.
#pragma once

#include <vector>

#include "kinsweep/joints/joint_motion.hpp"
#include "kinsweep/joints/joint_operation.hpp"

namespace kinsweep::testing {

/// One instance of every type operation_types() names (axis (0, 0.6, 0.8)), plus the
/// parameters the defaults do not reach: CircN with 8 points and one sub-arc, the vehicle
/// operations with L = 3 and more capacity.
std::vector<JointOperationPtr> every_operation();

/// One motion per interval width 0, 1e-9, 1, π, 4, 2π and 20 (rad, m or both), every
/// field set, so that each operation meets its point, arc, fallback and ball regimes.
std::vector<JointMotion> every_regime();

}  // namespace kinsweep::testing
