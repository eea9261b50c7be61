// libFuzzer harness: joint-drive UDP datagrams (drivers/joint_udp/joint_udp_wire.hpp
// over drivers/common/datagram.hpp). See fuzz_datagram_common.hpp for the input layout.
#include "drivers/joint_udp/joint_udp_wire.hpp"
#include "tests/fuzz/fuzz_datagram_common.hpp"

namespace {
namespace jw = isc::drivers::joint_udp::wire;

struct JointCodec {
  using State = jw::StatePayload;
  using Command = jw::CommandPayload;
  static constexpr isc::drivers::datagram::FrameSpec kStateFrame = jw::kStateFrame;
  static constexpr isc::drivers::datagram::FrameSpec kCommandFrame = jw::kCommandFrame;
  static bool decodeState(const std::uint8_t* in, State& s) noexcept { return jw::decodeState(in, s); }
  static void encodeState(const State& s, std::uint8_t* out) noexcept { jw::encodeState(s, out); }
  static bool decodeCommand(const std::uint8_t* in, Command& c) noexcept { return jw::decodeCommand(in, c); }
  static void encodeCommand(const Command& c, std::uint8_t* out) noexcept { jw::encodeCommand(c, out); }
  static bool sameState(const State& a, const State& b) {
    for (int i = 0; i < 6; ++i) {
      if (!isc::fuzz::sameBits(a.position[i], b.position[i]) || !isc::fuzz::sameBits(a.velocity[i], b.velocity[i]) ||
          a.status[i] != b.status[i])
        return false;
    }
    return true;
  }
  static bool sameCommand(const Command& a, const Command& b) {
    for (int i = 0; i < 6; ++i) {
      if (!isc::fuzz::sameBits(a.target[i], b.target[i])) return false;
    }
    return a.mode == b.mode && a.faultResetCount == b.faultResetCount;
  }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return isc::fuzz::fuzzDatagram<JointCodec>(data, size);
}
