// HAL: time. A free-running microsecond clock and the fixed-rate tick source
// that paces the control loop.
//
// Contract: micros() wraps at 2^32 us (71.6 min); compare times only by
// unsigned difference (now - then), never with < on absolute values.
#pragma once

#include <stdint.h>

namespace htetro {
namespace fw {
namespace hal {

class Clock {
 public:
  /// Microseconds since boot, wrapping.
  virtual uint32_t micros() const = 0;
  /// Busy-waits about us microseconds (used only for SPI byte gaps).
  virtual void delay_us(uint16_t us) = 0;

 protected:
  ~Clock() = default;
};

/// A hardware timer firing at the control rate (AVR: Timer1 CTC interrupt).
class TickSource {
 public:
  /// Number of timer periods elapsed since the previous call (0 when the
  /// next tick is not due yet), saturating at 255. More than one means the
  /// loop overran.
  virtual uint8_t take_ticks() = 0;
  /// The period [us] the timer was started with.
  virtual uint32_t period_us() const = 0;

 protected:
  ~TickSource() = default;
};

}  // namespace hal
}  // namespace fw
}  // namespace htetro
