#include "firmware/config/system_config.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "control/costs/collision_cost.hpp"
#include "firmware/controller/shared_controller.hpp"

namespace isc {
namespace {

std::string shippedSim() {
  std::ifstream in(std::string(ISC_SOURCE_DIR) + "/config/sim.toml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SystemConfig, TheEmbeddedDefaultLoadsAndBuildsAController) {
  const SystemConfig c = defaultSystemConfig();
  EXPECT_EQ(c.hal, "sim");
  EXPECT_EQ(c.controller.trajectory.controlPointCount, 10);
  EXPECT_EQ(c.controller.scene.shape_count, 6);
  EXPECT_EQ(CollisionCost(c.controller.scene, c.controller.costs.collision).pairCount(), 12);
  EXPECT_EQ(c.controller.corrector.samplesPerTick, 8);
  EXPECT_NO_THROW(SharedController{c.controller});
}

TEST(SystemConfig, PspmRunsOnTheHapticCouplingsSpringDamperAndTheTick) {
  // GIVEN a file whose [haptics] spring, damper and period_s are not the defaults PSPM's
  // parameters once had of their own
  std::string text = shippedSim();
  const auto edit = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  edit("period_s = 0.001", "period_s = 0.0005");
  edit("damping = [5.0, 5.0, 5.0, 0.05]", "damping = [7.0, 6.0, 5.5, 0.07]");
  edit("stiffness = [150.0, 150.0, 150.0, 1.5]", "stiffness = [310.0, 220.0, 130.0, 2.5]");
  // WHEN the controller is built from it
  const SystemConfig c = parseSystemConfig(text, "edited.toml", ".");
  const SharedController controller(c.controller);
  // THEN its PSPM has no K_M, B_M, T of its own to disagree with: they are the coupling's and the tick
  EXPECT_EQ(controller.pspm().stiffness(), (MasterVector() << 310.0, 220.0, 130.0, 2.5).finished());
  EXPECT_EQ(controller.pspm().damping(), (MasterVector() << 7.0, 6.0, 5.5, 0.07).finished());
  EXPECT_EQ(controller.pspm().period(), 0.0005);
  // and [pspm] declares no key that could say otherwise
  for (const char* key : {"stiffness", "damping", "period_s"}) {
    std::string withKey = text;
    withKey.replace(withKey.find("[pspm]"), 6, std::string("[pspm]\n") + key + " = 1.0");
    EXPECT_THROW(parseSystemConfig(withKey, "edited.toml", "."), ConfigError) << key;
  }
}

TEST(SystemConfig, TheShippedFileIsTheEmbeddedDefault) {
  const SystemConfig file = loadSystemConfig(std::string(ISC_SOURCE_DIR) + "/config/sim.toml");
  const SystemConfig embedded = defaultSystemConfig();
  EXPECT_EQ(file.controller.trajectory.approachDistance, embedded.controller.trajectory.approachDistance);
  EXPECT_EQ(file.sim.baseToObject.p, embedded.sim.baseToObject.p);
}

struct Edit {
  const char* name;
  std::string from;  // replaced in config/sim.toml
  std::string to;
  const char* key;   // the key the error must name
};

void PrintTo(const Edit& e, std::ostream* os) { *os << e.name; }

class SystemConfigRejects : public ::testing::TestWithParam<Edit> {};

TEST_P(SystemConfigRejects, NamingTheKeyAndTheFile) {
  const Edit& e = GetParam();
  std::string text = shippedSim();
  const auto at = text.find(e.from);
  ASSERT_NE(at, std::string::npos) << e.from;
  text.replace(at, e.from.size(), e.to);
  try {
    parseSystemConfig(text, "cell.toml", ".");
    FAIL() << "accepted: " << e.name;
  } catch (const ConfigError& err) {
    EXPECT_EQ(err.file(), "cell.toml");
    EXPECT_EQ(err.key(), e.key) << err.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    BadFiles, SystemConfigRejects,
    ::testing::Values(
        Edit{"unknown top-level key", "period_s = 0.001", "period_s = 0.001\nfrequency = 1000", "frequency"},
        Edit{"unknown hal", "\nhal = \"sim\"", "\nhal = \"simulated\"", "hal"},
        Edit{"period out of range", "period_s = 0.001", "period_s = 0.5", "period_s"},
        Edit{"wrong type", "priority = 80", "priority = \"high\"", "realtime.priority"},
        Edit{"unknown key in a table", "gain_per_s = 1.0", "gain_per_s = 1.0\ngian = 2", "camera_servo.gian"},
        Edit{"too many control points", "control_points = 10", "control_points = 17", "trajectory.control_points"},
        Edit{"non-unit approach axis", "approach_axis = [0.0, 0.0, 1.0]", "approach_axis = [0.0, 0.0, 0.5]",
             "trajectory.approach_axis"},
        Edit{"short joint array", "max_joint_velocity_rad_s = [1.0, 1.0, 1.0, 1.5, 1.5, 1.5]",
             "max_joint_velocity_rad_s = [1.0, 1.0]", "gripper_arm.max_joint_velocity_rad_s"},
        Edit{"samples per tick above samples", "samples_per_tick = 8 ", "samples_per_tick = 65",
             "corrector.samples_per_tick"},
        Edit{"bad singularity form", "form = \"barrier\"", "form = \"inverse\"", "costs.singularity.form"},
        Edit{"bad shape kind", "kind = \"box\"", "kind = \"cone\"", "costs.collision.shape[0].kind"},
        Edit{"world-writable telemetry", "shm_mode = 0o640", "shm_mode = 0o666", "telemetry.shm_mode"},
        Edit{"freeze after stop", "vision_freeze_ms = 100", "vision_freeze_ms = 600", "safety.vision_freeze_ms"},
        Edit{"missing robot file", "robot = \"embedded\"                         #", "robot = \"nowhere.toml\" #",
             "gripper_arm.robot"},
        Edit{"negative damping", "damping = [5.0, 5.0, 5.0, 0.05]", "damping = [-5.0, 5.0, 5.0, 0.05]",
             "haptics.damping[0]"}));

/// GIVEN a path that is not a regular file of settings WHEN it is loaded as the system
/// config THEN a ConfigError names the path and says what it is: an empty /etc/isc/cell.toml
/// or a directory must never quietly run the code defaults (hal = "sim").
TEST(ConfigFile, OnlyARegularFileWithSettingsIsAConfig) {
  char dirTemplate[] = "/tmp/isc-config-test-XXXXXX";
  ASSERT_NE(mkdtemp(dirTemplate), nullptr);
  const std::string dir = dirTemplate;
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const struct {
    std::string path;
    const char* says;
  } cases[] = {
      {dir, "is a directory"},
      {"/dev/zero", "is a device"},
      {"/dev/null", "is a device"},
      {fifo, "is a pipe"},
      {write("empty.toml", ""), "is empty"},
      {write("comments.toml", "# only a comment\n\n   # and another\n"), "is empty"},
      {write("huge.toml", "# " + std::string(kMaxConfigBytes, 'x') + "\n"), "larger than any configuration"},
      {dir + "/absent.toml", "cannot open the file"},
  };
  for (const auto& c : cases) {
    try {
      loadSystemConfig(c.path);
      ADD_FAILURE() << "accepted " << c.path;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), c.path);
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
    }
  }
  // One setting is enough to be a config (the rest are the documented defaults).
  EXPECT_EQ(loadSystemConfig(write("one.toml", "# a comment\nperiod_s = 0.002\n")).controller.period, 0.002);
  for (const char* f : {"empty.toml", "comments.toml", "huge.toml", "one.toml", "fifo"}) std::remove((dir + "/" + f).c_str());
  rmdir(dir.c_str());
}

/// A complete cell config: config/sim.toml with hal = "hardware" and every device table.
std::string cellConfig() {
  std::string text = shippedSim();
  text.replace(text.find("\nhal = \"sim\""), 12, "\nhal = \"hardware\"");
  // The coupling in the firmware, with its short round-trip bound (docs/haptics.md): the mode a
  // cell whose gateway speaks only the force mode keeps.
  text.replace(text.find("coupling = \"device\""), 19, "coupling = \"firmware\"");
  const std::string roundTrip = "max_haptic_round_trip_ms = 250";
  text.replace(text.find(roundTrip), roundTrip.size(), "max_haptic_round_trip_ms = 20");
  text += R"(
[hardware.haptic]
backend = "udp"
local_address = "127.0.0.1"
local_port = 5000
peer_address = "127.0.0.1"
peer_port = 5001
link_timeout_ms = 50.0
auth_key_file = ""
max_force_n = 30.0
max_torque_nm = 3.0

[hardware.gripper_arm]
transport = "can"
interface = "can0"
node_ids = [1, 2, 3, 4, 5, 6]
counts_per_rad = [1e5, 1e5, 1e5, 1e5, 1e5, 1e5]
offset_counts = [0, 0, 0, 0, 0, 0]
directions = [1, 1, 1, 1, 1, 1]
heartbeat_timeout_ms = 50.0
consumer_heartbeat_ms = 0.0
host_heartbeat_ms = 10.0
host_node_id = 127
candump_file = ""
candump_buffer_mib = 64
[hardware.gripper_arm.can]
transport = "socketcan"

[hardware.camera_arm]
transport = "udp"
[hardware.camera_arm.udp]
local_address = "127.0.0.1"
local_port = 6000
peer_address = "127.0.0.1"
peer_port = 6001
link_timeout_ms = 50.0
auth_key_file = ""

[hardware.vision]
shm_name = "/isc_vision"
max_attempts = 16
writer_user = "isc-vision"
writer_group = "isc"
)";
  return text;
}

/// Removes the line that starts with `key =` inside table `[table]` (the first such table).
std::string without(std::string text, const std::string& table, const std::string& key) {
  std::size_t at = text.find("[" + table + "]");
  at = text.find("\n" + key + " ", at);
  if (at == std::string::npos) return text;
  const std::size_t end = text.find('\n', at + 1);
  text.erase(at, end - at);
  return text;
}

TEST(CellConfig, ACompleteCellConfigLoads) {
  const SystemConfig c = parseSystemConfig(cellConfig(), "cell.toml", ".");
  EXPECT_EQ(c.hal, "hardware");
  EXPECT_EQ(c.hardware.visionWriterUser, "isc-vision");
  EXPECT_EQ(c.hardware.haptic.localAddress, "127.0.0.1");
}

/// GIVEN the cell WHEN the coupling is asked in the firmware with a round trip beyond 20 ms THEN
/// the error names the key (docs/haptics.md); at the device (every device end renders it) the
/// cell loads with the simulated configs' 250 ms; in simulation both load.
TEST(CellConfig, ALongRoundTripIsRefusedOnTheCellOnlyWithTheCouplingInTheFirmware) {
  auto errorOf = [](const std::string& text) {
    try {
      (void)parseSystemConfig(text, "cell.toml", ".");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string device = cellConfig();
  device.replace(device.find("coupling = \"firmware\""), 21, "coupling = \"device\"");
  device.replace(device.find("max_haptic_round_trip_ms = 20"), 29, "max_haptic_round_trip_ms = 250");
  EXPECT_EQ(errorOf(device), "");
  EXPECT_TRUE(parseSystemConfig(device, "cell.toml", ".").controller.couplingAtDevice);
  std::string longTrip = cellConfig();
  longTrip.replace(longTrip.find("max_haptic_round_trip_ms = 20"), 29, "max_haptic_round_trip_ms = 21");
  EXPECT_NE(errorOf(longTrip).find("safety.max_haptic_round_trip_ms"), std::string::npos) << errorOf(longTrip);
  std::string bogus = shippedSim();
  bogus.replace(bogus.find("coupling = \"device\""), 19, "coupling = \"bench\"");
  EXPECT_NE(errorOf(bogus).find("haptics.coupling"), std::string::npos) << errorOf(bogus);
  const SystemConfig sim = parseSystemConfig(shippedSim(), "sim.toml", ".");
  EXPECT_TRUE(sim.controller.couplingAtDevice);
  EXPECT_DOUBLE_EQ(sim.safety.maxHapticRoundTrip, 0.25);
  EXPECT_FALSE(parseSystemConfig(cellConfig(), "cell.toml", ".").controller.couplingAtDevice);
}

/// GIVEN hal = "hardware" WHEN any key of [safety], [realtime] or [hardware] is left out THEN
/// the error names it: on the cell nothing safety-related comes from a code default.
TEST(CellConfig, EveryKeyOfSafetyRealtimeAndHardwareMustBeWritten) {
  const struct {
    const char* table;
    const char* key;
  } keys[] = {{"safety", "vision_freeze_ms"},       {"safety", "vision_stop_ms"},
              {"safety", "vision_max_future_ms"},   {"safety", "vision_max_age_ms"},
              {"safety", "deadline_miss_limit"},    {"safety", "stall_limit_ms"},
              {"safety", "following_error_rad"},    {"safety", "joint_limit_tolerance_rad"},
              {"safety", "haptic_loss_stop_ms"},    {"safety", "max_haptic_round_trip_ms"},
              {"safety", "max_drive_round_trip_ms"}, {"safety", "write_failure_limit"},
              {"safety", "quick_stop_timeout_ms"},
              {"safety", "disable_timeout_ms"},     {"realtime", "enabled"},
              {"realtime", "priority"},             {"realtime", "cpu"},
              {"realtime", "require_preempt_rt"},   {"hardware.haptic", "local_address"},
              {"hardware.haptic", "link_timeout_ms"}, {"hardware.haptic", "auth_key_file"},
              {"hardware.gripper_arm", "offset_counts"}, {"hardware.vision", "writer_user"}};
  for (const auto& k : keys) {
    try {
      parseSystemConfig(without(cellConfig(), k.table, k.key), "cell.toml", ".");
      ADD_FAILURE() << "accepted a cell config without " << k.table << "." << k.key;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), std::string(k.table) + "." + k.key) << e.what();
      EXPECT_NE(std::string(e.what()).find("no default"), std::string::npos) << e.what();
    }
  }
}

TEST(CellConfig, ARemovedSafetyTableIsNamed) {
  for (const char* table : {"safety", "realtime"}) {
    std::string text = cellConfig();
    const std::size_t at = text.find(std::string("[") + table + "]");
    text.replace(at, std::string(table).size() + 2, std::string("[") + table + "_removed]");
    try {
      parseSystemConfig(text, "cell.toml", ".");
      ADD_FAILURE() << "accepted a cell config without [" << table << "]";
    } catch (const ConfigError& e) {
      // The renamed table is reported as unknown or the missing one as missing: both name it.
      EXPECT_NE(std::string(e.what()).find(table), std::string::npos) << e.what();
    }
  }
  std::string text = cellConfig();
  const std::size_t at = text.find("[safety]");
  const std::size_t end = text.find("\n[", at + 1);
  text.erase(at, end - at);
  try {
    parseSystemConfig(text, "cell.toml", ".");
    ADD_FAILURE() << "accepted a cell config without [safety]";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "safety") << e.what();
    EXPECT_NE(std::string(e.what()).find("missing table"), std::string::npos) << e.what();
  }
}

