// Latched fault bits. A fault stays set until CommandInterface::clear_faults
// (conditions still present latch again on the next tick).
#pragma once

#include <stdint.h>

namespace htetro {
namespace fw {

enum FaultBit : uint16_t {
  kFaultCommandTimeout = 1u << 0,  ///< no motion command for command_timeout_ms: ramp to zero
  kFaultMorphology = 1u << 1,      ///< a required limit switch opened while locked
  kFaultEncoder = 1u << 2,         ///< a steering encoder read failed
  kFaultMotorBus = 1u << 3,        ///< a RoboClaw transaction failed after retries
  kFaultMotorDriver = 1u << 4,     ///< a RoboClaw reported error flags (cmd 90)
  kFaultLockTimeout = 1u << 5,     ///< confirm_shape: switches did not close in time
  kFaultCalibration = 1u << 6,     ///< calibration table missing/corrupt (closed loop refused)
  kFaultWatchdogReset = 1u << 7,   ///< the last reset came from the hardware watchdog
  kFaultController = 1u << 8,      ///< the core returned a non-finite wheel rate
  kFaultHingeStall = 1u << 9,      ///< a hinge move's target switch did not close in time (stalled/blocked)
};

/// Faults that stop the motors at once (no ramp).
constexpr uint16_t kHardStopFaults = kFaultMorphology | kFaultEncoder | kFaultMotorBus | kFaultMotorDriver |
                                     kFaultWatchdogReset | kFaultController | kFaultHingeStall;
/// Faults that refuse every motion command until cleared.
constexpr uint16_t kMotionBlockingFaults = kHardStopFaults | kFaultCommandTimeout;

}  // namespace fw
}  // namespace htetro
