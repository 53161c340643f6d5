// The four RoboClaw units over the transaction engines of the two lines.
//
// Module i is unit BusConfig::address[i] on line BusConfig::line[i]; left
// wheel = M1, right wheel = M2. The one place the motor inversion
// (MotorConfig::invert_*_mask) is applied: speeds in and encoder counts out
// are positive forward above this class, in the unit's own sense below it. Requests are queued (never waited
// for); outcomes arrive through on_reply() during poll() and are kept per module: wheel-encoder counts (cmd
// 78), status flags (cmd 90), battery (cmd 24) and a mask of modules whose transaction failed, which the
// firmware takes once per tick and turns into a fault.
#pragma once

#include <stdint.h>

#include "app/config.hpp"
#include "drivers/roboclaw_engine.hpp"

namespace htetro {
namespace fw {

class MotorBus : public roboclaw::ReplySink {
 public:
  MotorBus(roboclaw::Engine& line0, roboclaw::Engine& line1) : lines_{&line0, &line1} {}

  void configure(const BusConfig& cfg) { cfg_ = cfg; }
  /// The motor senses to apply, read at every use (a SetParam of an
  /// invert mask takes effect at once); motor must outlive the bus.
  void set_motor_sense(const MotorConfig& motor) { motor_ = &motor; }

  // Each returns false when the line's queue is full (nothing queued).
  /// cmd 37; left/right [qpps], positive forward.
  bool send_speeds(uint8_t module, int32_t left_qpps, int32_t right_qpps);
  bool send_serial_timeout(uint8_t module);  ///< cmd 14
  bool request_encoders(uint8_t module);     ///< cmd 78
  bool request_status(uint8_t module);       ///< cmd 90
  bool request_battery(uint8_t module);      ///< cmd 24

  void poll();
  bool idle() const;

  /// Modules with a failed transaction since the last call (bit i).
  uint8_t take_failed_modules();
  /// Modules taken off the bus after a failed transaction (bit i): their
  /// reads are skipped and their writes (speeds forced to zero, cmd 14) get
  /// a single try, so a dead unit costs one timeout (~11 ms) per tick and
  /// does not starve its line-mates, yet is still told to stop.
  uint8_t offline_modules() const { return offline_; }
  /// Puts every module back on the bus (clear_faults).
  void reset_offline() { offline_ = 0; }
  /// Modules whose last cmd 90 reply had any flag set (bit i).
  uint8_t driver_error_modules() const { return driver_error_; }

  /// Wheel-encoder count of module's motor (0 left, 1 right), positive forward.
  int32_t encoder(uint8_t module, uint8_t motor) const {
    return inverted(module, motor) ? -enc_[module][motor] : enc_[module][motor];
  }
  uint32_t status(uint8_t module) const { return status_[module]; }
  uint16_t battery_decivolts(uint8_t module) const { return battery_[module]; }
  roboclaw::TxStatus last_failure(uint8_t module) const { return last_failure_[module]; }
  uint16_t retries() const;
  uint16_t failures() const;
  /// Requests refused by a full line queue, both lines, wraps.
  uint16_t refused() const;

  void on_reply(uint8_t tag, roboclaw::TxStatus status, const uint8_t* data, uint8_t n) override;

 private:
  enum Kind : uint8_t { kSpeeds = 0, kTimeout = 1, kEncoders = 2, kStatus = 3, kBattery = 4 };
  /// The queue slot for module's request of `kind` on its line (a unit
  /// offline gets a single try), to fill in place; nullptr when the line's
  /// queue is full.
  roboclaw::Request* claim(uint8_t module, Kind kind);
  bool is_offline(uint8_t module) const { return (offline_ & (1u << module)) != 0; }
  /// A read of reply_len bytes by command cmd, skipped (true) while the unit is offline.
  bool request_read(uint8_t module, uint8_t cmd, uint8_t reply_len, Kind kind);
  /// A write of data[0..n) by command cmd.
  bool send_write(uint8_t module, uint8_t cmd, const uint8_t* data, uint8_t n, Kind kind);
  bool inverted(uint8_t module, uint8_t motor) const {
    if (!motor_) return false;
    const unsigned mask = motor ? motor_->invert_right_mask : motor_->invert_left_mask;
    return ((mask >> module) & 1u) != 0;
  }

  roboclaw::Engine* lines_[2];
  BusConfig cfg_;
  const MotorConfig* motor_ = nullptr;
  int32_t enc_[4][2] = {{0, 0}, {0, 0}, {0, 0}, {0, 0}};  ///< as the units count them
  uint32_t status_[4] = {0, 0, 0, 0};
  uint16_t battery_[4] = {0, 0, 0, 0};
  roboclaw::TxStatus last_failure_[4] = {roboclaw::TxStatus::Ok, roboclaw::TxStatus::Ok,
                                         roboclaw::TxStatus::Ok, roboclaw::TxStatus::Ok};
  uint8_t failed_ = 0;
  uint8_t offline_ = 0;
  uint8_t driver_error_ = 0;
};

}  // namespace fw
}  // namespace htetro
