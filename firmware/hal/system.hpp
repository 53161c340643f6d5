// HAL: the processor itself: hardware watchdog, reset cause, stack usage.
//
// Contract: arm_watchdog() starts the hardware watchdog (AVR: 120 ms);
// from then on kick_watchdog() must be called more often than that or the
// board resets. The firmware kicks it once per main-loop pass, so a hang
// anywhere resets the board into its boot state (motors stopped).
#pragma once

#include <stdint.h>

namespace htetro {
namespace fw {
namespace hal {

class System {
 public:
  virtual void arm_watchdog() = 0;
  virtual void kick_watchdog() = 0;
  /// True when the last reset was caused by the hardware watchdog.
  virtual bool reset_by_watchdog() const = 0;
  /// Stack bytes never touched since boot (painted-stack scan); 0 if unknown.
  /// Bounded cost: it may advance a resumable scan by a small chunk and
  /// return the last complete result (the telemetry calls it every tick).
  virtual uint16_t stack_unused_bytes() const = 0;

 protected:
  ~System() = default;
};

}  // namespace hal
}  // namespace fw
}  // namespace htetro
