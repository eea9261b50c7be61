#pragma once
namespace isc::audit {
/// Heap allocations so far (0 forever in sanitizer builds, where the sanitizer owns malloc).
unsigned long long heapAllocations() noexcept;
}  // namespace isc::audit
