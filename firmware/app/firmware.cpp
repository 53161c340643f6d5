#include "app/firmware.hpp"

#include "drivers/units.hpp"
#include "hal/probe.hpp"

namespace htetro {
namespace fw {

Firmware::Firmware(const hal::Hal& hal, AbsoluteEncoder& encoder)
    : hal_(hal),
      encoder_(encoder),
      line0_(*hal.motor_line[0], *hal.clock),
      line1_(*hal.motor_line[1], *hal.clock),
      bus_(line0_, line1_),
      cal_(identity_calibration()),
      direct_(zero_wheels()),
      output_(zero_wheels()) {
  cfg_.lock = default_lock_table();
}

void Firmware::apply_bus_config() {
  bus_.configure(cfg_.bus);
  for (uint8_t i = 0; i < 4; ++i) bus_.send_serial_timeout(i);
}

void Firmware::begin() {
  if (hal_.system->reset_by_watchdog()) latch(kFaultWatchdogReset);
  cal_ok_ = load_calibration(*hal_.storage, &cal_) == CalStatus::Ok;
  if (!cal_ok_) {
    cal_ = identity_calibration();
    latch(kFaultCalibration);
  }
  controller_.set_params(RobotParams<float>());
  load_params();
  lock_.reset(HTETRO_FW_BOOT_MAGNETS & hal::kLockPointMask);
  hal_.magnets->set_mask(lock_.magnets());
  debouncer_.reset(cfg_.safety.debounce_ms, hal_.switches->read_closed_mask());
  controller_.set_shape(active_shape_);
  apply_bus_config();
  for (uint8_t i = 0; i < 4; ++i) bus_.send_speeds(i, 0, 0);
  last_command_us_ = hal_.clock->micros();
  hal_.system->arm_watchdog();
}

void Firmware::poll() {
  hal_.system->kick_watchdog();
  sample_switches(hal_.clock->micros());
  bus_.poll();
  const uint8_t n = hal_.ticks->take_ticks();
  if (n > 0) {
    run_tick(n);
    bus_.poll();
  }
}

void Firmware::sample_switches(uint32_t now_us) {
  debouncer_.update(static_cast<uint8_t>(hal_.switches->read_closed_mask() & hal::kLockPointMask), now_us);
}

void Firmware::note_command() { last_command_us_ = hal_.clock->micros(); }

void Firmware::read_encoders() {
  const float to_rad = 2.0f * sm::pi<float>() / static_cast<float>(encoder_.counts_per_turn());
  for (uint8_t i = 0; i < 4; ++i) {
    uint16_t c = 0;
    if (encoder_.read(i, &c) == EncoderStatus::Ok) {
      beta_raw_[i] = c;
      beta_[i] = apply_calibration(cal_.module[i], static_cast<float>(c) * to_rad);
    } else {
      encoder_fault_modules_ |= static_cast<uint8_t>(1u << i);
      latch(kFaultEncoder);
    }
  }
}

void Firmware::send_outputs() {
  const float cpr = cfg_.motor.counts_per_wheel_rev();
  for (uint8_t i = 0; i < 4; ++i) {
    const uint8_t bit = static_cast<uint8_t>(1u << i);
    const float l = (cfg_.motor.invert_left_mask & bit) ? -output_.left[i] : output_.left[i];
    const float r = (cfg_.motor.invert_right_mask & bit) ? -output_.right[i] : output_.right[i];
    if (!bus_.send_speeds(i, rad_s_to_qpps(l, cpr), rad_s_to_qpps(r, cpr))) {
      bus_fault_modules_ |= bit;
      latch(kFaultMotorBus);
    }
  }
  if (tick_count_ % kFailsafeEveryTicks == 0) {
    failsafe_pending_ |= static_cast<uint8_t>(1u << ((tick_count_ / kFailsafeEveryTicks) % 4));
  }
  for (uint8_t i = 0; i < 4; ++i) {
    const uint8_t bit = static_cast<uint8_t>(1u << i);
    if ((failsafe_pending_ & bit) && bus_.send_serial_timeout(i)) failsafe_pending_ &= static_cast<uint8_t>(~bit);
  }
  for (uint8_t i = 0; i < 4; ++i) bus_.request_encoders(i);
  const uint8_t every = cfg_.bus.housekeeping_every ? cfg_.bus.housekeeping_every : 1;
  if (tick_count_ % every == 0) {
    const uint8_t k = static_cast<uint8_t>((tick_count_ / every) % 8);
    if (k & 1) {
      bus_.request_battery(static_cast<uint8_t>(k >> 1));
    } else {
      bus_.request_status(static_cast<uint8_t>(k >> 1));
    }
  }
}

void Firmware::run_tick(uint8_t ticks) {
  probe(kLoopBegin);
  const uint32_t t0 = hal_.clock->micros();
  tick_start_us_ = t0;
  if (ticks > 1) overruns_ = static_cast<uint16_t>(overruns_ + ticks - 1);
  const uint32_t period_us = hal_.ticks->period_us();
  const float dt = static_cast<float>(period_us) * 1e-6f * static_cast<float>(ticks > 5 ? 5 : ticks);
  ++tick_count_;

  // 0. outcomes of the previous tick's transactions.
  if (!bus_.idle()) ++bus_late_;
  const uint8_t failed = bus_.take_failed_modules();
  if (failed) {
    bus_fault_modules_ |= failed;
    latch(kFaultMotorBus);
  }
  if (bus_.driver_error_modules()) latch(kFaultMotorDriver);
  if (!cal_ok_) latch(kFaultCalibration);

  // 1. steering encoders.
  read_encoders();

  // 2. shape lock, on a fresh switch sample (the encoder reads took time).
  sample_switches(hal_.clock->micros());
  const LockEvent ev = lock_.update(debouncer_.stable(), t0, cfg_.lock,
                                    static_cast<uint32_t>(cfg_.safety.lock_timeout_ms) * 1000u,
                                    debouncer_.take_opened());
  if (ev == LockEvent::Lost) latch(kFaultMorphology);
  if (ev == LockEvent::Timeout) latch(kFaultLockTimeout);
  hal_.magnets->set_mask(lock_.magnets());

  // 3. command watchdog: stop-by in its last stop window (wheels at zero at
  // the timeout), then the latched fault.
  const uint32_t timeout_us = static_cast<uint32_t>(cfg_.safety.command_timeout_ms) * 1000u;
  const uint32_t window_us = static_cast<uint32_t>(cfg_.safety.command_stop_window_ms) * 1000u;
  const uint32_t silent_us = t0 - last_command_us_;
  if (mode_ != DriveMode::Idle && silent_us > timeout_us) latch(kFaultCommandTimeout);
  const bool stop_by = mode_ != DriveMode::Idle && (faults_ & kFaultCommandTimeout) == 0 &&
                       silent_us + window_us >= timeout_us;
  if (mode_ == DriveMode::ClosedLoop && !lock_.locked_in(active_shape_)) {
    stop_now_ = true;  // lock released or lost under closed loop
    mode_ = DriveMode::Idle;
  }

  // 4. the core, or direct drive.
  WheelSet target = zero_wheels();
  const bool hard = (faults_ & kHardStopFaults) != 0;
  // Idle with wheels still turning (clear_faults() mid-ramp): keep the ramp.
  const bool ramp = (faults_ & kFaultCommandTimeout) != 0 || mode_ == DriveMode::Idle;
  if (mode_ == DriveMode::ClosedLoop && !hard) {
    const BodyTwist<float> cmd = ramp ? BodyTwist<float>{0.0f, 0.0f, 0.0f} : twist_;
    // The non-concurrency figure costs about a third of the core's time on
    // the ATmega2560 (simavr: ~42,000 of ~130,000 cycles): measure it on one
    // tick in kResidualEveryTicks and keep the last value for telemetry.
    const bool measure = tick_count_ % kResidualEveryTicks == 0;
    controller_.set_measure_concurrency(measure);
    probe(kCoreBegin);
    const uint32_t c0 = hal_.clock->micros();
    const ModuleCommand<float> out = controller_.step(cmd, beta_, dt);
    core_us_last_ = static_cast<uint16_t>(hal_.clock->micros() - c0);
    probe(kCoreEnd);
    bool finite = true;
    for (uint8_t i = 0; i < 4; ++i) {
      target.left[i] = out.wheels.left[i];
      target.right[i] = out.wheels.right[i];
      finite = finite && sm::is_finite(target.left[i]) && sm::is_finite(target.right[i]);
    }
    if (measure) residual_rad_ = out.transient.commanded.residual_rad;
    transient_mode_ = static_cast<uint8_t>(out.transient.mode);
    for (uint8_t i = 0; i < 4; ++i) {
      beta_d_[i] = out.target[i].beta_d;
      beta_dot_[i] = out.transient.beta_dot[i];
    }
    propulsion_scale_ = out.wheels.propulsion_scale;
    if (!finite) {
      latch(kFaultController);
      target = zero_wheels();
    }
  } else if (mode_ == DriveMode::Direct) {
    target = direct_;
  }

  // 5. supervisor.
  const bool hard_now = (faults_ & kHardStopFaults) != 0 || stop_now_;
  const RobotParams<float>& p = controller_.params();
  const OutputLimits lim = {p.wheel_rate_max, cfg_.safety.wheel_accel_max, cfg_.safety.watchdog_ramp};
  const OutputMode om = hard_now ? OutputMode::HardStop : (ramp ? OutputMode::Ramp : OutputMode::Track);
  if (stop_by && !hard_now) {
    const float remaining = silent_us >= timeout_us ? 0.0f : static_cast<float>(timeout_us - silent_us) * 1e-6f;
    // The deadline is the first tick at or after the timeout: one tick of
    // margin so the zero is sent on the tick before it.
    output_ = stop_by_deadline(output_, remaining - dt, dt);
  } else {
    output_ = limit_outputs(output_, target, om, lim, dt);
  }
  stop_now_ = false;
  if (hard_now || (ramp && all_zero(output_))) {
    mode_ = DriveMode::Idle;
    twist_ = {0.0f, 0.0f, 0.0f};
    direct_ = zero_wheels();
  }

  // 6. bus requests for this tick.
  send_outputs();
  bus_.poll();

  const uint32_t elapsed = hal_.clock->micros() - t0;
  tick_us_last_ = static_cast<uint16_t>(elapsed > 0xFFFFu ? 0xFFFFu : elapsed);
  if (tick_us_last_ > tick_us_max_) tick_us_max_ = tick_us_last_;
  if (elapsed > period_us) ++overruns_;
  probe(kLoopEnd);
}

}  // namespace fw
}  // namespace htetro
