#include "tests/support/alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#include <Eigen/Core>

namespace isc::test {
namespace {
std::atomic<std::size_t> g_allocations{0};
}

std::size_t heapAllocations() noexcept { return g_allocations.load(std::memory_order_relaxed); }

NoAllocGuard::NoAllocGuard() noexcept : start_(heapAllocations()) {
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(false);
#endif
}

NoAllocGuard::~NoAllocGuard() {
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(true);
#endif
}

void countAllocation() noexcept { g_allocations.fetch_add(1, std::memory_order_relaxed); }

}  // namespace isc::test

#if defined(ISC_SANITIZED)
// The sanitizer owns malloc; it calls this hook for every allocation it serves.
extern "C" void __sanitizer_install_malloc_and_free_hooks(void (*)(const volatile void*, std::size_t),
                                                          void (*)(const volatile void*));
namespace {
void onMalloc(const volatile void*, std::size_t) { isc::test::countAllocation(); }
void onFree(const volatile void*) {}
[[maybe_unused]] const int g_hooks = (__sanitizer_install_malloc_and_free_hooks(onMalloc, onFree), 0);
}  // namespace
#else
// Interpose the C allocator: glibc exports its implementation as __libc_*.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  isc::test::countAllocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
  isc::test::countAllocation();
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
  isc::test::countAllocation();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  isc::test::countAllocation();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  isc::test::countAllocation();
  *out = __libc_memalign(a, n);
  return *out ? 0 : 12;  // ENOMEM
}
void free(void* p) { __libc_free(p); }
}

// operator new ends in malloc in libstdc++, which the interposer above already counts.
#endif
