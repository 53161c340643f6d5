// host/sim (plant_devices): the plant-coupled device layer's fault-injection hooks
// (used by the simavr harness, host/sim/avr_sim) and its encoder convention.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "drivers/crc16.hpp"
#include "htetro_sim/plant_devices.hpp"

namespace {

using htetro::sim::PlantDevices;
using Failure = htetro::sim::RoboClawLine::Failure;

PlantDevices make() {
  return PlantDevices(htetro::Shape::O, htetro::RobotParams<double>(), htetro::host::SimConfig::ideal(), {});
}

// Writes a packet (address, command, data, CRC) on `line` and returns the answer.
std::vector<uint8_t> transact(PlantDevices& d, int line, std::vector<uint8_t> p, bool with_crc) {
  if (with_crc) {
    const uint16_t c = htetro::fw::crc16_xmodem(p.data(), static_cast<uint16_t>(p.size()));
    p.push_back(static_cast<uint8_t>(c >> 8));
    p.push_back(static_cast<uint8_t>(c & 0xFF));
  }
  for (uint8_t b : p) d.roboclaw_rx(line, b);
  std::vector<uint8_t> r;
  uint8_t b = 0;
  while (d.roboclaw_tx(line, &b)) r.push_back(b);
  return r;
}

void put32(std::vector<uint8_t>* v, int32_t x) {
  for (int s = 24; s >= 0; s -= 8) v->push_back(static_cast<uint8_t>(static_cast<uint32_t>(x) >> s));
}

int32_t get32(const std::vector<uint8_t>& v, size_t at) {
  return static_cast<int32_t>(static_cast<uint32_t>(v[at]) << 24 | static_cast<uint32_t>(v[at + 1]) << 16 |
                              static_cast<uint32_t>(v[at + 2]) << 8 | v[at + 3]);
}

// cmd 78 (read both encoder counts): 8 data bytes + CRC over address, command, data.
bool crc_ok(const std::vector<uint8_t>& r, uint8_t address, uint8_t cmd) {
  if (r.size() != 10) return false;
  std::vector<uint8_t> all = {address, cmd};
  all.insert(all.end(), r.begin(), r.end() - 2);
  const uint16_t c = htetro::fw::crc16_xmodem(all.data(), static_cast<uint16_t>(all.size()));
  return r[8] == static_cast<uint8_t>(c >> 8) && r[9] == static_cast<uint8_t>(c & 0xFF);
}

TEST(PlantDevices, ForcedOpenSwitchReadsOpenUntilReleased) {
  PlantDevices d = make();
  const uint8_t closed = d.switches_closed();
  ASSERT_NE(closed, 0u);
  int k = 0;
  while (!(closed & (1u << k))) ++k;
  d.force_switch_open(k, true);
  EXPECT_EQ(d.switches_closed(), closed & ~(1u << k));
  d.force_switch_open(k, false);
  EXPECT_EQ(d.switches_closed(), closed);
}

TEST(PlantDevices, RoboClawFailureModes) {
  PlantDevices d = make();
  // Module 1 is unit 0x81 on line 0 (fw BusConfig defaults).
  const std::vector<uint8_t> ok = transact(d, 0, {0x81, 78}, false);
  EXPECT_TRUE(crc_ok(ok, 0x81, 78));
  d.set_roboclaw_failure(1, Failure::Silent);
  EXPECT_TRUE(transact(d, 0, {0x81, 78}, false).empty());
  EXPECT_TRUE(crc_ok(transact(d, 0, {0x80, 78}, false), 0x80, 78))
      << "the other unit on the line still answers";
  d.set_roboclaw_failure(1, Failure::BadCrc);
  const std::vector<uint8_t> bad = transact(d, 0, {0x81, 78}, false);
  EXPECT_EQ(bad.size(), 10u);
  EXPECT_FALSE(crc_ok(bad, 0x81, 78));
  d.set_roboclaw_failure(1, Failure::None);
  EXPECT_TRUE(crc_ok(transact(d, 0, {0x81, 78}, false), 0x81, 78));
}

// Driving forward: the plant's wheels turn forward, and the raw unit counts
// follow the firmware's motor inversion (right motors mirrored), so that the
// firmware's inverted telemetry counts are positive forward with
// counts_per_wheel_rev = cpr * gear (issue 5's convention).
TEST(PlantDevices, ForwardSpeedTurnsWheelsForwardAndCountsFollowTheInversion) {
  PlantDevices d = make();
  const htetro::fw::FirmwareConfig cfg{};
  const double cpr = cfg.motor.counts_per_wheel_rev();
  const int32_t qpps = static_cast<int32_t>(cpr / 2.0);  // half a wheel turn per second
  for (uint8_t m = 0; m < 4; ++m) {
    const uint8_t bit = static_cast<uint8_t>(1u << m);
    std::vector<uint8_t> p = {cfg.bus.address[m], 37};
    put32(&p, (cfg.motor.invert_left_mask & bit) ? -qpps : qpps);
    put32(&p, (cfg.motor.invert_right_mask & bit) ? -qpps : qpps);
    EXPECT_EQ(transact(d, cfg.bus.line[m], p, true), std::vector<uint8_t>{0xFF});
  }
  for (int k = 0; k < 2000; ++k) d.step(1e-3);
  for (uint8_t m = 0; m < 4; ++m) {
    EXPECT_GT(d.plant().left(m).rate(), 2.5);
    EXPECT_GT(d.plant().right(m).rate(), 2.5);
    const std::vector<uint8_t> r = transact(d, cfg.bus.line[m], {cfg.bus.address[m], 78}, false);
    ASSERT_TRUE(crc_ok(r, cfg.bus.address[m], 78));
    const uint8_t bit = static_cast<uint8_t>(1u << m);
    const double l = get32(r, 0) * ((cfg.motor.invert_left_mask & bit) ? -1.0 : 1.0);
    const double rr = get32(r, 4) * ((cfg.motor.invert_right_mask & bit) ? -1.0 : 1.0);
    // 2 s at up to pi rad/s (the ideal motor has no lag): up to one wheel turn.
    EXPECT_GT(l, 0.5 * cpr) << "module " << int(m);
    EXPECT_LE(l, 1.0 * cpr + 1.0) << "module " << int(m);
    EXPECT_GT(rr, 0.5 * cpr) << "module " << int(m);
    EXPECT_LE(rr, 1.0 * cpr + 1.0) << "module " << int(m);
  }
}

}  // namespace
