#pragma once
// Which valid datagrams of a link are taken, by their (session, sequence) and time:
// pure logic, no socket, so it is fuzzed and tested alone (docs/protocols.md, "Sessions
// and sequences").
//   - Within the current session a sequence must increase, by at most maxJump: a
//     duplicate, replayed, reordered or delayed datagram is stale, and a forged one far
//     ahead (2^64 − 1) is refused instead of locking out every genuine one after it.
//   - Another session is a restarted (rebooted) sender; it is taken only once the current
//     session has gone silent for the link timeout, so a stranger's datagrams cannot take
//     over a live link; a device that reboots is back after one link timeout.
//   - After the link timeout without an accepted datagram, the next valid one is taken
//     whatever its session and sequence (resynchronisation): no state, forged or not,
//     can keep a link locked for longer than one timeout after its sender stops.
#include <cstdint>

namespace isc::drivers {

class LinkAcceptor {
 public:
  enum class Verdict : std::uint8_t {
    kAccept,          ///< next in the current session
    kAcceptFirst,     ///< the first datagram ever
    kAcceptResync,    ///< after a silence: a new session (restart) or a jump in the same one
    kStale,           ///< same session, not newer than the last accepted
    kTooFarAhead,     ///< same session, more than maxJump ahead
    kOtherSession,    ///< another session while the current one is alive
  };

  LinkAcceptor(double linkTimeout, std::uint64_t maxJump) noexcept : timeout_(linkTimeout), maxJump_(maxJump) {}

  /// The verdict for a valid datagram (session, sequence) received at `now` (s); commits
  /// it as the newest accepted when it is one of the accept verdicts.
  Verdict offer(std::uint32_t session, std::uint64_t sequence, double now) noexcept {
    const Verdict v = judge(session, sequence, now);
    if (v == Verdict::kAccept || v == Verdict::kAcceptFirst || v == Verdict::kAcceptResync) {
      session_ = session;
      last_ = sequence;
      lastAccept_ = now;
      any_ = true;
    }
    return v;
  }

  static bool accepted(Verdict v) noexcept {
    return v == Verdict::kAccept || v == Verdict::kAcceptFirst || v == Verdict::kAcceptResync;
  }

  bool any() const noexcept { return any_; }
  std::uint32_t session() const noexcept { return session_; }
  std::uint64_t lastSequence() const noexcept { return last_; }
  double lastAccept() const noexcept { return lastAccept_; }
  /// The link is up: something was accepted within the timeout.
  bool up(double now) const noexcept { return any_ && now - lastAccept_ <= timeout_; }

 private:
  Verdict judge(std::uint32_t session, std::uint64_t sequence, double now) const noexcept {
    if (!any_) return Verdict::kAcceptFirst;
    if (now - lastAccept_ > timeout_) return Verdict::kAcceptResync;
    if (session != session_) return Verdict::kOtherSession;
    if (sequence <= last_) return Verdict::kStale;
    if (sequence - last_ > maxJump_) return Verdict::kTooFarAhead;
    return Verdict::kAccept;
  }

  double timeout_;
  std::uint64_t maxJump_;
  std::uint32_t session_ = 0;
  std::uint64_t last_ = 0;
  double lastAccept_ = 0.0;
  bool any_ = false;
};

}  // namespace isc::drivers