/// GIVEN a cell's file (with [hardware] tables) that lost its hal line THEN it is an error
/// naming hal, not the simulator run quietly from the code default (hal = "sim") with exit 0.
/// A file without [hardware] and without hal is still the simulated cell.
TEST(CellConfig, HardwareTablesWithoutAHalLineAreAnErrorNamingHal) {
  std::string text = cellConfig();
  const std::size_t at = text.find("\nhal = \"hardware\"");
  ASSERT_NE(at, std::string::npos);
  text.erase(at, text.find('\n', at + 1) - at);
  ASSERT_EQ(text.find("\nhal ="), std::string::npos);
  try {
    parseSystemConfig(text, "cell.toml", ".");
    ADD_FAILURE() << "accepted [hardware] tables without a hal line";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "hal") << e.what();
    EXPECT_NE(std::string(e.what()).find("[hardware]"), std::string::npos) << e.what();
  }
  std::string sim = shippedSim();
  const std::size_t line = sim.find("\nhal = \"sim\"");
  ASSERT_NE(line, std::string::npos);
  sim.erase(line, sim.find('\n', line + 1) - line);
  EXPECT_EQ(parseSystemConfig(sim, "sim.toml", ".").hal, "sim");
}

/// GIVEN a misspelt key where a required one is expected THEN the error names the key that
/// is in the file (and suggests the right one), not the one that is missing.
TEST(CellConfig, AMisspeltKeyIsNamedRatherThanTheMissingOne) {
  std::string text = cellConfig();
  text.replace(text.find("peer_address"), 12, "peer_adress");
  try {
    parseSystemConfig(text, "cell.toml", ".");
    FAIL() << "accepted a misspelt peer_address";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "hardware.haptic.peer_adress") << e.what();
    EXPECT_NE(std::string(e.what()).find("did you mean 'peer_address'"), std::string::npos) << e.what();
  }
}

