#pragma once
// Heap-allocation accounting for the process that links it (isc-audit, the tests): every
// malloc, calloc, realloc and aligned allocation — and through them operator new — is
// counted; in sanitizer builds, where the sanitizer owns malloc, through its hook.
namespace isc::heap {
/// Allocations so far.
unsigned long long allocations() noexcept;
}  // namespace isc::heap
