// The firmware application: control loop, safety supervisor, shape lock and
// the command interface, written against the HAL only (hal/hal.hpp), so the
// same object runs on the ATmega2560 (avr/main.cpp) and natively (tests,
// the firmware-in-the-loop simulator).
//
// Life cycle: construct with the board's Hal and steering encoder (all
// static), call begin() once, then poll() in an endless loop.
//
// poll(): kicks the hardware watchdog, samples the limit switches (debounced
// over debounce_ms of time, by the samples' timestamps: a pass on the AVR can
// last most of a tick), advances the RoboClaw engines, and runs one control tick when
// the tick timer (50 Hz) says so. One tick:
//   0. takes the outcomes of the previous tick's bus transactions (faults);
//   1. reads the four steering encoders and applies the calibration;
//   2. samples the switches again, advances the shape lock, drives the magnets;
//   3. checks the command watchdog;
//   4. runs the core's fixed-point tick (CoreController) toward the latest
//      twist (closed loop) or takes the direct-drive wheel rates;
//   5. passes the wheel rates (integer mrad/s from here on: the core's float
//      output is converted once) through the supervisor's limits (hard
//      stop, watchdog ramp, rate and slew limits);
//   6. queues cmd 37 (mrad/s -> QPPS, integer) and cmd 78 for every module, plus one
//      housekeeping read (cmd 90 / 24) every few ticks, and the RoboClaw
//      serial-timeout failsafe (cmd 14): to every unit after clear_faults(),
//      and to one unit every kFailsafeEveryTicks in rotation, so a unit that
//      browned out or was powered after boot gets it back.
// GPIOR0 probe markers bracket the tick and the core call (hal/probe.hpp).
#pragma once

#include <stdint.h>

#include "app/command_interface.hpp"
#include "app/config.hpp"
#include "app/core_controller.hpp"
#include "app/hinge_mover.hpp"
#include "app/motor_bus.hpp"
#include "app/shape_lock.hpp"
#include "app/supervisor.hpp"
#include "drivers/abs_encoder.hpp"
#include "drivers/calibration.hpp"
#include "drivers/debouncer.hpp"
#include "drivers/roboclaw_engine.hpp"
#include "drivers/units.hpp"
#include "hal/hal.hpp"
#include "htetro/link/vocabulary.hpp"
#include "htetro/module_controller.hpp"

namespace htetro {
namespace fw {

class Firmware : public CommandInterface {
 public:
  /// One unit's cmd 14 is resent every this many ticks (each unit every 4x).
  static constexpr uint8_t kFailsafeEveryTicks = 10;
  /// Ticks between two measurements of the commanded non-concurrency (telemetry).
  static constexpr uint8_t kResidualEveryTicks = 10;
  /// A due measurement (~1.5 ms on the ATmega2560) runs only while the tick
  /// has used at most this much before it [us]; else on the next tick with
  /// room: it never joins the longest core steps (lambda ticks), which keeps
  /// the worst tick under 30 % of the 20 ms period.
  static constexpr uint32_t kResidualSlackUs = 2800;

  Firmware(const hal::Hal& hal, AbsoluteEncoder& encoder);

  /// Boot: reset cause, calibration, parameters (EEPROM), magnets, RoboClaw
  /// failsafe and zero speeds, hardware watchdog.
  void begin();
  /// One main-loop pass; never blocks.
  void poll();

  // --- CommandInterface (app/commands.cpp, app/params.cpp) ---
  link::Error set_twist(const BodyTwist<float>& t) override;
  link::Error set_icr(const IcrForm<float>& f) override;
  link::Error stop() override;
  link::Error release_lock() override;
  link::Error confirm_shape(Shape s) override;
  link::Error set_active_shape(Shape s) override;
  link::Error direct_drive(uint8_t module, float left, float right) override;
  link::Error clear_faults() override;
  link::Error move_hinge(uint8_t hinge, int16_t to_deg) override;
  void telemetry(link::Telemetry* out) const override;
  /// What the firmware knows beyond the telemetry frame (tests, simulator).
  void diagnostics(Diagnostics* out) const;
  /// The run mode the link reports after a handshake: Faulted over a
  /// motion-blocking fault, Unlocked when not latched in the active shape
  /// (unless driving directly or transforming), else the drive mode.
  link::RunMode link_mode() const;
  uint32_t tick_count() const override { return tick_count_; }
  uint8_t telemetry_every_ticks() const override { return fw::telemetry_every_ticks(cfg_.link.telemetry_hz); }
  /// Sets the telemetry rate [Hz]: 50, 25 or 10; false (unchanged) otherwise.
  bool set_telemetry_hz(uint8_t hz);
  link::Error get_param(ParamId id, float* value) const override;
  link::Error set_param(ParamId id, float value) override;
  link::Error get_calibration(uint8_t module, ModuleCalibration* out) const override;
  link::Error set_calibration(uint8_t module, const ModuleCalibration& c) override;
  link::Error store_calibration() override;

  const FirmwareConfig& config() const { return cfg_; }
  /// True when the parameter block in EEPROM was corrupt, of another version
  /// or held a refused value at boot, so the defaults are in use; cleared by
  /// the next successful store (set_param). Telemetry flag kParamsDefaulted.
  bool params_defaulted() const { return params_defaulted_; }
  uint16_t faults() const { return faults_; }
  link::RunMode mode() const { return mode_; }
  const ShapeLock& lock() const { return lock_; }
  /// The wheel rates sent last [rad/s] (converted: tests, not the tick).
  WheelSet output() const { return wheels_from(output_); }
  const WheelRates& output_rates() const { return output_; }
  /// The wheel rates the core asked for on the last closed-loop tick, before
  /// the supervisor (tests, the simulator's measure of what reaches the wheels).
  const WheelRates& core_target() const { return core_target_; }
  const HingeMover& mover() const { return mover_; }

