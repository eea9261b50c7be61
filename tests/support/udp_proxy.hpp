#pragma once
// A UDP forwarder for link tests, between a device-side endpoint and the PC driver,
// on 127.0.0.1 only. Datagrams from the device are subject to a script of faults
// (drop, duplicate, corrupt, hold for later = delay/reorder); datagrams from the
// driver are forwarded unchanged. Single-threaded and bounded: pump() drains what is
// pending, waiting at most a few ms for datagrams the test says are in flight.
#include <time.h>

#include <array>
#include <cstdint>
#include <deque>
#include <vector>

#include "drivers/common/datagram.hpp"
#include "drivers/common/udp_socket.hpp"

namespace isc::test {

class UdpProxy {
 public:
  enum class Action { kForward, kDrop, kDuplicate, kCorrupt, kHold };

  UdpProxy() : deviceSide_("127.0.0.1", 0), driverSide_("127.0.0.1", 0) {}

  /// Ports the device and the driver are bound to.
  void connect(std::uint16_t devicePort, std::uint16_t driverPort) {
    device_ = drivers::makeAddress("127.0.0.1", devicePort);
    driver_ = drivers::makeAddress("127.0.0.1", driverPort);
  }
  /// What the device must send to, and what the driver must accept as its peer.
  std::uint16_t deviceFacingPort() const { return deviceSide_.localPort(); }
  std::uint16_t driverFacingPort() const { return driverSide_.localPort(); }

  /// Actions for the next device → driver datagrams, in order; then forward.
  void script(std::initializer_list<Action> actions) { script_.insert(script_.end(), actions); }
  /// While set, every device → driver datagram is dropped (cable pulled).
  void setBlackhole(bool on) { blackhole_ = on; }

  /// Forwards pending datagrams both ways; waits (≤ 20 ms) until `expectFromDevice`
  /// device datagrams were taken. Returns the number taken from the device.
  int pump(int expectFromDevice = 0) {
    int fromDevice = 0;
    for (int spin = 0; spin < 200; ++spin) {
      bool any = false;
      std::size_t n = 0;
      sockaddr_in from{};
      while (deviceSide_.receive(buf_.data(), buf_.size(), n, from) == drivers::UdpSocket::Receive::kDatagram) {
        any = true;
        ++fromDevice;
        handleFromDevice(n);
      }
      while (driverSide_.receive(buf_.data(), buf_.size(), n, from) == drivers::UdpSocket::Receive::kDatagram) {
        any = true;
        deviceSide_.sendTo(device_, buf_.data(), n);
      }
      if (fromDevice >= expectFromDevice && !any) break;
      if (fromDevice < expectFromDevice) {
        timespec ts{0, 100000};
        nanosleep(&ts, nullptr);
      }
    }
    return fromDevice;
  }

  /// Sends the held datagrams to the driver, oldest first.
  void releaseHeld() {
    for (const auto& d : held_) driverSide_.sendTo(driver_, d.data(), d.size());
    held_.clear();
  }
  /// Sends raw bytes to the driver from the peer address it trusts.
  void injectToDriver(const std::uint8_t* data, std::size_t size) { driverSide_.sendTo(driver_, data, size); }
  /// Sends raw bytes to the device from the peer address it trusts.
  void injectToDevice(const std::uint8_t* data, std::size_t size) { deviceSide_.sendTo(device_, data, size); }

 private:
  void handleFromDevice(std::size_t n) {
    if (blackhole_) return;
    Action a = Action::kForward;
    if (!script_.empty()) {
      a = script_.front();
      script_.pop_front();
    }
    switch (a) {
      case Action::kForward: driverSide_.sendTo(driver_, buf_.data(), n); break;
      case Action::kDrop: break;
      case Action::kDuplicate:
        driverSide_.sendTo(driver_, buf_.data(), n);
        driverSide_.sendTo(driver_, buf_.data(), n);
        break;
      case Action::kCorrupt:
        buf_[drivers::datagram::kHeaderSize + 3] ^= 0x10;  // a payload byte
        driverSide_.sendTo(driver_, buf_.data(), n);
        break;
      case Action::kHold: held_.emplace_back(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(n)); break;
    }
  }

  drivers::UdpSocket deviceSide_;
  drivers::UdpSocket driverSide_;
  sockaddr_in device_{};
  sockaddr_in driver_{};
  std::deque<Action> script_;
  std::vector<std::vector<std::uint8_t>> held_;
  std::array<std::uint8_t, 2048> buf_{};
  bool blackhole_ = false;
};

/// Waits ≤ 20 ms for loopback delivery by calling read() until pred(result) holds.
template <class Read, class Pred>
auto readUntil(Read&& read, Pred&& pred) {
  auto r = read();
  for (int i = 0; i < 200 && !pred(r); ++i) {
    timespec ts{0, 100000};
    nanosleep(&ts, nullptr);
    r = read();
  }
  return r;
}

}  // namespace isc::test
