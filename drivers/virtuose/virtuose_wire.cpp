#include "drivers/virtuose/virtuose_wire.hpp"

#include <cmath>

#include "drivers/common/little_endian.hpp"

namespace isc::drivers::virtuose::wire {

void encodeState(const StatePayload& s, std::uint8_t* out) noexcept {
  le::Writer w(out);
  for (int i = 0; i < 4; ++i) w.f64(s.position[i]);
  for (int i = 0; i < 4; ++i) w.f64(s.velocity[i]);
  w.u32(s.buttons);
  w.u8(s.deviceStatus);
  w.zeros(3);
}

bool decodeState(const std::uint8_t* in, StatePayload& s) noexcept {
  le::Reader r(in);
  bool finite = true;
  for (int i = 0; i < 4; ++i) {
    s.position[i] = r.f64();
    finite = finite && std::isfinite(s.position[i]);
  }
  for (int i = 0; i < 4; ++i) {
    s.velocity[i] = r.f64();
    finite = finite && std::isfinite(s.velocity[i]);
  }
  s.buttons = r.u32();
  s.deviceStatus = r.u8();
  for (int i = 0; i < 3; ++i) s.reserved[i] = r.u8();
  return finite && (s.buttons & ~kKnownButtons) == 0 && s.deviceStatus <= kDeviceFault;
}

void encodeCommand(const CommandPayload& c, std::uint8_t* out) noexcept {
  le::Writer w(out);
  for (int i = 0; i < 4; ++i) w.f64(c.force[i]);
  w.u32(c.flags);
  w.u32(0);
}

bool decodeCommand(const std::uint8_t* in, CommandPayload& c) noexcept {
  le::Reader r(in);
  bool finite = true;
  for (int i = 0; i < 4; ++i) {
    c.force[i] = r.f64();
    finite = finite && std::isfinite(c.force[i]);
  }
  c.flags = r.u32();
  c.reserved = r.u32();
  return finite && (c.flags & ~kFlagForcesEnabled) == 0;
}

}  // namespace isc::drivers::virtuose::wire
