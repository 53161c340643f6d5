// The simulated board (software in the loop), after ArduPilot's
// AP_HAL_SITL: one object owns everything the firmware reaches through its
// HAL on a native build — clock, control-tick timer, EEPROM, watchdog and
// reset cause, and the plant-coupled devices (RoboClaw lines, AMT20x
// steering encoders on SPI, limit switches, magnets; plant_devices.hpp) —
// and hands out a fw::hal::Hal. The firmware (fw::Firmware, unchanged) runs
// on it in the in-process simulator (`htetro sim`), in htetro-fw-sim (real
// time, host link on a pty) and in tests; the simavr harness uses the same
// device models at byte and pin level.
//
// Time is simulated: advance(dt) moves the clock, steps the plant and raises
// a control tick every tick period (20 ms). The board never sleeps; callers
// pace it (htetro-fw-sim to the wall clock, `htetro sim` as fast as it can).
#pragma once

#include <stdint.h>

#include <string>

#include "drivers/amt20x.hpp"
#include "hal/hal.hpp"
#include "htetro_sim/plant_devices.hpp"

namespace htetro::sim {

/// Microsecond clock of simulated time. delay_us (SPI byte gaps) does not
/// move it: a native firmware's busy waits take no simulated time.
class SitlClock final : public fw::hal::Clock {
 public:
  uint32_t micros() const override { return now_us; }
  void delay_us(uint16_t) override {}
  uint32_t now_us = 1000;
};

/// The 50 Hz tick timer: due ticks accumulate (saturating at 255) until taken.
class SitlTicks final : public fw::hal::TickSource {
 public:
  uint8_t take_ticks() override {
    const uint8_t n = pending;
    pending = 0;
    return n;
  }
  uint32_t period_us() const override { return period; }
  uint8_t pending = 0;
  uint32_t period = 20000;
};

/// The 4 KB EEPROM, erased (0xFF) on a new board; it survives
/// SitlBoard::reset_firmware() and can be saved to and loaded from a file.
class SitlStorage final : public fw::hal::Storage {
 public:
  SitlStorage();
  bool read(uint16_t addr, uint8_t* dst, uint16_t n) override;
  bool write(uint16_t addr, const uint8_t* src, uint16_t n) override;
  /// Loads the image from path (missing file: stays erased). false and a
  /// one-line *error when the file exists but is not a 4096-byte image.
  bool load(const std::string& path, std::string* error);
  bool save(const std::string& path, std::string* error) const;
  static constexpr uint16_t kSize = 4096;
  uint8_t bytes[kSize];
  uint32_t writes = 0;  ///< bytes actually rewritten (EEPROM wear)
};

class SitlSystem final : public fw::hal::System {
 public:
  void arm_watchdog() override { armed = true; }
  void kick_watchdog() override { ++kicks; }
  bool reset_by_watchdog() const override { return watchdog_reset; }
  uint16_t stack_unused_bytes() const override { return 0; }  ///< not measured natively
  bool armed = false;
  uint32_t kicks = 0;
  bool watchdog_reset = false;
};

/// A host link that is not connected (the in-process simulator talks to the
/// firmware through its command interface): swallows writes, never reads.
class UnconnectedStream final : public fw::hal::ByteStream {
 public:
  uint8_t write(const uint8_t*, uint8_t n) override { return n; }
  uint8_t tx_free() const override { return 255; }
  uint8_t available() const override { return 0; }
  int16_t read() override { return -1; }
};

class SitlBoard {
 public:
  /// A board in the robot of `shape` at `start`, with the factory (identity)
  /// steering calibration in its EEPROM.
  SitlBoard(htetro::Shape shape, const htetro::RobotParams<double>& params, const host::SimConfig& config,
            const host::Pose2& start);
  SitlBoard(const SitlBoard&) = delete;
  SitlBoard& operator=(const SitlBoard&) = delete;

  /// The HAL of this board; the host link is `host` (nullptr: unconnected).
  fw::hal::Hal hal(fw::hal::ByteStream* host = nullptr);
  /// The steering-encoder driver the board is built with (AMT20x on SPI).
  fw::AbsoluteEncoder& encoder() { return encoder_; }

  /// Advances simulated time by dt [s]: the plant and devices step, the
  /// clock moves, a control tick is raised each time a tick period passes.
  void advance(double dt);
  double time() const { return devices_.time(); }

  PlantDevices& devices() { return devices_; }
  const PlantDevices& devices() const { return devices_; }
  SitlClock& clock() { return clock_; }
  SitlTicks& ticks() { return ticks_; }
  SitlStorage& storage() { return storage_; }
  SitlSystem& system() { return system_; }

 private:
  PlantDevices devices_;
  SitlClock clock_;
  SitlTicks ticks_;
  SitlStorage storage_;
  SitlSystem system_;
  UnconnectedStream unconnected_;
  fw::Amt20x encoder_;
  uint64_t elapsed_us_ = 0;  ///< simulated time since construction [us]
  uint64_t next_tick_us_ = 0;
};

}  // namespace htetro::sim
