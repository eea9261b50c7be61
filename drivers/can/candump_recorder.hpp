#pragma once
// Records CAN traffic in candump's log format, one frame a line:
//   (1700000000.000000) can0 123#DEADBEEF
// into a buffer allocated once at construction; record() is noexcept and
// allocation-free (a full buffer counts the frame as dropped). flush() writes the
// buffer to a FILE* and empties it: call it outside the 1 kHz loop (it blocks).
// Timestamps are the hal::Clock seconds the caller passes (monotonic, not wall time).
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/can/can_transport.hpp"
#include "hal/clock.hpp"

namespace isc::drivers {

class CandumpRecorder {
 public:
  static constexpr std::size_t kMaxLineLength = 64;

  /// capacityBytes: buffer size (allocated here); interfaceName: the name written on each line.
  CandumpRecorder(std::size_t capacityBytes, std::string interfaceName);

  void record(double timestamp, const CanFrame& frame) noexcept;
  std::string_view text() const noexcept { return {buffer_.data(), used_}; }
  std::size_t droppedFrames() const noexcept { return dropped_; }
  /// Not real-time: writes and clears. Returns false on a write error.
  bool flush(std::FILE* out) noexcept;
  void clear() noexcept { used_ = 0; }

 private:
  std::vector<char> buffer_;
  std::size_t used_ = 0;
  std::size_t dropped_ = 0;
  std::string interface_;
};

/// A CanTransport that records every frame sent or received through it.
class RecordingCanTransport final : public CanTransport {
 public:
  RecordingCanTransport(CanTransport& inner, CandumpRecorder& recorder, const hal::Clock& clock) noexcept
      : inner_(inner), recorder_(recorder), clock_(clock) {}
  CanIo send(const CanFrame& frame) noexcept override {
    const CanIo r = inner_.send(frame);
    if (r == CanIo::kOk) recorder_.record(clock_.now(), frame);
    return r;
  }
  CanIo receive(CanFrame& frame) noexcept override {
    const CanIo r = inner_.receive(frame);
    if (r == CanIo::kOk) recorder_.record(clock_.now(), frame);
    return r;
  }

 private:
  CanTransport& inner_;
  CandumpRecorder& recorder_;
  const hal::Clock& clock_;
};

}  // namespace isc::drivers
