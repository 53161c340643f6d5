// host/sim (roboclaw_model through plant_devices): the simulated RoboClaw
// units behave like real ones (docs/hardware.md, "RoboClaw packet serial"):
// acceleration ramps, encoder reset, direction bits, measured speeds, the
// serial timeout, multi-unit addressing and the 10 ms packet timeout. Every
// packet goes through the byte API the simavr harness uses; time moves only
// with PlantDevices::step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "../support/tolerances.hpp"
#include "app/config.hpp"
#include "drivers/crc16.hpp"
#include "htetro_sim/plant_devices.hpp"

namespace {

using htetro::sim::PlantDevices;

// Module 0 is unit 0x80 on line 0, its right motor (M2) mirrored; module 2
// is unit 0x82 on line 1 (fw BusConfig / MotorConfig defaults).
constexpr uint8_t kUnit0 = 0x80;
constexpr int32_t kHalfTurn = 30720;  // QPPS: half a wheel turn per second (61440 counts per turn)

PlantDevices make() {
  return PlantDevices(htetro::Shape::O, htetro::RobotParams<double>(), htetro::host::SimConfig::ideal(), {});
}

void run(PlantDevices& d, double seconds) {
  const long n = std::lround(seconds / 1e-3);
  for (long k = 0; k < n; ++k) d.step(1e-3);
}

std::vector<uint8_t> take_reply(PlantDevices& d, int line) {
  std::vector<uint8_t> r;
  uint8_t b = 0;
  while (d.roboclaw_tx(line, &b)) r.push_back(b);
  return r;
}

void send_raw(PlantDevices& d, int line, const std::vector<uint8_t>& bytes) {
  for (uint8_t b : bytes) d.roboclaw_rx(line, b);
}

// A write: address, command, data, CRC; returns what came back.
std::vector<uint8_t> write_cmd(PlantDevices& d, int line, std::vector<uint8_t> p) {
  const uint16_t c = htetro::fw::crc16_xmodem(p.data(), static_cast<uint16_t>(p.size()));
  p.push_back(static_cast<uint8_t>(c >> 8));
  p.push_back(static_cast<uint8_t>(c & 0xFF));
  send_raw(d, line, p);
  return take_reply(d, line);
}

// A read: address, command; returns the reply (data + CRC).
std::vector<uint8_t> read_cmd(PlantDevices& d, int line, uint8_t address, uint8_t cmd) {
  send_raw(d, line, {address, cmd});
  return take_reply(d, line);
}

void put32(std::vector<uint8_t>* v, int64_t x) {
  for (int s = 24; s >= 0; s -= 8) v->push_back(static_cast<uint8_t>(static_cast<uint32_t>(x) >> s));
}

std::vector<uint8_t> packet(uint8_t address, uint8_t cmd, std::vector<int64_t> words) {
  std::vector<uint8_t> p = {address, cmd};
  for (int64_t w : words) put32(&p, w);
  return p;
}

int32_t get32(const std::vector<uint8_t>& v, size_t at) {
  return static_cast<int32_t>(static_cast<uint32_t>(v[at]) << 24 | static_cast<uint32_t>(v[at + 1]) << 16 |
                              static_cast<uint32_t>(v[at + 2]) << 8 | v[at + 3]);
}

// The reply's CRC covers address, command and the reply data.
bool crc_ok(const std::vector<uint8_t>& r, uint8_t address, uint8_t cmd, size_t data_len) {
  if (r.size() != data_len + 2) return false;
  std::vector<uint8_t> all = {address, cmd};
  all.insert(all.end(), r.begin(), r.end() - 2);
  const uint16_t c = htetro::fw::crc16_xmodem(all.data(), static_cast<uint16_t>(all.size()));
  return r[data_len] == static_cast<uint8_t>(c >> 8) && r[data_len + 1] == static_cast<uint8_t>(c & 0xFF);
}

const std::vector<uint8_t> kAck = {0xFF};

// Forward wheels on module 0: M1 positive, M2 (mirrored) negative.
void drive_module0_forward(PlantDevices& d, int32_t qpps) {
  ASSERT_EQ(write_cmd(d, 0, packet(kUnit0, 37, {qpps, -qpps})), kAck);
}

// 1. cmd 38/39 ramp each motor's speed at its acceleration [QPPS/s].
TEST(RoboClawModel, Cmd38And39RampToTheSpeedAtTheGivenAcceleration) {
  PlantDevices d = make();
  // M1: 1 turn/s^2 up to 1 turn/s; M2: 2 turn/s^2 up to 1 turn/s (backwards = wheel forward).
  ASSERT_EQ(write_cmd(d, 0, packet(kUnit0, 38, {61440, 61440})), kAck);
  ASSERT_EQ(write_cmd(d, 0, packet(kUnit0, 39, {122880, -61440})), kAck);
  run(d, 0.25);
  EXPECT_NEAR(d.plant().left(0).command(), 0.25 * 2.0 * M_PI, 0.02);
  EXPECT_NEAR(d.plant().right(0).command(), 0.50 * 2.0 * M_PI, 0.03);
  run(d, 0.35);  // t = 0.6 s: M2 has arrived, M1 still ramps
  EXPECT_NEAR(d.plant().left(0).command(), 0.6 * 2.0 * M_PI, 0.02);
  EXPECT_NEAR(d.plant().right(0).command(), 2.0 * M_PI, htetro_test::kDoubleAccumulated);
  run(d, 0.6);
  EXPECT_NEAR(d.plant().left(0).command(), 2.0 * M_PI, htetro_test::kDoubleAccumulated);
}

// 1. cmd 40: both motors, one acceleration; a later cmd 40 ramps down from where the ramp is.
TEST(RoboClawModel, Cmd40RampsBothMotorsAndRampsDownFromTheCurrentSetpoint) {
  PlantDevices d = make();
  ASSERT_EQ(write_cmd(d, 1, packet(0x82, 40, {61440, kHalfTurn, -kHalfTurn})), kAck);
  run(d, 0.2);
  EXPECT_NEAR(d.plant().left(2).command(), 0.2 * 2.0 * M_PI, 0.02);
  EXPECT_NEAR(d.plant().right(2).command(), 0.2 * 2.0 * M_PI, 0.02);
  run(d, 0.5);
  EXPECT_NEAR(d.plant().left(2).command(), M_PI, htetro_test::kDoubleAccumulated);
  ASSERT_EQ(write_cmd(d, 1, packet(0x82, 40, {61440, 0, 0})), kAck);
  run(d, 0.25);
  EXPECT_NEAR(d.plant().left(2).command(), 0.25 * 2.0 * M_PI, 0.02);
  run(d, 0.5);
  EXPECT_EQ(d.plant().left(2).command(), 0.0);
  EXPECT_EQ(d.plant().right(2).command(), 0.0);
}

// 2. After cmd 20 the counters count on from 0 (they are not rewritten from the wheel angle).
TEST(RoboClawModel, ResetEncodersCountsOnFromZero) {
  PlantDevices d = make();
  drive_module0_forward(d, kHalfTurn);
  run(d, 1.0);
  std::vector<uint8_t> r = read_cmd(d, 0, kUnit0, 78);
  ASSERT_TRUE(crc_ok(r, kUnit0, 78, 8));
  EXPECT_NEAR(get32(r, 0), kHalfTurn, 50);
  EXPECT_NEAR(get32(r, 4), -kHalfTurn, 50);
  ASSERT_EQ(write_cmd(d, 0, {kUnit0, 20}), kAck);
  r = read_cmd(d, 0, kUnit0, 78);
  EXPECT_EQ(get32(r, 0), 0);
  EXPECT_EQ(get32(r, 4), 0);
  run(d, 0.5);
  r = read_cmd(d, 0, kUnit0, 78);
  ASSERT_TRUE(crc_ok(r, kUnit0, 78, 8));
  EXPECT_NEAR(get32(r, 0), kHalfTurn / 2, 50) << "half a second of counting after the reset";
  EXPECT_NEAR(get32(r, 4), -kHalfTurn / 2, 50);
}

// 3. cmd 16/17 status bit1 = backwards; cmd 18/19 status 0 forward, 1 backward.
TEST(RoboClawModel, EncoderAndSpeedReadsReportTheDirection) {
  PlantDevices d = make();
  drive_module0_forward(d, kHalfTurn);  // M1 turns forwards, M2 backwards (mirrored)
  run(d, 0.2);
  const std::vector<uint8_t> e1 = read_cmd(d, 0, kUnit0, 16);
  const std::vector<uint8_t> e2 = read_cmd(d, 0, kUnit0, 17);
  const std::vector<uint8_t> s1 = read_cmd(d, 0, kUnit0, 18);
  const std::vector<uint8_t> s2 = read_cmd(d, 0, kUnit0, 19);
  ASSERT_TRUE(crc_ok(e1, kUnit0, 16, 5));
  ASSERT_TRUE(crc_ok(e2, kUnit0, 17, 5));
  ASSERT_TRUE(crc_ok(s1, kUnit0, 18, 5));
  ASSERT_TRUE(crc_ok(s2, kUnit0, 19, 5));
  EXPECT_GT(get32(e1, 0), 0);
  EXPECT_EQ(e1[4] & 0x02, 0) << "M1 forward";
  EXPECT_LT(get32(e2, 0), 0);
  EXPECT_EQ(e2[4] & 0x02, 0x02) << "M2 backwards";
  EXPECT_EQ(e1[4] & 0x05, 0) << "M1 neither under- nor overflowed";
  EXPECT_EQ(e2[4] & 0x05, 0x01) << "M2 went below 0: the 32-bit counter underflowed";
  EXPECT_EQ(read_cmd(d, 0, kUnit0, 17)[4], 0x02) << "underflow clears once read, direction stays";
  EXPECT_EQ(s1[4], 0);
  EXPECT_EQ(s2[4], 1);
  // Reversed: the bits follow.
  ASSERT_EQ(write_cmd(d, 0, packet(kUnit0, 37, {-kHalfTurn, kHalfTurn})), kAck);
  run(d, 0.05);
  EXPECT_EQ(read_cmd(d, 0, kUnit0, 16)[4] & 0x02, 0x02);
  EXPECT_EQ(read_cmd(d, 0, kUnit0, 17)[4] & 0x02, 0);
  EXPECT_EQ(read_cmd(d, 0, kUnit0, 18)[4], 1);
  EXPECT_EQ(read_cmd(d, 0, kUnit0, 19)[4], 0);
}

// 4. Speed reads are what the encoders measure: ~0 once the serial timeout stopped the wheels.
TEST(RoboClawModel, SpeedReadsMeasureTheWheelsAndReadZeroAfterTheSerialTimeout) {
  PlantDevices d = make();
  ASSERT_EQ(write_cmd(d, 0, {kUnit0, 14, 1}), kAck);  // 100 ms
  drive_module0_forward(d, kHalfTurn);
  run(d, 0.05);
  std::vector<uint8_t> r = read_cmd(d, 0, kUnit0, 79);
  ASSERT_TRUE(crc_ok(r, kUnit0, 79, 8));
  EXPECT_NEAR(get32(r, 0), kHalfTurn, 2);  // the ideal motor follows at once
  EXPECT_NEAR(get32(r, 4), -kHalfTurn, 2);
  run(d, 0.5);  // silence: the unit's failsafe stops its motors
  ASSERT_EQ(d.plant().left(0).rate(), 0.0);
  r = read_cmd(d, 0, kUnit0, 79);
  ASSERT_TRUE(crc_ok(r, kUnit0, 79, 8));
  EXPECT_EQ(get32(r, 0), 0);
  EXPECT_EQ(get32(r, 4), 0);
  r = read_cmd(d, 0, kUnit0, 18);
  ASSERT_TRUE(crc_ok(r, kUnit0, 18, 5));
  EXPECT_EQ(get32(r, 0), 0);
}

// 5. Every valid packet to the unit refreshes its serial timeout; packets to other units do not.
TEST(RoboClawModel, AnyValidPacketToTheUnitRefreshesTheSerialTimeout) {
  PlantDevices d = make();
  ASSERT_EQ(write_cmd(d, 0, {kUnit0, 14, 2}), kAck);  // 200 ms
  drive_module0_forward(d, kHalfTurn);
  for (int k = 0; k < 10; ++k) {  // 1 s of reads and single-motor commands, no cmd 37
    run(d, 0.1);
    if (k % 2 == 0) {
      ASSERT_TRUE(crc_ok(read_cmd(d, 0, kUnit0, 78), kUnit0, 78, 8));
    } else {
      ASSERT_EQ(write_cmd(d, 0, packet(kUnit0, 35, {kHalfTurn})), kAck);
    }
  }
  run(d, 0.1);
  EXPECT_NEAR(d.plant().left(0).command(), M_PI, htetro_test::kDoubleAccumulated)
      << "still driving after 1.1 s without cmd 37";
  EXPECT_NEAR(d.plant().right(0).command(), M_PI, htetro_test::kDoubleAccumulated);
  // Traffic to the other unit on the line keeps only that unit alive.
  for (int k = 0; k < 4; ++k) {
    run(d, 0.1);
    ASSERT_TRUE(crc_ok(read_cmd(d, 0, 0x81, 78), 0x81, 78, 8));
  }
  EXPECT_EQ(d.plant().left(0).command(), 0.0) << "0x80 heard nothing for 0.4 s";
  EXPECT_EQ(d.plant().right(0).command(), 0.0);
  // A stopped unit stays stopped on reads; only a new drive command moves it.
  ASSERT_TRUE(crc_ok(read_cmd(d, 0, kUnit0, 78), kUnit0, 78, 8));
  run(d, 0.05);
  EXPECT_EQ(d.plant().left(0).command(), 0.0);
}

// 6. Only the units wired to a line answer, and only at their own address.
TEST(RoboClawModel, UnconfiguredAddressesStaySilent) {
  PlantDevices d = make();
  EXPECT_TRUE(crc_ok(read_cmd(d, 0, 0x80, 78), 0x80, 78, 8));
  EXPECT_TRUE(crc_ok(read_cmd(d, 1, 0x82, 78), 0x82, 78, 8));
  EXPECT_TRUE(read_cmd(d, 0, 0x82, 78).empty()) << "0x82 is on line 1";
  EXPECT_TRUE(read_cmd(d, 0, 0x84, 78).empty());
  EXPECT_TRUE(read_cmd(d, 1, 0x87, 90).empty());
  EXPECT_TRUE(write_cmd(d, 1, packet(0x84, 37, {kHalfTurn, kHalfTurn})).empty()) << "no ACK from nobody";
  // The unanswered write was framed: the line is in step for the next packet at once.
  EXPECT_TRUE(crc_ok(read_cmd(d, 1, 0x83, 78), 0x83, 78, 8));
}

// A packet the units cannot frame (unknown command) is dropped with what
// follows until the line has been quiet for 10 ms.
TEST(RoboClawModel, UnknownCommandIgnoresTheLineUntilTenMillisecondsOfQuiet) {
  PlantDevices d = make();
  send_raw(d, 0, {kUnit0, 250});
  EXPECT_TRUE(read_cmd(d, 0, kUnit0, 78).empty()) << "bytes right after an unknown command are not a packet";
  run(d, 0.005);
  EXPECT_TRUE(read_cmd(d, 0, kUnit0, 78).empty()) << "5 ms is not quiet enough";
  run(d, 0.011);
  EXPECT_TRUE(crc_ok(read_cmd(d, 0, kUnit0, 78), kUnit0, 78, 8)) << "framing again after 11 ms of quiet";
}

// More than 10 ms between two bytes of a packet drops the partial packet.
TEST(RoboClawModel, InterByteGapDropsAPartialPacket) {
  PlantDevices d = make();
  std::vector<uint8_t> p = packet(kUnit0, 37, {kHalfTurn, -kHalfTurn});
  send_raw(d, 0, std::vector<uint8_t>(p.begin(), p.begin() + 6));
  run(d, 0.020);
  EXPECT_TRUE(crc_ok(read_cmd(d, 0, kUnit0, 78), kUnit0, 78, 8)) << "a new packet after the gap";
  run(d, 0.05);
  EXPECT_EQ(d.plant().left(0).command(), 0.0) << "the half-sent drive command never applied";
  // Within 10 ms between bytes the packet holds together.
  send_raw(d, 0, std::vector<uint8_t>(p.begin(), p.begin() + 6));
  run(d, 0.008);
  EXPECT_TRUE(take_reply(d, 0).empty());
  const uint16_t c = htetro::fw::crc16_xmodem(p.data(), static_cast<uint16_t>(p.size()));
  std::vector<uint8_t> rest(p.begin() + 6, p.end());
  rest.push_back(static_cast<uint8_t>(c >> 8));
  rest.push_back(static_cast<uint8_t>(c & 0xFF));
  send_raw(d, 0, rest);
  EXPECT_EQ(take_reply(d, 0), kAck);
}

}  // namespace
