// The allocation count of a test executable, readable from any of its source files.
// The counting itself is done by allocation_counter.hpp, included in exactly one.
#pragma once

#include <atomic>

namespace kinsweep::testing {
/// Every global allocation of the executable so far: compare before and after.
inline std::atomic<long> allocations{0};
}  // namespace kinsweep::testing
