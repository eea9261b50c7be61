#pragma once
// The gripper arm's measured joints over the last ticks, so that a vision sample is combined
// with the arm as it stood when the image was captured. bT_o = bT_g(FK(q)) · (cT_g)⁻¹ · cT_o
// holds only with q and the image of the same instant: with q of now, every motion of the
// gripper during the tracker's latency moves the object estimate with it — and the gripper
// follows the estimate, so the error feeds itself (the wrist wandering at the goal under
// vision noise, docs/corrector.md, "The object estimate"). Fixed capacity, no allocation.
#include <array>
#include <cstddef>

#include "control/math/types.hpp"

namespace isc {

class JointHistory {
 public:
  /// 1.024 s at 1 kHz: beyond the default vision_max_age_ms (250); an older capture takes the
  /// oldest entry (older()).
  static constexpr std::size_t kCapacity = 1024;

  void clear() noexcept { size_ = 0; }

  /// The joints measured at tick time t (s, increasing from call to call).
  void push(double t, const JointVector& q) noexcept {
    head_ = (head_ + 1) % kCapacity;
    entries_[head_] = Entry{t, q};
    if (size_ < kCapacity) ++size_;
  }

  /// The joints of the latest tick at or before t; the oldest kept when t is older than all
  /// of them (counted by older()). Call after at least one push().
  const JointVector& at(double t) noexcept {
    std::size_t i = head_;
    for (std::size_t n = 1; n < size_ && entries_[i].t > t; ++n) i = (i + kCapacity - 1) % kCapacity;
    if (entries_[i].t > t) ++older_;
    return entries_[i].q;
  }

  bool empty() const noexcept { return size_ == 0; }
  /// Lookups older than the history (the oldest entry was used instead).
  std::size_t older() const noexcept { return older_; }

 private:
  struct Entry {
    double t = 0.0;
    JointVector q = JointVector::Zero();
  };
  std::array<Entry, kCapacity> entries_{};
  std::size_t head_ = kCapacity - 1;
  std::size_t size_ = 0;
  std::size_t older_ = 0;
};

}  // namespace isc
