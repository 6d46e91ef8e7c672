// The flop counting convention (docs/performance.md#counting-flops): every +, −, ×, ÷,
// sqrt, sin, cos, tan, atan2 and hypot counts 1, as written in the source (no credit for common
// subexpressions); comparisons, min/max, abs, negation, floor/ceil and integer arithmetic
// count 0. Each piece of code reports its own count next to it (JointOperation::flops,
// PointReducer::Work, bounding_sphere_flops); these are the costs of shared pieces.
#pragma once

namespace kinsweep::flop_cost {

inline constexpr double kNorm = 6;        // dot (3 mul + 2 add) + sqrt
inline constexpr double kCross = 9;       // 6 mul + 3 sub
inline constexpr double kMatVec = 15;     // 9 mul + 6 add
inline constexpr double kTransform = 18;  // mat-vec + translation

}  // namespace kinsweep::flop_cost
