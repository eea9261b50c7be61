#include "drivers/joint_udp/joint_udp_wire.hpp"

#include <cmath>

#include "drivers/common/little_endian.hpp"

namespace isc::drivers::joint_udp::wire {

void encodeState(const StatePayload& s, std::uint8_t* out) noexcept {
  le::Writer w(out);
  for (int i = 0; i < 6; ++i) w.f64(s.position[i]);
  for (int i = 0; i < 6; ++i) w.f64(s.velocity[i]);
  for (int i = 0; i < 6; ++i) w.u8(s.status[i]);
  w.zeros(2);
}

bool decodeState(const std::uint8_t* in, StatePayload& s) noexcept {
  le::Reader r(in);
  bool ok = true;
  for (int i = 0; i < 6; ++i) ok = std::isfinite(s.position[i] = r.f64()) && ok;
  for (int i = 0; i < 6; ++i) ok = std::isfinite(s.velocity[i] = r.f64()) && ok;
  for (int i = 0; i < 6; ++i) ok = ((s.status[i] = r.u8()) <= kQuickStop) && ok;
  s.reserved[0] = r.u8();
  s.reserved[1] = r.u8();
  return ok;
}

void encodeCommand(const CommandPayload& c, std::uint8_t* out) noexcept {
  le::Writer w(out);
  for (int i = 0; i < 6; ++i) w.f64(c.target[i]);
  w.u8(c.mode);
  w.u8(c.faultResetCount);
  w.zeros(6);
}

bool decodeCommand(const std::uint8_t* in, CommandPayload& c) noexcept {
  le::Reader r(in);
  bool ok = true;
  for (int i = 0; i < 6; ++i) ok = std::isfinite(c.target[i] = r.f64()) && ok;
  c.mode = r.u8();
  c.faultResetCount = r.u8();
  for (int i = 0; i < 6; ++i) c.reserved[i] = r.u8();
  return ok && c.mode <= kModeQuickStop;
}

}  // namespace isc::drivers::joint_udp::wire
