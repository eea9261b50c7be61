// Writes the binary seed corpora of tests/fuzz/corpus/ (tools/run-fuzz --regen-seeds):
// valid and near-valid Virtuose and joint datagrams, CiA 402 bus programs and vision
// records, in the input layouts the harnesses document.
//   isc_fuzz_make_seeds <corpus dir>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "firmware/telemetry/telemetry_ring.hpp"
#include "drivers/common/datagram.hpp"
#include "drivers/can/cia402.hpp"
#include "drivers/joint_udp/joint_udp_wire.hpp"
#include "drivers/virtuose/virtuose_wire.hpp"
#include "drivers/vision_shm/vision_shm_record.hpp"
#include "firmware/telemetry/telemetry_ring.hpp"

namespace {
namespace fs = std::filesystem;
namespace dg = isc::drivers::datagram;
using Bytes = std::vector<std::uint8_t>;

void write(const fs::path& dir, const std::string& name, const Bytes& b) {
  fs::create_directories(dir);
  std::ofstream out(dir / name, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

Bytes frame(const dg::FrameSpec& spec, std::uint64_t seq, const Bytes& payload) {
  Bytes out(spec.datagramSize());
  dg::Header h;
  h.sequence = seq;
  h.timestampNs = 123456789u * seq;
  h.session = 0x5EED;
  dg::encodeFrame(spec, h, payload.data(), out.data());
  return out;
}

Bytes withMode(std::uint8_t mode, const Bytes& b) {
  Bytes out{mode};
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

void put64(Bytes& b, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

void virtuoseSeeds(const fs::path& dir) {
  namespace vw = isc::drivers::virtuose::wire;
  vw::StatePayload s{};
  for (int i = 0; i < 4; ++i) {
    s.position[i] = 0.01 * (i + 1);
    s.velocity[i] = -0.1 * i;
  }
  s.buttons = vw::kButtonDeadman;
  s.deviceStatus = vw::kDeviceOk;
  Bytes ps(sizeof s);
  vw::encodeState(s, ps.data());
  vw::CommandPayload c{};
  for (int i = 0; i < 4; ++i) c.force[i] = 1.5 * i;
  c.flags = vw::kFlagForcesEnabled;
  Bytes pc(sizeof c);
  vw::encodeCommand(c, pc.data());

  const Bytes state = frame(vw::kStateFrame, 1, ps);
  const Bytes command = frame(vw::kCommandFrame, 7, pc);
  write(dir, "state_valid", withMode(0, state));
  write(dir, "command_valid", withMode(0, command));
  // The coupling mode (command format 2): the set-point and the law, then one field spoiled.
  vw::CommandPayload k{};
  k.mode = vw::kModeCoupling;
  k.flags = vw::kFlagForcesEnabled;
  for (int i = 0; i < 4; ++i) {
    k.setPoint[i] = 0.01 * i;
    k.stiffness[i] = 150.0;
    k.damping[i] = 5.0;
    k.maxForce[i] = 30.0;
  }
  k.maxEnergy = 0.5;
  k.initialEnergy = 0.05;
  Bytes pk(sizeof k);
  vw::encodeCommand(k, pk.data());
  write(dir, "command_coupling_valid", withMode(0, frame(vw::kCommandFrame, 8, pk)));
  write(dir, "command_coupling_repair", withMode(3, frame(vw::kCommandFrame, 8, pk)));
  k.initialEnergy = 0.6;  // above E_max
  vw::encodeCommand(k, pk.data());
  write(dir, "command_coupling_bad_energy", withMode(3, frame(vw::kCommandFrame, 9, pk)));
  write(dir, "state_repair", withMode(2, state));
  write(dir, "command_repair", withMode(3, command));
  Bytes badCrc = state;
  badCrc.back() ^= 0x5Au;
  write(dir, "state_bad_crc", withMode(0, badCrc));
  Bytes truncated(command.begin(), command.end() - 5);
  write(dir, "command_truncated", withMode(0, truncated));
  s.buttons = 0xFFu;  // unknown button bits
  s.position[2] = std::numeric_limits<double>::quiet_NaN();
  vw::encodeState(s, ps.data());
  write(dir, "state_nan_buttons", withMode(2, frame(vw::kStateFrame, 2, ps)));
}

void jointSeeds(const fs::path& dir) {
  namespace jw = isc::drivers::joint_udp::wire;
  jw::StatePayload s{};
  for (int i = 0; i < 6; ++i) {
    s.position[i] = 0.2 * i - 0.5;
    s.velocity[i] = 0.01 * i;
    s.status[i] = static_cast<std::uint8_t>(i % 4);
  }
  Bytes ps(sizeof s);
  jw::encodeState(s, ps.data());
  jw::CommandPayload c{};
  for (int i = 0; i < 6; ++i) c.target[i] = -0.3 * i;
  c.mode = jw::kModeEnable;
  c.faultResetCount = 3;
  Bytes pc(sizeof c);
  jw::encodeCommand(c, pc.data());

  const Bytes state = frame(jw::kStateFrame, 1, ps);
  const Bytes command = frame(jw::kCommandFrame, 42, pc);
  write(dir, "state_valid", withMode(0, state));
  write(dir, "command_valid", withMode(0, command));
  write(dir, "state_repair", withMode(2, state));
  write(dir, "command_repair", withMode(3, command));
  Bytes badVersion = state;
  badVersion[4] = 2;
  write(dir, "state_bad_version", withMode(0, badVersion));
  c.mode = 9;  // unknown mode
  c.target[0] = std::numeric_limits<double>::infinity();
  jw::encodeCommand(c, pc.data());
  write(dir, "command_bad_mode", withMode(3, frame(jw::kCommandFrame, 43, pc)));
}

// Bus programs (fuzz_cia402_bus.cpp): 8 header bytes, then opcodes.
void cia402Seeds(const fs::path& dir) {
  const Bytes header{1, 2, 3, 4, 5, 6, 0, 0};
  auto tpdo = [](Bytes& b, std::uint8_t nodeIndex, std::uint16_t sw, std::int32_t pos) {
    b.insert(b.end(), {0x0A, nodeIndex, 6, static_cast<std::uint8_t>(sw), static_cast<std::uint8_t>(sw >> 8)});
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(static_cast<std::uint32_t>(pos) >> (8 * i)));
  };
  auto heartbeat = [](Bytes& b, std::uint8_t nodeIndex, std::uint8_t state) {
    b.insert(b.end(), {0x0C, nodeIndex, 1, state});
  };
  auto targets = [](Bytes& b, double q) {
    b.push_back(0x81);
    for (int j = 0; j < 6; ++j) put64(b, std::bit_cast<std::uint64_t>(q + 0.1 * j));
  };

  // Boot, heartbeats, operation enabled, a few cycles.
  Bytes up = header;
  up.push_back(0x86);  // start
  for (std::uint8_t j = 0; j < 6; ++j) heartbeat(up, j, isc::drivers::cia402::kNmtOperational);
  up.push_back(0x82);  // enable
  for (int cycle = 0; cycle < 4; ++cycle) {
    for (std::uint8_t j = 0; j < 6; ++j) tpdo(up, j, 0x0027, 1000 * j + 10 * cycle);
    up.push_back(0x80);
    targets(up, 0.01 * cycle);
    up.insert(up.end(), {0x87, 1});
  }
  write(dir, "enable_cycle", up);

  // Boot-up heartbeat (re-start), EMCY fault, fault reset, bad lengths, unknown ids.
  Bytes fault = header;
  heartbeat(fault, 0, isc::drivers::cia402::kNmtBootUp);
  heartbeat(fault, 1, isc::drivers::cia402::kNmtOperational);
  tpdo(fault, 1, 0x0008, -5);
  fault.insert(fault.end(), {0x09, 1, 8, 0x10, 0x23, 0x01, 0, 0, 0, 0, 0});  // EMCY 0x2310 from node 2
  fault.insert(fault.end(), {0x0A, 2, 5, 1, 2, 3, 4, 5});                   // TPDO with DLC 5
  fault.insert(fault.end(), {0x0C, 3, 2, 5, 0});                            // heartbeat with DLC 2
  fault.insert(fault.end(), {0x05, 0x81, 0x07, 0});                          // raw id 0x781
  fault.insert(fault.end(), {0x06, 0x81, 0x01, 0, 0, 6, 0x27, 0, 0, 0, 0, 0});  // extended
  fault.push_back(0x80);
  fault.push_back(0x85);  // fault reset
  targets(fault, 0.0);
  fault.insert(fault.end(), {0x88, 2});  // bus off
  targets(fault, std::numeric_limits<double>::quiet_NaN());
  fault.push_back(0x80);
  write(dir, "fault_reset", fault);

  // Link timeout: operational, then silence for > heartbeat timeout.
  Bytes timeout = header;
  for (std::uint8_t j = 0; j < 6; ++j) heartbeat(timeout, j, isc::drivers::cia402::kNmtOperational);
  for (std::uint8_t j = 0; j < 6; ++j) tpdo(timeout, j, 0x0040, 0);
  timeout.push_back(0x80);
  timeout.insert(timeout.end(), {0x87, 200, 0x80, 0x84, 0x83});
  targets(timeout, 1e300);
  write(dir, "timeout", timeout);

  // Scaling and direction variants, duplicate node ids (rejected).
  Bytes scaled{10, 20, 30, 40, 50, 127, 5, 0xAA};
  heartbeat(scaled, 5, isc::drivers::cia402::kNmtOperational);
  tpdo(scaled, 5, 0x0027, 0x7FFFFFFF);
  tpdo(scaled, 5, 0x0027, static_cast<std::int32_t>(0x80000000u));
  scaled.push_back(0x80);
  write(dir, "scaling", scaled);
  write(dir, "duplicate_ids", Bytes{1, 1, 3, 4, 5, 6, 0, 0, 0x80});
}

void visionSeeds(const fs::path& dir) {
  namespace vs = isc::drivers::vision_shm;
  vs::Values v{};
  v.cTo.p = {0.1, -0.2, 0.6};
  v.cTo.q = {1.0, 0.0, 0.0, 0.0};
  v.cTg.p = {0.0, 0.05, 0.4};
  v.cTg.q = {std::sqrt(0.5), 0.0, std::sqrt(0.5), 0.0};
  v.captureTime = 12.345;
  v.sequence = 17;
  v.cToQuality = 0;
  v.cTgQuality = 1;
  vs::Words w{};
  vs::pack(v, w);
  auto record = [&](std::uint8_t mode, std::uint64_t header, std::uint64_t seqlock, const vs::Words& words) {
    Bytes b{mode};
    put64(b, header);
    put64(b, seqlock);
    for (const std::uint64_t x : words) put64(b, x);
    return b;
  };
  write(dir, "valid", record(0, vs::kHeaderWord, 34, w));
  write(dir, "valid_repair", record(1, vs::kHeaderWord, 2, w));
  write(dir, "busy", record(0x30, vs::kHeaderWord, 35, w));
  write(dir, "bad_header", record(0, vs::kHeaderWord ^ 1u, 0, w));
  vs::Words bad = w;
  bad[vs::kCtoQ] = std::bit_cast<std::uint64_t>(2.0);  // not a unit quaternion
  write(dir, "not_unit", record(1, vs::kHeaderWord, 4, bad));
  bad = w;
  bad[vs::kQuality] = 0x0303;
  write(dir, "bad_quality", record(1, vs::kHeaderWord, 4, bad));
  bad = w;
  bad[vs::kCaptureTime] = std::bit_cast<std::uint64_t>(std::numeric_limits<double>::infinity());
  write(dir, "non_finite", record(3, vs::kHeaderWord, 4, bad));
}

/// The reader harness takes a mode byte and then whole records, one per latest() call:
/// a valid sample, the same again, a newer one, a torn one.
void visionReaderSeeds(const fs::path& dir) {
  namespace vs = isc::drivers::vision_shm;
  auto words = [](std::uint64_t sequence, double z) {
    vs::Values v{};
    v.cTo.p = {0.1, -0.2, z};
    v.cTg.p = {0.0, 0.05, 0.4};
    v.captureTime = 1.0 + static_cast<double>(sequence);
    v.sequence = sequence;
    v.cToQuality = v.cTgQuality = 0;
    vs::Words w{};
    vs::pack(v, w);
    return w;
  };
  auto state = [](Bytes& b, std::uint64_t seqlock, const vs::Words& w) {
    put64(b, vs::kHeaderWord);
    put64(b, seqlock);
    for (const std::uint64_t x : w) put64(b, x);
  };
  Bytes b{0};
  state(b, 2, words(1, 0.6));
  state(b, 2, words(1, 0.6));
  state(b, 4, words(2, 0.61));
  state(b, 5, words(3, 0.62));  // odd: a write in progress
  write(dir, "sequence", b);
  Bytes restart{1};
  state(restart, 2, words(9, 0.6));
  state(restart, 4, words(1, 0.6));  // a new writer session
  write(dir, "restart", restart);
}

/// A stream of datagram records [flags][dt][length][bytes] for the link harness.
void linkSeeds(const fs::path& dir) {
  auto record = [](Bytes& b, std::uint8_t flags, std::uint16_t dtUs, const Bytes& bytes) {
    b.push_back(flags);
    b.push_back(static_cast<std::uint8_t>(dtUs));
    b.push_back(static_cast<std::uint8_t>(dtUs >> 8));
    b.push_back(static_cast<std::uint8_t>(bytes.size()));
    b.push_back(static_cast<std::uint8_t>(bytes.size() >> 8));
    b.insert(b.end(), bytes.begin(), bytes.end());
  };
  auto repairBytes = [](std::uint64_t sequence, std::uint32_t session) {
    Bytes b(88, 0);
    b[64] = 1;  // deadman button in the payload's buttons word
    for (int i = 0; i < 8; ++i) b[72 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(sequence >> (8 * i));
    for (int i = 0; i < 4; ++i) b[80 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(session >> (8 * i));
    return b;
  };
  Bytes normal;
  for (std::uint64_t seq = 1; seq <= 5; ++seq) record(normal, 3 | 4, 1000, repairBytes(seq, 1));
  record(normal, 3 | 4, 1000, repairBytes(3, 1));                     // stale
  record(normal, 3 | 4, 1000, repairBytes(~std::uint64_t{0}, 1));     // forged, far ahead
  record(normal, 2 | 4, 1000, repairBytes(6, 1));                     // from another address
  record(normal, 3, 1000, repairBytes(1, 0xBEEF));                    // another session, link alive
  record(normal, 3, 60000, repairBytes(2, 0xBEEF));                   // after a silence: resync
  write(dir, "sessions", normal);
}

/// Rings as isc-record finds them: a written one, an empty one.
void telemetrySeeds(const fs::path& dir) {
  constexpr std::uint32_t kCapacity = 4;
  const std::size_t bytes = isc::telemetryRingBytes(kCapacity);
  std::vector<unsigned char> ring(bytes);
  isc::TelemetryWriter writer(ring.data(), kCapacity);
  for (std::uint64_t i = 0; i < 6; ++i) {
    isc::TelemetryRecord r;
    r.tick = i;
    r.t = 0.001 * static_cast<double>(i);
    writer.push(r);
  }
  // The harness's segment size is byte0 * sizeof(slot) / 4 + byte1: pick the pair that gives `bytes`.
  std::size_t d0 = 0;
  while (d0 < 255 && bytes - (d0 + 1) * sizeof(isc::TelemetrySlot) / 4 <= bytes &&
         (d0 + 1) * sizeof(isc::TelemetrySlot) / 4 <= bytes)
    ++d0;
  const std::size_t d1 = bytes - d0 * sizeof(isc::TelemetrySlot) / 4;
  if (d1 > 255) std::fprintf(stderr, "make_seeds: the telemetry seed's size does not fit the harness's encoding\n");
  Bytes b{static_cast<std::uint8_t>(d0), static_cast<std::uint8_t>(d1)};
  b.insert(b.end(), ring.begin(), ring.end());
  for (std::uint64_t written : {6ull, 7ull, 3ull, 100ull}) put64(b, written);
  write(dir, "written", b);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <corpus dir>\n", argv[0]);
    return 2;
  }
  const fs::path root(argv[1]);
  virtuoseSeeds(root / "virtuose_datagram");
  jointSeeds(root / "joint_udp_datagram");
  cia402Seeds(root / "cia402_bus");
  visionSeeds(root / "vision_shm_record");
  visionReaderSeeds(root / "vision_shm_reader");
  linkSeeds(root / "datagram_link");
  telemetrySeeds(root / "telemetry_reader");
  return 0;
}
