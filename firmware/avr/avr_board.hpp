// Register-level drivers of the Mega 2560 board behind the HAL: SPI,
// clock (Timer3), control tick (Timer1), magnets and switches (GPIO),
// EEPROM, watchdog and stack monitor. Own code rather than the Arduino core
// (docs/firmware.md): a few hundred bytes, no hidden Timer0 ISR or
// heap-backed String, every register visible for the simavr harness.
#pragma once

#include <stdint.h>

#include "hal/hal.hpp"

namespace htetro {
namespace fw {
namespace avr {

/// SPI master at 500 kHz, chip selects high (the pins and clock; no
/// transfer): Spi::init(), and the interrupt-driven encoder sampler alone.
void spi_init();

class Spi : public hal::SpiBus {
 public:
  void init() { spi_init(); }
  void begin(uint8_t cs, hal::SpiMode mode) override;
  uint8_t transfer(uint8_t out) override;
  void end(uint8_t cs) override;
};

/// Timer3 free-running at F_CPU/8 (2 MHz); overflow ISR extends it.
class Clock : public hal::Clock {
 public:
  void init();
  uint32_t micros() const override;
  void delay_us(uint16_t us) override;
};

/// Timer1 in CTC mode at hz; the compare ISR counts due ticks.
class TickTimer : public hal::TickSource {
 public:
  void init(uint16_t hz);
  uint8_t take_ticks() override;
  uint32_t period_us() const override { return period_us_; }

 private:
  uint32_t period_us_ = 20000;
};

class Magnets : public hal::MagnetBank {
 public:
  void init();
  void set_mask(uint8_t mask) override;
};

class Switches : public hal::SwitchBank {
 public:
  void init();
  uint8_t read_closed_mask() override;
};

/// The 4 KB EEPROM; write() rewrites changed bytes only and kicks the
/// watchdog while waiting for each (3.4 ms a byte).
class Eeprom : public hal::Storage {
 public:
  bool read(uint16_t addr, uint8_t* dst, uint16_t n) override;
  bool write(uint16_t addr, const uint8_t* src, uint16_t n) override;
};

class System : public hal::System {
 public:
  /// 120 ms (WDP = 0011, 16 k cycles of the 128 kHz oscillator), interrupt +
  /// reset mode: WDT_vect marks a .noinit word at the first time-out, the
  /// second resets (a hang resets after 120..240 ms); see avr_board.cpp.
  void arm_watchdog() override;
  void kick_watchdog() override;
  bool reset_by_watchdog() const override;
  /// Resumable scan of the painted stack, kStackScanChunk bytes a call
  /// (~2,000 cycles): the result is refreshed every ~40 calls. A whole scan
  /// per call (~5 KB, ~70,000 cycles) at the telemetry rate starved the
  /// RoboClaw engines (simavr: encoder reads dropped, odometry froze).
  uint16_t stack_unused_bytes() const override;

 private:
  static constexpr uint8_t kStackScanChunk = 128;
  mutable const uint8_t* scan_cursor_ = nullptr;
  mutable uint16_t scan_run_ = 0;
  mutable uint16_t scan_result_ = 0;
};

}  // namespace avr
}  // namespace fw
}  // namespace htetro
