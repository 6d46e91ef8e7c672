// The flops of one sweep (step 2 of the cycle), summed over the calls the sweep really
// makes (SweptVolumes::count_flops): each operation's own count (JointOperation::flops), the
// reducer's (PointReducer::Work), the bounds' and the fixed transforms'. For `kinsweep
// bench`'s flops column; convention in core/flop_count.hpp.
#pragma once

#include <cstddef>
#include <string>

namespace kinsweep {

struct SweepFlops {
  double operations = 0.0;  ///< joint operations, their fixed transforms folded in
  double transforms = 0.0;  ///< fixed joints' transforms, and lifted volumes' into the joint frame
  double reductions = 0.0;  ///< the point reduction
  double bounds = 0.0;      ///< bounding spheres and boxes of the volumes pairs read
  double radii = 0.0;       ///< radius bookkeeping, 2 per volume
  std::size_t operation_inputs = 0;  ///< points fed to joint operations
  std::size_t points_out = 0;        ///< points written before reduction, over all volumes
  std::size_t volumes = 0;           ///< volumes swept
  std::size_t reduced_volumes = 0;   ///< volumes that ran the reduction
  /// Volumes swept with the operation's one-point variant (Circ1 for Circ2) because the
  /// full operation would exceed the point cap.
  std::size_t one_point_substitutions = 0;
  bool known = true;              ///< every operation had a count
  std::string unknown_operation;  ///< the first one without

  double total() const { return operations + transforms + reductions + bounds + radii; }
};

}  // namespace kinsweep