 private:
  void run_tick(uint8_t ticks);
  void advance_phases();
  void read_encoders();
  /// Feeds the debouncer one raw switch sample taken at now_us.
  void sample_switches(uint32_t now_us);
  void send_outputs();
  /// The integer output scales from the parameters (boot, set_param): QPPS
  /// per mrad/s, the supervisor's per-tick limits and the safety timeouts in
  /// us. Float and 32-bit multiplies, off the tick.
  void refresh_output_scales();
  void latch(uint16_t bits) { faults_ = static_cast<uint16_t>(faults_ | bits); }
  bool at_rest() const { return mode_ == link::RunMode::Idle && all_zero(output_); }
  void note_command();
  void apply_bus_config();
  link::Error check_motion_allowed() const;
  // --- shape transformation (app/transform.cpp) ---
  /// Wheel rates of the last tick from the RoboClaw encoder counts [rad/s].
  void measure_wheel_rates(float dt);
  /// One tick of the hinge move: its wheel rates; ends it (lock, faults).
  WheelSet run_move(float dt, uint8_t opened);
  /// Ends a running move without completing it: still steering, the lock
  /// returns; turning, the lock is lost with the latched hinges' magnets on.
  void abort_move();
  // --- parameters (app/params.cpp) ---
  /// link::check_param_value plus the firmware's own rules (lock switch masks).
  bool param_allowed(uint8_t id, float value) const;
  /// Stores an allowed value: RobotParams rows into *p, the others into cfg_.
  void apply_param(uint8_t id, float value, RobotParams<float>* p);
  /// Writes every writable parameter to the EEPROM block (app/param_store.hpp).
  link::Error store_params();
  /// Boot: the EEPROM block's values, or the defaults and params_defaulted_.
  void load_params();

  hal::Hal hal_;
  AbsoluteEncoder& encoder_;
  roboclaw::Engine line0_;
  roboclaw::Engine line1_;
  MotorBus bus_;
  FirmwareConfig cfg_;
  CoreController controller_;
  CalibrationTable cal_;
  bool cal_ok_ = false;
  bool params_defaulted_ = false;
  ShapeLock lock_;
  Debouncer debouncer_;
  Shape active_shape_ = Shape::O;
  HingeMover mover_;
  int32_t last_counts_[4][2] = {{0, 0}, {0, 0}, {0, 0}, {0, 0}};
  float wheel_rate_left_[4] = {0, 0, 0, 0};  ///< measured [rad/s]
  float wheel_rate_right_[4] = {0, 0, 0, 0};

  link::RunMode mode_ = link::RunMode::Idle;
  BodyTwist<float> twist_ = {0.0f, 0.0f, 0.0f};
  WheelRates direct_;
  WheelRates output_;
  WheelRates core_target_ = zero_rates();
  QppsScale qpps_scale_ = {0, 0, 32768};
  RateLimits limits_one_tick_ = {0, 0, 0};  ///< for one period
  uint32_t lock_timeout_us_ = 0;            ///< cfg_.safety.lock_timeout_ms [us]
  uint32_t command_timeout_us_ = 0;         ///< cfg_.safety.command_timeout_ms [us]
  uint32_t stop_window_us_ = 0;             ///< cfg_.safety.command_stop_window_ms [us]
  bool stop_now_ = false;
  uint32_t last_command_us_ = 0;
  uint16_t faults_ = 0;
  uint8_t encoder_fault_modules_ = 0;
  uint8_t bus_fault_modules_ = 0;
  uint8_t failsafe_pending_ = 0;  ///< modules due a cmd 14 (clear_faults, rotation)

  int16_t beta_e4_[4] = {0, 0, 0, 0};          ///< calibrated steering angles [1e-4 rad]
  fixed::Angle beta_angle_[4] = {0, 0, 0, 0};  ///< the same angles for the core
  int16_t beta_d_e4_[4] = {0, 0, 0, 0};        ///< the core's last steering targets [1e-4 rad]
  int32_t beta_dot_[4] = {0, 0, 0, 0};         ///< the core's last steering rates [rad/s], Q16
  uint8_t transient_mode_ = 0;
  uint32_t tick_start_us_ = 0;
  uint16_t beta_raw_[4] = {0, 0, 0, 0};
  int16_t residual_e4_ = 0;   ///< last measured non-concurrency [1e-4 rad]
  int16_t scale_e4_ = 10000;  ///< the core's last propulsion scale [1e-4]
  uint32_t tick_count_ = 0;
  uint8_t failsafe_phase_ = 0;      ///< tick_count_ % kFailsafeEveryTicks
  uint8_t failsafe_slot_ = 0;       ///< (tick_count_ / kFailsafeEveryTicks) % 4
  uint8_t residual_phase_ = 0;      ///< tick_count_ % kResidualEveryTicks
  bool residual_due_ = false;       ///< a measurement waits for a tick with room (kResidualSlackUs)
  uint8_t housekeeping_phase_ = 0;  ///< tick_count_ % housekeeping_every
  uint8_t housekeeping_slot_ = 0;   ///< (tick_count_ / housekeeping_every) % 8
  uint16_t overruns_ = 0;
  uint16_t tick_us_last_ = 0;
  uint16_t tick_us_max_ = 0;
  uint16_t core_us_last_ = 0;
  uint16_t bus_late_ = 0;
};

}  // namespace fw
}  // namespace htetro
