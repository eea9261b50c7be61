#include "tests/support/alloc_counter.hpp"

#include <Eigen/Core>

#include "tools/common/heap_counter.hpp"

namespace isc::test {

std::size_t heapAllocations() noexcept { return static_cast<std::size_t>(heap::allocations()); }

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

}  // namespace isc::test
