// Native HAL fakes with test-side setters (in the manner of WPILib's HALSIM):
// unit tests drive time, inputs and faults through these without hooks in production code. Native only (they
// use the C++ standard library).
#pragma once

#include <stdint.h>

#include <deque>
#include <vector>

#include "hal/hal.hpp"

namespace htetro {
namespace fw {
namespace fake {

/// Clock whose time only moves when the test says so (delay_us moves it;
/// step_per_read > 0 also moves it by that much after every read: code that
/// takes time).
class Clock : public hal::Clock {
 public:
  uint32_t micros() const override {
    const uint32_t t = now_us;
    now_us += step_per_read;
    return t;
  }
  void delay_us(uint16_t us) override { now_us += us; }
  void advance_us(uint32_t us) { now_us += us; }
  mutable uint32_t now_us = 0;
  uint32_t step_per_read = 0;
};

// Tick source and EEPROM of the firmware suites: the SITL board's
// (htetro_sim/sitl_board.hpp: sim::SitlTicks, sim::SitlStorage).

/// A byte stream with an unbounded-ish transmit log and a receive queue.
class ByteStream : public hal::ByteStream {
 public:
  uint8_t write(const uint8_t* data, uint8_t n) override;
  uint8_t tx_free() const override { return tx_capacity; }
  uint8_t available() const override { return static_cast<uint8_t>(rx.size() > 255 ? 255 : rx.size()); }
  int16_t read() override;
  /// Queues bytes the firmware will receive.
  void push_rx(const std::vector<uint8_t>& bytes) { rx.insert(rx.end(), bytes.begin(), bytes.end()); }

  std::vector<uint8_t> tx;  ///< everything written
  std::deque<uint8_t> rx;
  uint8_t tx_capacity = 64;  ///< write() accepts at most this many per call
};

/// SPI bus: replies are scripted per chip select; every event is logged.
class Spi : public hal::SpiBus {
 public:
  struct Event {
    enum Kind : uint8_t { Begin, Transfer, End } kind;
    uint8_t cs;
    uint8_t out;  ///< Transfer: byte sent; Begin: SPI mode
  };
  void begin(uint8_t cs, hal::SpiMode mode) override;
  uint8_t transfer(uint8_t out) override;
  void end(uint8_t cs) override;

  void script(uint8_t cs, const std::vector<uint8_t>& replies);
  std::vector<uint8_t> sent(uint8_t cs) const;  ///< bytes clocked out on cs

  std::vector<Event> log;
  std::deque<uint8_t> replies[4];
  uint8_t idle_reply = 0xFF;  ///< clocked in when a script runs dry
  int8_t selected = -1;
};

class Magnets : public hal::MagnetBank {
 public:
  void set_mask(uint8_t m) override { mask = m; }
  uint8_t mask = 0xFF;  ///< 0xFF until the firmware first sets it
};

class Switches : public hal::SwitchBank {
 public:
  uint8_t read_closed_mask() override { return closed; }
  uint8_t closed = 0;
};

/// 4 KB EEPROM, erased (0xFF) at construction.
/// Scripted EEPROM for the driver suites: `fail` makes every access fail.
class Storage : public hal::Storage {
 public:
  Storage();
  bool read(uint16_t addr, uint8_t* dst, uint16_t n) override;
  bool write(uint16_t addr, const uint8_t* src, uint16_t n) override;
  uint8_t bytes[4096];
  bool fail = false;
};

class System : public hal::System {
 public:
  void arm_watchdog() override { armed = true; }
  void kick_watchdog() override { ++kicks; }
  bool reset_by_watchdog() const override { return watchdog_reset; }
  uint16_t stack_unused_bytes() const override { return stack_unused; }
  bool armed = false;
  uint32_t kicks = 0;
  bool watchdog_reset = false;
  uint16_t stack_unused = 0;
};

}  // namespace fake
}  // namespace fw
}  // namespace htetro
