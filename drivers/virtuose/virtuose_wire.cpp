#include "drivers/virtuose/virtuose_wire.hpp"

#include <cmath>

#include "drivers/common/little_endian.hpp"

namespace isc::drivers::virtuose::wire {
namespace {

// Packed members cannot bind to references: the four-value fields go by member pointer.
using Field = double (CommandPayload::*)[4];

bool allFinite(const CommandPayload& c, Field f) noexcept {
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite((c.*f)[i])) return false;
  }
  return true;
}

bool allWithin(const CommandPayload& c, Field f, double lo, double hi) noexcept {
  for (int i = 0; i < 4; ++i) {
    const double x = (c.*f)[i];
    if (!(x >= lo && x <= hi)) return false;  // NaN fails too
  }
  return true;
}

bool allZero(const CommandPayload& c, Field f) noexcept {
  for (int i = 0; i < 4; ++i) {
    if ((c.*f)[i] != 0.0) return false;
  }
  return true;
}

void put(le::Writer& w, const CommandPayload& c, Field f) noexcept {
  for (int i = 0; i < 4; ++i) w.f64((c.*f)[i]);
}

void get(le::Reader& r, CommandPayload& c, Field f) noexcept {
  for (int i = 0; i < 4; ++i) (c.*f)[i] = r.f64();
}

}  // namespace

const char* toString(CommandReject r) noexcept {
  switch (r) {
    case CommandReject::kNone: return "none";
    case CommandReject::kNonFiniteForce: return "non_finite_force";
    case CommandReject::kUnknownFlags: return "unknown_flags";
    case CommandReject::kUnknownMode: return "unknown_mode";
    case CommandReject::kReservedNotZero: return "reserved_not_zero";
    case CommandReject::kCouplingFieldsInForceMode: return "coupling_fields_in_force_mode";
    case CommandReject::kSetPoint: return "set_point";
    case CommandReject::kStiffness: return "stiffness";
    case CommandReject::kDamping: return "damping";
    case CommandReject::kMaxForce: return "max_force";
    case CommandReject::kMaxEnergy: return "max_energy";
    case CommandReject::kInitialEnergy: return "initial_energy";
    case CommandReject::kCount: break;
  }
  return "unknown";
}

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
  put(w, c, &CommandPayload::force);
  w.u32(c.flags);
  w.u8(c.mode);
  for (int i = 0; i < 3; ++i) w.u8(c.reserved[i]);  // as given (0 from any value-built payload): the receiver checks
  put(w, c, &CommandPayload::setPoint);
  put(w, c, &CommandPayload::stiffness);
  put(w, c, &CommandPayload::damping);
  put(w, c, &CommandPayload::maxForce);
  w.f64(c.maxEnergy);
  w.f64(c.initialEnergy);
}

CommandReject checkCommand(const CommandPayload& c) noexcept {
  if (!allFinite(c, &CommandPayload::force)) return CommandReject::kNonFiniteForce;
  if ((c.flags & ~kFlagForcesEnabled) != 0) return CommandReject::kUnknownFlags;
  if (c.mode != kModeForce && c.mode != kModeCoupling) return CommandReject::kUnknownMode;
  if (c.reserved[0] != 0 || c.reserved[1] != 0 || c.reserved[2] != 0) return CommandReject::kReservedNotZero;
  if (c.mode == kModeForce) {
    // A force-mode sender that fills the coupling's fields is not speaking this format.
    const bool zero = allZero(c, &CommandPayload::setPoint) && allZero(c, &CommandPayload::stiffness) && allZero(c, &CommandPayload::damping) && allZero(c, &CommandPayload::maxForce) &&
                      c.maxEnergy == 0.0 && c.initialEnergy == 0.0;
    return zero ? CommandReject::kNone : CommandReject::kCouplingFieldsInForceMode;
  }
  if (!allWithin(c, &CommandPayload::setPoint, -kMaxSetPoint, kMaxSetPoint)) return CommandReject::kSetPoint;
  if (!allWithin(c, &CommandPayload::stiffness, kMinStiffness, kMaxStiffness)) return CommandReject::kStiffness;
  if (!allWithin(c, &CommandPayload::damping, kMinDamping, kMaxDamping)) return CommandReject::kDamping;
  if (!allWithin(c, &CommandPayload::maxForce, kMinMaxForce, kMaxMaxForce)) return CommandReject::kMaxForce;
  if (!(c.maxEnergy >= 0.0 && c.maxEnergy <= kMaxMaxEnergy)) return CommandReject::kMaxEnergy;
  if (!(c.initialEnergy >= 0.0 && c.initialEnergy <= c.maxEnergy)) return CommandReject::kInitialEnergy;
  return CommandReject::kNone;
}

bool decodeCommand(const std::uint8_t* in, CommandPayload& c) noexcept {
  le::Reader r(in);
  get(r, c, &CommandPayload::force);
  c.flags = r.u32();
  c.mode = r.u8();
  for (int i = 0; i < 3; ++i) c.reserved[i] = r.u8();
  get(r, c, &CommandPayload::setPoint);
  get(r, c, &CommandPayload::stiffness);
  get(r, c, &CommandPayload::damping);
  get(r, c, &CommandPayload::maxForce);
  c.maxEnergy = r.f64();
  c.initialEnergy = r.f64();
  return checkCommand(c) == CommandReject::kNone;
}

std::uint8_t classifyCommand(const std::uint8_t* in) noexcept {
  CommandPayload c{};
  decodeCommand(in, c);
  return static_cast<std::uint8_t>(checkCommand(c));
}

}  // namespace isc::drivers::virtuose::wire
