// HAL: the SPI bus of the steering encoders, master side, with four chip
// selects (one per module).
//
// Contract: begin(cs, mode) asserts chip select cs (0..3, active low on the
// wire) after configuring the SPI mode; transfer() clocks one byte out and
// returns the byte clocked in (blocking, a few microseconds); end(cs)
// releases chip select. Timing gaps between bytes are the driver's business
// (Clock::delay_us).
#pragma once

#include <stdint.h>

namespace htetro {
namespace fw {
namespace hal {

enum class SpiMode : uint8_t { Mode0 = 0, Mode1 = 1, Mode2 = 2, Mode3 = 3 };

class SpiBus {
 public:
  virtual void begin(uint8_t cs, SpiMode mode) = 0;
  virtual uint8_t transfer(uint8_t out) = 0;
  virtual void end(uint8_t cs) = 0;

 protected:
  ~SpiBus() = default;
};

}  // namespace hal
}  // namespace fw
}  // namespace htetro
