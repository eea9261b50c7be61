// Interposes the C allocator (glibc exports its implementation as __libc_*), so a
// process can prove its real-time loop allocates nothing after start-up.
#include <atomic>
#include <cstddef>

#include "tools/common/heap_counter.hpp"

namespace {
std::atomic<unsigned long long> g_count{0};
}

namespace isc::heap {
unsigned long long allocations() noexcept { return g_count.load(std::memory_order_relaxed); }
}  // namespace isc::heap

#if defined(ISC_SANITIZED)
// The sanitizer owns malloc; count through its allocation hook instead.
extern "C" void __sanitizer_install_malloc_and_free_hooks(void (*)(const volatile void*, std::size_t),
                                                          void (*)(const volatile void*));
namespace {
void onMalloc(const volatile void*, std::size_t) { g_count.fetch_add(1, std::memory_order_relaxed); }
void onFree(const volatile void*) {}
[[maybe_unused]] const int g_hooks = (__sanitizer_install_malloc_and_free_hooks(onMalloc, onFree), 0);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  g_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
  g_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
  g_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  g_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  g_count.fetch_add(1, std::memory_order_relaxed);
  *out = __libc_memalign(a, n);
  return *out ? 0 : 12;
}
void free(void* p) { __libc_free(p); }
}
#endif
