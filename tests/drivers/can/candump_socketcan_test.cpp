// The candump recorder and the SocketCAN transport's start-up error.
#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "drivers/can/candump_recorder.hpp"
#include "drivers/can/cia402.hpp"
#include "drivers/sim/inprocess_can_transport.hpp"
#include "drivers/can/socketcan_transport.hpp"

#include <linux/can/error.h>
#include "drivers/sim/simulated_clock.hpp"
#include "tests/support/alloc_counter.hpp"

namespace isc::drivers {
namespace {

TEST(CandumpRecorder, WritesCandumpLogLines) {
  CandumpRecorder rec(1024, "can0");
  CanFrame f;
  f.id = 0x123;
  f.dlc = 4;
  f.data = {0xDE, 0xAD, 0xBE, 0xEF};
  test::NoAllocGuard guard;
  rec.record(1700000000.0, f);
  rec.record(12.0000015, cia402::makeSync());
  CanFrame e;
  e.id = 0x1ABCDEF0;
  e.extended = true;
  e.dlc = 1;
  e.data[0] = 0x7;
  rec.record(3.25, e);
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_EQ(rec.text(),
            "(1700000000.000000) can0 123#DEADBEEF\n"
            "(12.000002) can0 080#\n"
            "(3.250000) can0 1ABCDEF0#07\n");
}

TEST(CandumpRecorder, FullBufferDropsAndFlushEmpties) {
  CandumpRecorder rec(40, "can1");
  CanFrame f;
  f.id = 0x7FF;
  f.dlc = 8;
  rec.record(1.0, f);  // 39 bytes
  rec.record(2.0, f);
  EXPECT_EQ(rec.droppedFrames(), 1u);
  std::FILE* tmp = std::tmpfile();
  ASSERT_NE(tmp, nullptr);
  EXPECT_TRUE(rec.flush(tmp));
  EXPECT_EQ(rec.text().size(), 0u);
  std::rewind(tmp);
  char line[64] = {};
  ASSERT_NE(std::fgets(line, sizeof(line), tmp), nullptr);
  EXPECT_EQ(std::string(line), "(1.000000) can1 7FF#0000000000000000\n");
  std::fclose(tmp);
}

TEST(RecordingCanTransport, RecordsBothDirections) {
  std::array<sim::Cia402SimNodeParams, 1> nodes{};
  nodes[0].nodeId = 7;
  sim::InProcessCanTransport bus{nodes};
  CandumpRecorder rec(4096, "can0");
  sim::SimulatedClock clock(1.5);
  RecordingCanTransport recording(bus, rec, clock);
  ASSERT_EQ(recording.send(cia402::makeNmt(cia402::kNmtStart, 7)), CanIo::kOk);
  bus.advance(0.001);  // boot-up message
  CanFrame f;
  ASSERT_EQ(recording.receive(f), CanIo::kOk);
  EXPECT_EQ(rec.text(), "(1.500000) can0 000#0107\n(1.500000) can0 707#00\n");
}

TEST(SocketCanTransport, OpeningFailsWithAMessageNamingTheInterface) {
  // This host has no PF_CAN (or, if it has, no such interface): either way start-up
  // must fail clearly, naming the interface.
  try {
    SocketCanTransport t("isc_nocan0");
    FAIL() << "opened a CAN interface that does not exist";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("isc_nocan0"), std::string::npos) << what;
    const bool noKernel =
        what.find("the kernel has no CAN support") != std::string::npos && what.find("can_raw") != std::string::npos;
    const bool noInterface = what.find("no such CAN interface") != std::string::npos;
    EXPECT_TRUE(noKernel || noInterface) << what;
    std::printf("[ info     ] %s\n", what.c_str());
  }
  EXPECT_THROW(SocketCanTransport(""), std::runtime_error);
}

TEST(SocketCanFrames, DataFramesPassErrorAndRemoteFramesDoNot) {
  CanFrame out;
  can_frame data{};
  data.can_id = 0x181;
  data.can_dlc = 6;
  data.data[0] = 0x37;
  EXPECT_EQ(fromKernelFrame(data, sizeof(can_frame), out), CanIo::kOk);
  EXPECT_EQ(out.id, 0x181u);
  EXPECT_EQ(out.dlc, 6);
  EXPECT_EQ(out.data[0], 0x37);
  EXPECT_FALSE(out.extended);
  can_frame ext = data;
  ext.can_id = 0x1234567u | CAN_EFF_FLAG;
  EXPECT_EQ(fromKernelFrame(ext, sizeof(can_frame), out), CanIo::kOk);
  EXPECT_TRUE(out.extended);
  EXPECT_EQ(out.id, 0x1234567u);
  can_frame rtr = data;
  rtr.can_id |= CAN_RTR_FLAG;
  EXPECT_EQ(fromKernelFrame(rtr, sizeof(can_frame), out), CanIo::kIgnored);
  can_frame busOff{};
  busOff.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  EXPECT_EQ(fromKernelFrame(busOff, sizeof(can_frame), out), CanIo::kBusOff);
  can_frame warning{};
  warning.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
  EXPECT_EQ(fromKernelFrame(warning, sizeof(can_frame), out), CanIo::kIgnored);
  EXPECT_EQ(fromKernelFrame(data, 8, out), CanIo::kIgnored);  // a short read is no frame
  CanFrame plain;
  ASSERT_EQ(fromKernelFrame(data, sizeof(can_frame), plain), CanIo::kOk);
  const can_frame back = toKernelFrame(plain);
  EXPECT_EQ(back.can_id, 0x181u);
  EXPECT_EQ(back.can_dlc, 6);
  EXPECT_EQ(toKernelFrame(out).can_id, 0x1234567u | CAN_EFF_FLAG);
}

}  // namespace
}  // namespace isc::drivers