/// The CAN frames of a CiA 402 arm travel over SocketCAN or, to a gateway, as cannelloni's
/// UDP datagrams: chosen per arm, the gateway's endpoint written out.
TEST(CellConfig, TheCanTransportIsChosenPerArm) {
  std::string text = cellConfig();
  const std::string socketcan = "[hardware.gripper_arm.can]\ntransport = \"socketcan\"\n";
  const std::size_t at = text.find(socketcan);
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(parseSystemConfig(text, "cell.toml", ".").hardware.gripperArm.canTransport, "socketcan");
  text.replace(at, socketcan.size(),
               "[hardware.gripper_arm.can]\ntransport = \"udp\"\nlocal_address = \"127.0.0.1\"\nlocal_port = 20001\n"
               "peer_address = \"127.0.0.1\"\npeer_port = 20000\nresync_ms = 50.0\n");
  const SystemConfig c = parseSystemConfig(text, "cell.toml", ".");
  EXPECT_EQ(c.hardware.gripperArm.canTransport, "udp");
  EXPECT_EQ(c.hardware.gripperArm.canUdp.localPort, 20001);
  EXPECT_EQ(c.hardware.gripperArm.canUdp.peerPort, 20000);
  EXPECT_DOUBLE_EQ(c.hardware.gripperArm.canUdp.linkTimeout, 0.05);
  // The gateway's endpoint is required on the cell; an unknown transport is named.
  try {
    parseSystemConfig(without(text, "hardware.gripper_arm.can", "peer_port"), "cell.toml", ".");
    ADD_FAILURE() << "accepted CAN over UDP without a peer port";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "hardware.gripper_arm.can.peer_port") << e.what();
  }
  std::string vcan = cellConfig();
  vcan.replace(vcan.find(socketcan), socketcan.size(), "[hardware.gripper_arm.can]\ntransport = \"vcan\"\n");
  try {
    parseSystemConfig(vcan, "cell.toml", ".");
    ADD_FAILURE() << "accepted transport = vcan";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "hardware.gripper_arm.can.transport") << e.what();
  }
}

