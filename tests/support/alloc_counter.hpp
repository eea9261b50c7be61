#pragma once
// Heap-allocation accounting for tests of real-time code. Every operator new and
// (outside sanitizer builds, where the sanitizer's own hook is used instead) every
// malloc/calloc/realloc of the process is counted.
#include <cstddef>

namespace isc::test {

std::size_t heapAllocations() noexcept;

/// Counts allocations over its lifetime; with EIGEN_RUNTIME_NO_MALLOC it also makes
/// Eigen abort on any allocation it would make while the guard is alive.
class NoAllocGuard {
 public:
  NoAllocGuard() noexcept;
  ~NoAllocGuard();
  NoAllocGuard(const NoAllocGuard&) = delete;
  NoAllocGuard& operator=(const NoAllocGuard&) = delete;

  std::size_t allocations() const noexcept { return heapAllocations() - start_; }

 private:
  std::size_t start_;
};

}  // namespace isc::test
