// A complete firmware on the native fakes: two RoboClaw line models with
// units 0x80, 0x81 (line 0) and 0x82, 0x83 (line 1), the firmware's default
// bus wiring (other addresses stay silent), fake encoders, switches, magnets, EEPROM with a valid
// calibration, clock and tick source.
#pragma once

#include <gtest/gtest.h>

#include "app/firmware.hpp"
#include "fake_encoders.hpp"
#include "fake_hal.hpp"
#include "htetro_sim/roboclaw_model.hpp"
#include "htetro_sim/sitl_board.hpp"

namespace fwtest {

using namespace htetro;
using namespace htetro::fw;

class FirmwareTest : public ::testing::Test {
 protected:
  FirmwareTest()
      : hal_{{&line0, &line1}, &host, &spi, &magnets, &switches, &clock, &ticks, &storage, &sys},
        fw(hal_, encoder) {
    line0.add_unit(0x80);
    line0.add_unit(0x81);
    line1.add_unit(0x82);
    line1.add_unit(0x83);
    store_calibration(storage, identity_calibration());
    clock.now_us = 1000000;
  }

  sim::RoboClawLine::Unit& unit(uint8_t module) {
    return (module < 2 ? line0 : line1).unit(static_cast<uint8_t>(0x80 + module));
  }

  /// One 20 ms tick period: polls every 1 ms, then the tick fires.
  void tick() {
    for (int i = 0; i < 20; ++i) {
      clock.advance_us(1000);
      fw.poll();
    }
    ticks.pending = 1;
    fw.poll();
  }
  void ticks_n(int n) {
    for (int i = 0; i < n; ++i) tick();
  }

  /// Locks shape s: closes its switches, confirms, waits for the lock.
  void lock(Shape s) {
    switches.closed = fw.config().lock.shape[static_cast<uint8_t>(s)].switches;
    ticks_n(1);  // debounce
    ASSERT_EQ(fw.set_active_shape(s), link::Error::Ok);
    ASSERT_EQ(fw.confirm_shape(s), link::Error::Ok);
    tick();
    ASSERT_TRUE(fw.lock().locked_in(s));
  }

  bool all_units_stopped() {
    for (uint8_t m = 0; m < 4; ++m) {
      if (unit(m).speed_m1 != 0 || unit(m).speed_m2 != 0) return false;
    }
    return true;
  }

  /// Begins and drives all modules at a moderate speed in closed loop.
  void start_moving() {
    fw.begin();
    lock(Shape::I);
    ASSERT_EQ(fw.set_twist({0.2f, 0.0f, 0.0f}), link::Error::Ok);
    for (int i = 0; i < 5; ++i) {
      fw.set_twist({0.2f, 0.0f, 0.0f});
      tick();
    }
    ASSERT_FALSE(all_units_stopped());
  }

  sim::RoboClawLine line0, line1;
  fake::ByteStream host;
  fake::Spi spi;
  fake::Magnets magnets;
  fake::Switches switches;
  fake::Clock clock;
  sim::SitlTicks ticks;  // the SITL board's own tick source and EEPROM
  sim::SitlStorage storage;
  fake::System sys;
  fake::Encoder encoder;
  hal::Hal hal_;
  Firmware fw;
};

}  // namespace fwtest