/// GIVEN a build without Haption's VirtuoseAPI WHEN the config asks for it THEN the error
/// names [hardware.haptic] backend (and says how to build it), before any device is opened.
TEST(CellConfig, AnUnbuiltHapticBackendIsAnErrorNamingTheKey) {
  std::string text = cellConfig();
  text.replace(text.find("backend = \"udp\""), 15, "backend = \"virtuose_api\"\napi_address = \"127.0.0.1#5000\"");
#ifdef ISC_HAVE_VIRTUOSE_API
  EXPECT_EQ(parseSystemConfig(text, "cell.toml", ".").hardware.hapticBackend, "virtuose_api");
#else
  try {
    parseSystemConfig(text, "cell.toml", ".");
    FAIL() << "accepted an unbuilt haptic backend";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "hardware.haptic.backend") << e.what();
    EXPECT_NE(std::string(e.what()).find("ISC_WITH_VIRTUOSE_API"), std::string::npos) << e.what();
  }
#endif
}

/// The bench's and integrator's template (config/bench/cell.toml) loads as it ships.
TEST(CellConfig, TheShippedBenchCellConfigLoads) {
  const SystemConfig c = loadSystemConfig(std::string(ISC_SOURCE_DIR) + "/config/bench/cell.toml");
  EXPECT_EQ(c.hal, "hardware");
  EXPECT_EQ(c.hardware.hapticBackend, "udp");
  EXPECT_EQ(c.hardware.gripperArm.transport, "can");
  EXPECT_EQ(c.hardware.gripperArm.canTransport, "udp");
  EXPECT_EQ(c.hardware.cameraArm.transport, "udp");
  EXPECT_DOUBLE_EQ(c.safety.stallLimit, 0.005);
  for (const std::string& a : {c.hardware.haptic.peerAddress, c.hardware.gripperArm.canUdp.peerAddress,
                               c.hardware.cameraArm.udp.peerAddress}) {
    EXPECT_EQ(a.rfind("127.", 0), 0u) << a;
  }
}

TEST(CellConfig, TheSimulatorStillHasItsDefaults) {
  const SystemConfig c = parseSystemConfig(without(shippedSim(), "safety", "stall_limit_ms"), "sim.toml", ".");
  EXPECT_EQ(c.safety.stallLimit, SafetyParameters{}.stallLimit);
}

}  // namespace
}  // namespace isc
