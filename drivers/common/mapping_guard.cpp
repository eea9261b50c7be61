#include "drivers/common/mapping_guard.hpp"

#include <signal.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>

namespace isc::drivers {
namespace {

struct Region {
  std::atomic<std::uintptr_t> base{0};  ///< 0: free slot
  std::atomic<std::size_t> size{0};
  std::atomic<int> protection{0};
  std::atomic<bool> truncated{false};
};

// Process-wide by nature: a signal handler has nowhere else to look. Slots are claimed
// at start-up (under the mutex) and read lock-free by the handler.
Region g_regions[MappingGuard::kMaxRegions];
std::mutex g_registration;
bool g_installed = false;

void onSigbus(int signal, siginfo_t* info, void*) {
  const auto address = reinterpret_cast<std::uintptr_t>(info->si_addr);
  for (Region& r : g_regions) {
    const std::uintptr_t base = r.base.load(std::memory_order_acquire);
    const std::size_t size = r.size.load(std::memory_order_relaxed);
    if (base == 0 || address < base || address >= base + size) continue;
    void* fresh = ::mmap(reinterpret_cast<void*>(base), size, r.protection.load(std::memory_order_relaxed),
                         MAP_FIXED | MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (fresh != MAP_FAILED) {
      r.truncated.store(true, std::memory_order_release);
      return;  // the access is retried on the zero pages
    }
    break;
  }
  // Not ours (or the replacement failed): the default action, as if no handler existed.
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(signal, &dfl, nullptr);
}

}  // namespace

const std::atomic<bool>* MappingGuard::watch(void* base, std::size_t size, int protection) {
  std::lock_guard<std::mutex> lock(g_registration);
  if (!g_installed) {
    struct sigaction sa {};
    sa.sa_sigaction = onSigbus;
    sa.sa_flags = SA_SIGINFO;
    sigemptyset(&sa.sa_mask);
    if (::sigaction(SIGBUS, &sa, nullptr) != 0) {
      throw std::runtime_error(std::string("cannot install the SIGBUS handler for shared memory: ") + std::strerror(errno));
    }
    g_installed = true;
  }
  for (Region& r : g_regions) {
    if (r.base.load(std::memory_order_relaxed) != 0) continue;
    r.size.store(size, std::memory_order_relaxed);
    r.protection.store(protection, std::memory_order_relaxed);
    r.truncated.store(false, std::memory_order_relaxed);
    r.base.store(reinterpret_cast<std::uintptr_t>(base), std::memory_order_release);
    return &r.truncated;
  }
  throw std::runtime_error("more than " + std::to_string(kMaxRegions) + " guarded shared-memory mappings");
}

void MappingGuard::unwatch(void* base) noexcept {
  std::lock_guard<std::mutex> lock(g_registration);
  for (Region& r : g_regions) {
    if (r.base.load(std::memory_order_relaxed) == reinterpret_cast<std::uintptr_t>(base)) {
      r.base.store(0, std::memory_order_release);
    }
  }
}

}  // namespace isc::drivers
