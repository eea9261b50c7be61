// libFuzzer harness: CAN frames from the bus into the CiA 402 host side
// (drivers/can/cia402_bus.hpp). A fake transport hands the bus fuzzer-made frames
// (any COB-ID, DLC 0..15, standard or extended) and a fake clock advances on demand;
// the input is a small program of bus operations:
//
//   header (8 bytes): nodeIds[6] (0..255 raw: a bad set is rejected by the
//                     constructor), countsPerRad selector, direction/offset selector
//   then opcodes, each 1 byte (+ arguments):
//     0x00-0x7F  queue one frame: bits 0-2 pick the COB-ID base (NMT, SYNC/EMCY,
//                TPDO1, RPDO1, heartbeat, raw 16-bit, raw 29-bit extended), bit 3 picks
//                a configured node id or a raw one; args: id byte(s), dlc, dlc bytes
//     0x80       read()
//     0x81       writePositionTargets(6 doubles from the input)
//     0x82-0x86  enable / disable / quickStop / faultReset / start
//     0x87       advance the clock by (arg byte) ms
//     0x88       next sends fail (arg byte: 0 ok, 1 wouldBlock, 2 error)
//     others     read()
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <deque>
#include <exception>
#include <memory>

#include "drivers/can/cia402.hpp"
#include "drivers/can/cia402_bus.hpp"
#include "hal/clock.hpp"

namespace {
using namespace isc::drivers;

#define ISC_FUZZ_CHECK(cond) \
  do {                       \
    if (!(cond)) __builtin_trap(); \
  } while (0)

class Input {
 public:
  Input(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  bool empty() const { return i_ >= n_; }
  std::uint8_t u8() { return i_ < n_ ? d_[i_++] : 0; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::uint32_t u32() { return u16() | (static_cast<std::uint32_t>(u16()) << 16); }
  std::uint64_t u64() { return u32() | (static_cast<std::uint64_t>(u32()) << 32); }
  double f64() {
    const std::uint64_t b = u64();
    double v;
    std::memcpy(&v, &b, sizeof v);
    return v;
  }

 private:
  const std::uint8_t* d_;
  std::size_t n_;
  std::size_t i_ = 0;
};

class FuzzTransport final : public CanTransport {
 public:
  CanIo send(const CanFrame& frame) noexcept override {
    ISC_FUZZ_CHECK(frame.dlc <= 8);
    ++sent;
    return sendResult;
  }
  CanIo receive(CanFrame& frame) noexcept override {
    if (queue.empty()) return CanIo::kWouldBlock;
    frame = queue.front();
    queue.pop_front();
    return CanIo::kOk;
  }
  std::deque<CanFrame> queue;
  CanIo sendResult = CanIo::kOk;
  std::uint64_t sent = 0;
};

class FuzzClock final : public isc::hal::Clock {
 public:
  double now() const noexcept override { return t; }
  double t = 100.0;
};

constexpr std::array<double, 8> kCountsPerRad{1.0e5, 1.0, 1.0e-3, 4096.0, 1.0e7, 2147483647.0, 1.0e12, 0.5};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 8 || size > 4096) return 0;
  Input in(data, size);
  Cia402BusConfig config;
  for (auto& id : config.nodeIds) id = in.u8();
  const std::uint8_t scaleSel = in.u8();
  const std::uint8_t offsetSel = in.u8();
  for (std::size_t j = 0; j < config.scaling.size(); ++j) {
    config.scaling[j].countsPerRad = kCountsPerRad[(scaleSel + j) % kCountsPerRad.size()];
    config.scaling[j].direction = ((offsetSel >> (j % 8)) & 1u) != 0 ? -1 : 1;
    config.scaling[j].offset = (offsetSel & 0x80u) != 0 ? static_cast<std::int32_t>(0x7FFFFFF0 - 1000 * j) : 0;
  }
  FuzzTransport transport;
  FuzzClock clock;
  std::unique_ptr<Cia402Bus> busPtr;
  try {
    busPtr = std::make_unique<Cia402Bus>(config, transport, clock);
  } catch (const std::exception&) {
    return 0;  // invalid node ids: rejected at start-up, as documented
  }
  Cia402Bus& bus = *busPtr;

  constexpr std::array<std::uint32_t, 5> kBases{cia402::kNmtId, cia402::kEmcyBase, cia402::kTpdo1Base,
                                               cia402::kRpdo1Base, cia402::kHeartbeatBase};
  int ops = 0;
  while (!in.empty() && ops++ < 512) {
    const std::uint8_t op = in.u8();
    if (op < 0x80) {
      CanFrame f;
      const unsigned sel = op & 7u;
      if (sel < kBases.size()) {
        const std::uint8_t nodeByte = in.u8();
        const std::uint32_t node = (op & 8u) != 0 ? config.nodeIds[nodeByte % 6] : nodeByte;
        f.id = kBases[sel] + node;
      } else if (sel == 5) {
        f.id = in.u16();
      } else {
        f.id = in.u32() & 0x1FFFFFFFu;
        f.extended = true;
      }
      if ((op & 0x10u) != 0) f.extended = !f.extended;
      f.dlc = static_cast<std::uint8_t>(in.u8() & 0x0Fu);
      for (std::size_t i = 0; i < f.dlc && i < f.data.size(); ++i) f.data[i] = in.u8();
      if (transport.queue.size() < 1024) transport.queue.push_back(f);
      continue;
    }
    switch (op) {
      case 0x81: {
        isc::JointVector target;
        for (Eigen::Index i = 0; i < target.size(); ++i) target[i] = in.f64();
        (void)bus.writePositionTargets(target);
        break;
      }
      case 0x82: (void)bus.enable(); break;
      case 0x83: (void)bus.disable(); break;
      case 0x84: (void)bus.quickStop(); break;
      case 0x85: (void)bus.faultReset(); break;
      case 0x86: (void)bus.start(); break;
      case 0x87: clock.t += 1e-3 * in.u8(); break;
      case 0x88: {
        const std::uint8_t r = in.u8() % 3;
        transport.sendResult = r == 0 ? CanIo::kOk : (r == 1 ? CanIo::kWouldBlock : CanIo::kError);
        break;
      }
      default: {
        const isc::hal::JointDriveState s = bus.read();
        ISC_FUZZ_CHECK(std::isfinite(s.timestamp) && s.timestamp <= clock.t);
        for (Eigen::Index i = 0; i < s.position.size(); ++i) {
          ISC_FUZZ_CHECK(std::isfinite(s.position[i]));
          ISC_FUZZ_CHECK(std::isfinite(s.velocity[i]));
        }
        for (const auto st : s.status) ISC_FUZZ_CHECK(st <= isc::hal::DriveStatus::kLinkLost);
        break;
      }
    }
  }
  const Cia402BusCounters& c = bus.counters();
  ISC_FUZZ_CHECK(c.framesSent + c.sendErrors <= transport.sent);
  ISC_FUZZ_CHECK(c.tpdoReceived + c.heartbeatsReceived + c.emcyReceived + c.badLength + c.unknownFrames ==
                 c.framesReceived);
  return 0;
}
