// The typed command interface of the firmware: what the host wire protocol
// (issue "link", common/include/htetro/link/) calls once it has decoded a
// frame. Implemented by Firmware (app/firmware.hpp); an abstract class so
// the protocol can be tested against a mock.
//
// Motion commands (set_twist, set_icr, direct_drive, stop) feed the command
// watchdog: without one for SafetyConfig::command_timeout_ms (250 ms) the
// wheels ramp to zero and link::fault::kWatchdog latches. Telemetry and
// parameter calls do not feed it.
#pragma once

#include <stdint.h>

#include "drivers/calibration.hpp"
#include "htetro/link/param_table.hpp"
#include "htetro/link/telemetry.hpp"
#include "htetro/shape.hpp"
#include "htetro/twist.hpp"

namespace htetro {
namespace fw {

/// Parameter ids of get_param/set_param: the link protocol's table
/// (htetro/link/param_table.hpp) is the one list of ids and ranges; values
/// are floats (masks and integers are exact in float).
using ParamId = link::ParamId;

/// What the firmware knows beyond the telemetry frame (link::Telemetry, the
/// one definition of what goes on the wire): timing, bus health and the
/// raw and intermediate values tests and the simulator look at. None of
/// these facts is on the wire.
struct Diagnostics {
  uint32_t tick_count;
  uint16_t tick_us_last;  ///< execution time of the last tick [us]
  uint16_t tick_us_max;
  uint16_t core_us_last;          ///< CoreController::step() time [us]
  uint8_t encoder_fault_modules;  ///< bit i: module i's encoder faulted
  uint8_t bus_fault_modules;      ///< bit i: module i's RoboClaw faulted
  uint8_t lock_state;             ///< LockState
  Shape lock_shape;
  float beta_dot[4];          ///< the core's commanded steering rates of the last closed-loop step [rad/s]
  uint16_t beta_raw[4];       ///< raw encoder counts
  uint16_t battery_dv[4];     ///< [0.1 V]
  uint32_t driver_status[4];  ///< cmd 90 flags
  uint16_t bus_retries;
  uint16_t bus_failures;
  uint16_t bus_late;      ///< ticks that began with requests still pending
  uint16_t stack_unused;  ///< [bytes]
};

class CommandInterface {
 public:
  /// Closed-loop body twist in F_b (v_x, v_y [m/s], omega [rad/s]).
  virtual link::Error set_twist(const BodyTwist<float>& t) = 0;
  /// Closed-loop command in ICR form (twist.hpp IcrForm), via to_twist().
  virtual link::Error set_icr(const IcrForm<float>& f) = 0;
  /// Zero wheels this tick, leave closed-loop/direct mode. Always accepted.
  virtual link::Error stop() = 0;
  /// Magnets off, lock Unlocked; stops closed-loop motion.
  virtual link::Error release_lock() = 0;
  /// Starts confirming shape s: its switches must all close within
  /// lock_timeout_ms, then its magnets are energised.
  virtual link::Error confirm_shape(Shape s) = 0;
  /// The shape the controller uses; only at rest.
  virtual link::Error set_active_shape(Shape s) = 0;
  /// Direct drive of one module's wheels [rad/s, positive forward]; allowed
  /// while unlocked (transformations). Other modules keep their last values.
  virtual link::Error direct_drive(uint8_t module, float left, float right) = 0;
  /// One hinge move of a shape transformation (docs/transformation.md):
  /// hinge 0..2 to the lattice angle to_deg (0, 90, 180). Only at rest,
  /// latched in a lattice state, with no fault, and for a collision-free
  /// move; then the firmware steers, releases, turns and re-latches by
  /// itself. The same call while that move runs is its keep-alive (motion
  /// command: it feeds the watchdog); stop() aborts it.
  virtual link::Error move_hinge(uint8_t hinge, int16_t to_deg) = 0;
  /// Clears all latched faults; conditions still present latch again.
  virtual link::Error clear_faults() = 0;
  /// Fills the fields of the telemetry frame the firmware owns (filled_by fw
  /// in telemetry_fields.hpp), in their wire units, as after a handshake
  /// (mode: the link's run mode, flags without kHandshake); the link
  /// counters are left as they were.
  virtual void telemetry(link::Telemetry* out) const = 0;
  /// Control ticks run since boot.
  virtual uint32_t tick_count() const = 0;
  /// Control ticks between two telemetry frames (1 = every tick).
  virtual uint8_t telemetry_every_ticks() const { return 1; }
  virtual link::Error get_param(ParamId id, float* value) const = 0;
  /// Checks value with link::check_param_value (the one range check),
  /// then applies it and stores every parameter in EEPROM (blocking, ~20 ms
  /// on the AVR per changed value); only at rest. StorageError: applied, but
  /// not stored.
  virtual link::Error set_param(ParamId id, float value) = 0;
  virtual link::Error get_calibration(uint8_t module, ModuleCalibration* out) const = 0;
  /// Replaces module's calibration in RAM (valid at once); only at rest.
  virtual link::Error set_calibration(uint8_t module, const ModuleCalibration& c) = 0;
  /// Writes the calibration table to EEPROM (blocking, ~0.5 s); only at rest.
  virtual link::Error store_calibration() = 0;

 protected:
  ~CommandInterface() = default;
};

}  // namespace fw
}  // namespace htetro
