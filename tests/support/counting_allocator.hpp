#pragma once
// A counting global operator new, to prove hot paths allocate nothing. Include in exactly one
// translation unit of a test binary; read intentguide::testing_support::allocations().
#include <atomic>
#include <cstdlib>
#include <new>

namespace intentguide::testing_support {
inline std::atomic<long> g_allocations{0};
inline long allocations() noexcept { return g_allocations.load(); }
}  // namespace intentguide::testing_support

// The replacements pair malloc with free on purpose; GCC's inliner (seen under ASan)
// mistakes that for a new/free mismatch.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t n) {
  ++intentguide::testing_support::g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++intentguide::testing_support::g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
