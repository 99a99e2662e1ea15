#pragma once
// Replaces the global operator new of the binary whose one source file includes this with a
// malloc-backed one that counts every call, on any thread: "allocates nothing" is tested, not
// commented. Include it in exactly one .cpp of a test binary of its own.

#include <atomic>
#include <cstdlib>
#include <new>

namespace hrcscan::testing_support {
/// operator new calls so far (all threads).
inline std::atomic<long> g_operator_new_calls{0};
}  // namespace hrcscan::testing_support

// Our operator new is malloc-backed, so free() is the matching release; GCC cannot see that.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t n) {
  hrcscan::testing_support::g_operator_new_calls.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
