// libFuzzer harness: Virtuose UDP datagrams (drivers/virtuose/virtuose_wire.hpp over
// drivers/common/datagram.hpp). See fuzz_datagram_common.hpp for the input layout.
#include "drivers/virtuose/virtuose_wire.hpp"
#include "tests/fuzz/fuzz_datagram_common.hpp"

namespace {
namespace vw = isc::drivers::virtuose::wire;

struct VirtuoseCodec {
  using State = vw::StatePayload;
  using Command = vw::CommandPayload;
  static constexpr isc::drivers::datagram::FrameSpec kStateFrame = vw::kStateFrame;
  static constexpr isc::drivers::datagram::FrameSpec kCommandFrame = vw::kCommandFrame;
  static bool decodeState(const std::uint8_t* in, State& s) noexcept { return vw::decodeState(in, s); }
  static void encodeState(const State& s, std::uint8_t* out) noexcept { vw::encodeState(s, out); }
  static bool decodeCommand(const std::uint8_t* in, Command& c) noexcept { return vw::decodeCommand(in, c); }
  static void encodeCommand(const Command& c, std::uint8_t* out) noexcept { vw::encodeCommand(c, out); }
  static bool sameState(const State& a, const State& b) {
    for (int i = 0; i < 4; ++i) {
      if (!isc::fuzz::sameBits(a.position[i], b.position[i]) || !isc::fuzz::sameBits(a.velocity[i], b.velocity[i]))
        return false;
    }
    return a.buttons == b.buttons && a.deviceStatus == b.deviceStatus;
  }
  static bool sameCommand(const Command& a, const Command& b) {
    using isc::fuzz::sameBits;
    for (int i = 0; i < 4; ++i) {
      if (!sameBits(a.force[i], b.force[i]) || !sameBits(a.setPoint[i], b.setPoint[i]) ||
          !sameBits(a.stiffness[i], b.stiffness[i]) || !sameBits(a.damping[i], b.damping[i]) ||
          !sameBits(a.maxForce[i], b.maxForce[i]))
        return false;
    }
    return a.flags == b.flags && a.mode == b.mode && sameBits(a.maxEnergy, b.maxEnergy) &&
           sameBits(a.initialEnergy, b.initialEnergy);
  }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The command's reason agrees with its verdict on any payload (the device end counts it).
  if (size >= 1 + sizeof(vw::CommandPayload)) {
    vw::CommandPayload c{};
    const bool ok = vw::decodeCommand(data + 1, c);
    ISC_FUZZ_CHECK(ok == (vw::classifyCommand(data + 1) == 0));
    ISC_FUZZ_CHECK(vw::classifyCommand(data + 1) < static_cast<std::uint8_t>(vw::CommandReject::kCount));
  }
  return isc::fuzz::fuzzDatagram<VirtuoseCodec>(data, size);
}
