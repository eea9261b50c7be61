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
    accept,          ///< next in the current session
    acceptFirst,     ///< the first datagram ever
    acceptResync,    ///< after a silence: a new session (restart) or a jump in the same one
    stale,           ///< same session, not newer than the last accepted
    tooFarAhead,     ///< same session, more than maxJump ahead
    otherSession,    ///< another session while the current one is alive
  };

  LinkAcceptor(double linkTimeout, std::uint64_t maxJump) noexcept : timeout_(linkTimeout), maxJump_(maxJump) {}

  /// The verdict for a valid datagram (session, sequence) received at `now` (s); commits
  /// it as the newest accepted when it is one of the accept verdicts.
  Verdict offer(std::uint32_t session, std::uint64_t sequence, double now) noexcept {
    const Verdict v = judge(session, sequence, now);
    if (v == Verdict::accept || v == Verdict::acceptFirst || v == Verdict::acceptResync) {
      session_ = session;
      last_ = sequence;
      lastAccept_ = now;
      any_ = true;
    }
    return v;
  }

  static bool accepted(Verdict v) noexcept {
    return v == Verdict::accept || v == Verdict::acceptFirst || v == Verdict::acceptResync;
  }

  bool any() const noexcept { return any_; }
  std::uint32_t session() const noexcept { return session_; }
  std::uint64_t lastSequence() const noexcept { return last_; }
  double lastAccept() const noexcept { return lastAccept_; }
  /// The link is up: something was accepted within the timeout.
  bool up(double now) const noexcept { return any_ && now - lastAccept_ <= timeout_; }

 private:
  Verdict judge(std::uint32_t session, std::uint64_t sequence, double now) const noexcept {
    if (!any_) return Verdict::acceptFirst;
    if (now - lastAccept_ > timeout_) return Verdict::acceptResync;
    if (session != session_) return Verdict::otherSession;
    if (sequence <= last_) return Verdict::stale;
    if (sequence - last_ > maxJump_) return Verdict::tooFarAhead;
    return Verdict::accept;
  }

  double timeout_;
  std::uint64_t maxJump_;
  std::uint32_t session_ = 0;
  std::uint64_t last_ = 0;
  double lastAccept_ = 0.0;
  bool any_ = false;
};

}  // namespace isc::drivers
