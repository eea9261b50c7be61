#pragma once
// A safety net for shared-memory mappings another process can truncate. Touching a page
// of a mapped POSIX shm segment beyond its (new) end raises SIGBUS, which would kill the
// 1 kHz loop (the vision segment, the telemetry ring) or the recorder. Every such mapping
// is registered here; a SIGBUS inside one maps private zero pages over the whole region
// (same address, same protection), raises the region's flag and returns, so the faulting
// access is retried on the zero pages: a reader sees a record with no valid header, a
// writer writes into memory nobody else sees. The owner of the mapping polls the flag
// (one relaxed load, no system call) and reports the loss. A SIGBUS anywhere else is
// what it always was: the default action.
//
// The handler calls mmap(2), which POSIX does not list as async-signal-safe; on Linux it
// is a plain system call with no lock in user space, the same thing language runtimes do
// in their fault handlers. Registration happens at start-up only.
#include <atomic>
#include <cstddef>

namespace isc::drivers {

class MappingGuard {
 public:
  static constexpr int kMaxRegions = 16;

  /// Registers [base, base + size) mapped with `protection` (PROT_* bits) and installs the
  /// SIGBUS handler on first use. Returns the region's truncation flag. Throws
  /// std::runtime_error when the table is full or the handler cannot be installed.
  static const std::atomic<bool>* watch(void* base, std::size_t size, int protection);
  /// Forgets the region starting at base (before it is unmapped).
  static void unwatch(void* base) noexcept;
};

}  // namespace isc::drivers
