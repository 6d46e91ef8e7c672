// Counts global allocations, for the tests proving that hot paths allocate nothing.
// Include it in exactly one source file of a test executable: it replaces that
// executable's global operator new and delete.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace kinsweep::testing {
/// Every global allocation of the executable so far: compare before and after.
inline std::atomic<long> allocations{0};
}  // namespace kinsweep::testing

void* operator new(std::size_t n) {
  kinsweep::testing::allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
