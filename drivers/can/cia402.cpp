#include "drivers/can/cia402.hpp"

#include "drivers/common/little_endian.hpp"

namespace isc::drivers::cia402 {

State decodeStatusword(std::uint16_t sw) noexcept {
  // CiA 402 table 30: x = don't care.
  if ((sw & 0x004F) == 0x0000) return State::kNotReadyToSwitchOn;
  if ((sw & 0x004F) == 0x0040) return State::kSwitchOnDisabled;
  if ((sw & 0x006F) == 0x0021) return State::kReadyToSwitchOn;
  if ((sw & 0x006F) == 0x0023) return State::kSwitchedOn;
  if ((sw & 0x006F) == 0x0027) return State::kOperationEnabled;
  if ((sw & 0x006F) == 0x0007) return State::kQuickStopActive;
  if ((sw & 0x004F) == 0x000F) return State::kFaultReactionActive;
  if ((sw & 0x004F) == 0x0008) return State::kFault;
  return State::kNotReadyToSwitchOn;  // reserved combinations: treat as not ready
}

std::uint16_t statuswordOf(State state) noexcept {
  switch (state) {
    case State::kNotReadyToSwitchOn: return 0x0000;
    case State::kSwitchOnDisabled: return 0x0040;
    case State::kReadyToSwitchOn: return 0x0031;
    case State::kSwitchedOn: return 0x0033;
    case State::kOperationEnabled: return 0x0037;
    case State::kQuickStopActive: return 0x0017;
    case State::kFaultReactionActive: return 0x001F;
    case State::kFault: return 0x0018;
  }
  return 0x0000;
}

namespace {
CanFrame frame(std::uint32_t id, std::uint8_t dlc) noexcept {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  return f;
}
}  // namespace

CanFrame makeNmt(NmtCommand command, std::uint8_t nodeId) noexcept {
  CanFrame f = frame(kNmtId, 2);
  f.data[0] = command;
  f.data[1] = nodeId;
  return f;
}

CanFrame makeSync() noexcept {
  return frame(kSyncId, 0);
}

CanFrame makeRpdo1(std::uint8_t nodeId, const Rpdo1& pdo) noexcept {
  CanFrame f = frame(kRpdo1Base + nodeId, 6);
  le::Writer w(f.data.data());
  w.u16(pdo.controlword);
  w.i32(pdo.targetPosition);
  return f;
}

CanFrame makeTpdo1(std::uint8_t nodeId, const Tpdo1& pdo) noexcept {
  CanFrame f = frame(kTpdo1Base + nodeId, 6);
  le::Writer w(f.data.data());
  w.u16(pdo.statusword);
  w.i32(pdo.actualPosition);
  return f;
}

CanFrame makeEmcy(std::uint8_t nodeId, const Emcy& emcy) noexcept {
  CanFrame f = frame(kEmcyBase + nodeId, 8);
  le::Writer w(f.data.data());
  w.u16(emcy.errorCode);
  w.u8(emcy.errorRegister);
  return f;
}

CanFrame makeHeartbeat(std::uint8_t nodeId, NmtState state) noexcept {
  CanFrame f = frame(kHeartbeatBase + nodeId, 1);
  f.data[0] = state;
  return f;
}

bool decodeRpdo1(const CanFrame& f, Rpdo1& pdo) noexcept {
  if (f.dlc != 6) return false;
  le::Reader r(f.data.data());
  pdo.controlword = r.u16();
  pdo.targetPosition = r.i32();
  return true;
}

bool decodeTpdo1(const CanFrame& f, Tpdo1& pdo) noexcept {
  if (f.dlc != 6) return false;
  le::Reader r(f.data.data());
  pdo.statusword = r.u16();
  pdo.actualPosition = r.i32();
  return true;
}

bool decodeEmcy(const CanFrame& f, Emcy& emcy) noexcept {
  if (f.dlc != 8) return false;
  le::Reader r(f.data.data());
  emcy.errorCode = r.u16();
  emcy.errorRegister = r.u8();
  return true;
}

CanFrame makeSdoDownload(std::uint8_t nodeId, std::uint16_t index, std::uint8_t sub, std::uint32_t value) noexcept {
  CanFrame f = frame(kSdoRxBase + nodeId, 8);
  f.data[0] = 0x23;  // initiate download, expedited, size indicated, 4 bytes
  f.data[1] = static_cast<std::uint8_t>(index);
  f.data[2] = static_cast<std::uint8_t>(index >> 8);
  f.data[3] = sub;
  for (int i = 0; i < 4; ++i) f.data[static_cast<std::size_t>(4 + i)] = static_cast<std::uint8_t>(value >> (8 * i));
  return f;
}

bool decodeSdoDownload(const CanFrame& f, SdoDownload& sdo) noexcept {
  if (f.dlc != 8 || f.extended) return false;
  const std::uint8_t cmd = f.data[0];
  // ccs = 1 (bits 5-7), expedited (bit 1) and size indicated (bit 0); n (bits 2-3) unused bytes.
  if ((cmd & 0xE3) != 0x23) return false;
  const int unused = (cmd >> 2) & 0x3;
  if (unused == 1) return false;  // 3-byte values: no such object here
  sdo.index = static_cast<std::uint16_t>(f.data[1] | (f.data[2] << 8));
  sdo.sub = f.data[3];
  sdo.value = 0;
  for (int i = 0; i < 4 - unused; ++i) sdo.value |= static_cast<std::uint32_t>(f.data[static_cast<std::size_t>(4 + i)]) << (8 * i);
  return true;
}

CanFrame makeSdoResponse(std::uint8_t nodeId, std::uint16_t index, std::uint8_t sub, bool ok,
                         std::uint32_t abortCode) noexcept {
  CanFrame f = frame(kSdoTxBase + nodeId, 8);
  f.data[0] = ok ? 0x60 : 0x80;
  f.data[1] = static_cast<std::uint8_t>(index);
  f.data[2] = static_cast<std::uint8_t>(index >> 8);
  f.data[3] = sub;
  if (!ok) {
    for (int i = 0; i < 4; ++i) f.data[static_cast<std::size_t>(4 + i)] = static_cast<std::uint8_t>(abortCode >> (8 * i));
  }
  return f;
}

int decodeSdoResponse(const CanFrame& f, std::uint16_t& index, std::uint8_t& sub) noexcept {
  if (f.dlc != 8 || f.extended || (f.data[0] != 0x60 && f.data[0] != 0x80)) return 0;
  index = static_cast<std::uint16_t>(f.data[1] | (f.data[2] << 8));
  sub = f.data[3];
  return f.data[0] == 0x60 ? 1 : -1;
}

}  // namespace isc::drivers::cia402
