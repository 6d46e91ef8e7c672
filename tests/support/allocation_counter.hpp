// Counts global allocations, for the tests proving that hot paths allocate nothing.
// Include it in exactly one source file of a test executable: it replaces that
// executable's global operator new and delete.
#pragma once

#include <cstdlib>
#include <new>

#include "support/allocation_count.hpp"

// ThreadSanitizer's runtime defines the global operator new and delete itself: under
// TSan nothing is counted (scripts/hardening runs no allocation test there).
#if defined(__SANITIZE_THREAD__)
#define KINSWEEP_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define KINSWEEP_TSAN 1
#endif
#endif
#ifndef KINSWEEP_TSAN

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
// The nothrow forms too (std::stable_sort's buffer): memory from the library's own
// operator new must never reach the std::free above.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  kinsweep::testing::allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#endif  // KINSWEEP_TSAN
