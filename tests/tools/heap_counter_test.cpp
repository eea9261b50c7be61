// The allocation counter the no-allocation tests and isc-audit rely on must see
// allocations, or every "0 allocations" result would be vacuous.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "tests/support/alloc_counter.hpp"

namespace isc {
namespace {

TEST(HeapCounter, CountsOperatorNewAndMalloc) {
  test::NoAllocGuard guard;
  auto p = std::make_unique<std::vector<double>>(1000);
  EXPECT_GE(guard.allocations(), 2u);  // the vector object and its buffer
  void* volatile raw = std::malloc(64);  // volatile: the compiler may not elide the pair
  EXPECT_GE(guard.allocations(), 3u);
  std::free(raw);
  EXPECT_EQ(p->size(), 1000u);
}

}  // namespace
}  // namespace isc
