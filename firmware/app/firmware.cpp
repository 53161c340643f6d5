#include "app/firmware.hpp"

#include "hal/probe.hpp"
#include "htetro/link/telemetry.hpp"

namespace htetro {
namespace fw {

Firmware::Firmware(const hal::Hal& hal, AbsoluteEncoder& encoder)
    : hal_(hal),
      encoder_(encoder),
      line0_(*hal.motor_line[0], *hal.clock),
      line1_(*hal.motor_line[1], *hal.clock),
      bus_(line0_, line1_),
      cal_(identity_calibration()),
      direct_(zero_rates()),
      output_(zero_rates()) {
  cfg_.lock = default_lock_table();
  bus_.set_motor_sense(cfg_.motor);
}

void Firmware::apply_bus_config() {
  bus_.configure(cfg_.bus);
  for (uint8_t i = 0; i < 4; ++i) bus_.send_serial_timeout(i);
}

void Firmware::begin() {
  if (hal_.system->reset_by_watchdog()) latch(link::fault::kWatchdogReset);
  cal_ok_ = load_calibration(*hal_.storage, &cal_) == CalStatus::Ok;
  if (!cal_ok_) {
    cal_ = identity_calibration();
    latch(link::fault::kCalibration);
  }
  controller_.set_params(RobotParams<float>());
  load_params();
  refresh_output_scales();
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
  probe(kBusPollBegin);
  bus_.poll();
  probe(kBusPollEnd);
  const uint8_t n = hal_.ticks->take_ticks();
  if (n > 0) {
    run_tick(n);
    probe(kBusPollBegin);
    bus_.poll();
    probe(kBusPollEnd);
  }
}

void Firmware::sample_switches(uint32_t now_us) {
  debouncer_.update(static_cast<uint8_t>(hal_.switches->read_closed_mask() & hal::kLockPointMask), now_us);
}

void Firmware::note_command() {
  last_command_us_ = hal_.clock->micros();
}

void Firmware::read_encoders() {
  // Integer calibration (no float, no division): the encoder's counts per
  // turn must be a power of two (every supported encoder: AMT20x 4096,
  // AS5048A 16384); another counts per turn reads as an encoder fault.
  const uint8_t bits = calibration_counts_bits(encoder_.counts_per_turn());
  for (uint8_t i = 0; i < 4; ++i) {
    uint16_t c = 0;
    if (bits && encoder_.read(i, &c) == EncoderStatus::Ok) {
      beta_raw_[i] = c;
      const int16_t e4 = apply_calibration_counts(cal_.module[i], c, bits);
      beta_e4_[i] = e4;
      beta_angle_[i] = fixed::angle_from_e4(e4);
    } else {
      encoder_fault_modules_ |= static_cast<uint8_t>(1u << i);
      latch(link::fault::kEncoder);
    }
  }
}

namespace {
/// The tick length [s] for the float hinge mover: `merged` periods of
/// period_us (transform ticks only: no float on the closed-loop tick).
float tick_seconds(uint32_t period_us, uint8_t merged) {
  return static_cast<float>(period_us) * 1e-6f * static_cast<float>(merged);
}

/// a x b rounded to nearest, a, b >= 0 (configuration time: float).
__attribute__((noinline)) int32_t rounded_product(float a, float b) {
  return static_cast<int32_t>(a * b + 0.5f);
}
}  // namespace

void Firmware::refresh_output_scales() {
  qpps_scale_ = qpps_scale(cfg_.motor.counts_per_wheel_rev());
  // mrad/s per period, rounded; the ranges of the table keep them far below 2^31.
  const float mrad_per_period = static_cast<float>(hal_.ticks->period_us()) * 1e-3f;
  // Toward zero: a limit rounded up would let a wheel out above wheel_rate_max.
  limits_one_tick_.rate_max = mrad_toward_zero(controller_.params().wheel_rate_max);
  limits_one_tick_.track_step = rounded_product(cfg_.safety.wheel_accel_max, mrad_per_period);
  limits_one_tick_.ramp_step = rounded_product(cfg_.safety.watchdog_ramp, mrad_per_period);
  // The safety timeouts in us (a 32-bit multiply is a library call on the AVR).
  lock_timeout_us_ = static_cast<uint32_t>(cfg_.safety.lock_timeout_ms) * 1000u;
  command_timeout_us_ = static_cast<uint32_t>(cfg_.safety.command_timeout_ms) * 1000u;
  stop_window_us_ = static_cast<uint32_t>(cfg_.safety.command_stop_window_ms) * 1000u;
}

void Firmware::send_outputs() {
  for (uint8_t i = 0; i < 4; ++i) {
    const uint8_t bit = static_cast<uint8_t>(1u << i);
    if (!bus_.send_speeds(i, mrad_s_to_qpps(output_.left[i], qpps_scale_),
                          mrad_s_to_qpps(output_.right[i], qpps_scale_))) {
      bus_fault_modules_ |= bit;
      latch(link::fault::kMotorComms);
    }
  }
  if (failsafe_phase_ == 0) failsafe_pending_ |= static_cast<uint8_t>(1u << failsafe_slot_);
  for (uint8_t i = 0; i < 4; ++i) {
    const uint8_t bit = static_cast<uint8_t>(1u << i);
    if ((failsafe_pending_ & bit) && bus_.send_serial_timeout(i))
      failsafe_pending_ &= static_cast<uint8_t>(~bit);
  }
  for (uint8_t i = 0; i < 4; ++i) bus_.request_encoders(i);
  if (housekeeping_phase_ == 0) {
    const uint8_t k = housekeeping_slot_;
    if (k & 1) {
      bus_.request_battery(static_cast<uint8_t>(k >> 1));
    } else {
      bus_.request_status(static_cast<uint8_t>(k >> 1));
    }
  }
}

// Counters instead of tick_count_ % n and / n (a 32-bit division is ~600
// cycles on the AVR): after tick t, failsafe_phase_ = t % 10, failsafe_slot_
// = (t / 10) % 4, residual_phase_ = t % 10, housekeeping_phase_ = t % every,
// housekeeping_slot_ = (t / every) % 8 (every = cfg_.bus.housekeeping_every,
// 0 taken as 1; a change of it restarts the phase).
void Firmware::advance_phases() {
  if (++failsafe_phase_ >= kFailsafeEveryTicks) {
    failsafe_phase_ = 0;
    failsafe_slot_ = static_cast<uint8_t>((failsafe_slot_ + 1) & 3);
  }
  if (++residual_phase_ >= kResidualEveryTicks) residual_phase_ = 0;
  const uint8_t every = cfg_.bus.housekeeping_every ? cfg_.bus.housekeeping_every : 1;
  if (++housekeeping_phase_ >= every) {
    housekeeping_phase_ = 0;
    housekeeping_slot_ = static_cast<uint8_t>((housekeeping_slot_ + 1) & 7);
  }
}

void Firmware::run_tick(uint8_t ticks) {
  probe(kLoopBegin);
  const uint32_t t0 = hal_.clock->micros();
  tick_start_us_ = t0;
  if (ticks > 1) overruns_ = static_cast<uint16_t>(overruns_ + ticks - 1);
  const uint32_t period_us = hal_.ticks->period_us();
  const uint8_t merged = ticks > 5 ? 5 : ticks;  ///< periods this tick stands for
  const uint32_t dt_us = merged == 1 ? period_us : period_us * merged;
  ++tick_count_;
  advance_phases();

  // 0. outcomes of the previous tick's transactions.
  if (!bus_.idle()) ++bus_late_;
  const uint8_t failed = bus_.take_failed_modules();
  if (failed) {
    bus_fault_modules_ |= failed;
    latch(link::fault::kMotorComms);
  }
  if (bus_.driver_error_modules()) latch(link::fault::kMotorDriver);
  if (!cal_ok_) latch(link::fault::kCalibration);

  // 1. steering encoders.
  probe(kEncodersBegin);
  read_encoders();
  probe(kEncodersEnd);

  // 2. shape lock, on a fresh switch sample (the encoder reads took time); a
  // hinge move owns the lock and the magnets while it runs.
  sample_switches(hal_.clock->micros());
  const uint8_t opened = debouncer_.take_opened();
  if (mode_ == link::RunMode::Transform) measure_wheel_rates(tick_seconds(period_us, merged));
  const LockEvent ev = mode_ == link::RunMode::Transform
                           ? LockEvent::None
                           : lock_.update(debouncer_.stable(), t0, cfg_.lock, lock_timeout_us_, opened);
  if (ev == LockEvent::Lost) latch(link::fault::kShapeMismatch);
  if (ev == LockEvent::Timeout) latch(link::fault::kLock);
  hal_.magnets->set_mask(lock_.magnets());

  // 3. command watchdog: stop-by in its last stop window (wheels at zero at
  // the timeout), then the latched fault.
  const uint32_t timeout_us = command_timeout_us_;
  const uint32_t window_us = stop_window_us_;
  // The deadline holds whatever the mode: Idle with the wheels still turning
  // (a ClearFaults while driving ends the motion but leaves the gentle ramp)
  // is watched too, so the wheels are at zero by the timeout after the last
  // motion command. Only a commanded motion latches the fault.
  const uint32_t silent_us = t0 - last_command_us_;
  if (mode_ != link::RunMode::Idle && silent_us > timeout_us) latch(link::fault::kWatchdog);
  const bool watched = mode_ != link::RunMode::Idle || !all_zero(output_);
  const bool stop_by =
      watched && (faults_ & link::fault::kWatchdog) == 0 && silent_us + window_us >= timeout_us;
  if (mode_ == link::RunMode::Twist && !lock_.locked_in(active_shape_)) {
    stop_now_ = true;  // lock released or lost under closed loop
    mode_ = link::RunMode::Idle;
  }

  // 4. the core, or direct drive.
  WheelRates target = zero_rates();
  const bool hard = (faults_ & link::fault::kHardStop) != 0;
  // Idle with wheels still turning (clear_faults() mid-ramp): keep the ramp.
  const bool ramp = (faults_ & link::fault::kWatchdog) != 0 || mode_ == link::RunMode::Idle;
  if (mode_ == link::RunMode::Twist && !hard) {
    const BodyTwist<float> cmd = ramp ? BodyTwist<float>{0.0f, 0.0f, 0.0f} : twist_;
    probe(kCoreBegin);
    const uint32_t c0 = hal_.clock->micros();
    CoreOutput out;
    // The supervisor's track step this tick (the core keeps the ICR path's
    // wheel rates within it, so the steering set that reaches the wheels is
    // the commanded one).
    const int32_t track_step =
        merged == 1 ? limits_one_tick_.track_step : limits_one_tick_.track_step * merged;
    controller_.step(cmd, beta_angle_, dt_us, &out, &output_, track_step);
    core_us_last_ = static_cast<uint16_t>(hal_.clock->micros() - c0);
    probe(kCoreEnd);
    probe(static_cast<uint8_t>(kCoreMode + out.transient_mode));
    // The non-concurrency figure (telemetry only; fixed point after a fixed
    // tick, CoreController::measure_residual_e4): due on one tick in
    // kResidualEveryTicks, measured on the first tick from then whose work so
    // far leaves room for it (kResidualSlackUs), outside the core's markers,
    // under its own.
    if (residual_phase_ == 0) residual_due_ = true;
    if (residual_due_ && hal_.clock->micros() - t0 <= kResidualSlackUs) {
      probe(kResidualBegin);
      residual_e4_ = controller_.measure_residual_e4();  // one tick in ten
      probe(kResidualEnd);
      residual_due_ = false;
    }
    // The core's wheel rates in mrad/s (converted at its boundary).
    for (uint8_t i = 0; i < 4; ++i) {
      target.left[i] = out.left_mrad[i];
      target.right[i] = out.right_mrad[i];
    }
    transient_mode_ = out.transient_mode;
    for (uint8_t i = 0; i < 4; ++i) {
      beta_d_e4_[i] = out.beta_d_e4[i];
      beta_dot_[i] = out.beta_dot[i];
    }
    scale_e4_ = out.scale_e4;
    if (!out.finite) {
      latch(link::fault::kController);
      target = zero_rates();
    }
    core_target_ = target;
  } else if (mode_ == link::RunMode::DirectDrive) {
    target = direct_;
  } else if (mode_ == link::RunMode::Transform) {
    if (hard || ramp) {
      abort_move();  // another fault (or the watchdog) ends the move; the wheels stop below
    } else {
      target = rates_from(run_move(tick_seconds(period_us, merged), opened));
    }
  }

  // 5. supervisor.
  probe(kOutputsBegin);
  const bool hard_now = (faults_ & link::fault::kHardStop) != 0 || stop_now_;
  const OutputMode om = hard_now ? OutputMode::HardStop : (ramp ? OutputMode::Ramp : OutputMode::Track);
  if (stop_by && !hard_now) {
    const int32_t remaining_us = silent_us >= timeout_us ? 0 : static_cast<int32_t>(timeout_us - silent_us);
    // The deadline is the first tick at or after the timeout: one tick of
    // margin so the zero is sent on the tick before it.
    output_ = stop_by_deadline(output_, remaining_us - static_cast<int32_t>(dt_us), dt_us);
  } else {
    RateLimits lim = limits_one_tick_;  // for the `merged` periods this tick stands for
    if (merged > 1) {
      lim.track_step *= merged;
      lim.ramp_step *= merged;
    }
    output_ = limit_outputs(output_, target, om, lim);
  }
  stop_now_ = false;
  if (hard_now || (ramp && all_zero(output_))) {
    if (mode_ == link::RunMode::Transform) abort_move();
    mode_ = link::RunMode::Idle;
    twist_ = {0.0f, 0.0f, 0.0f};
    direct_ = zero_rates();
  }

  // 6. bus requests for this tick.
  send_outputs();
  bus_.poll();
  probe(kOutputsEnd);

  const uint32_t elapsed = hal_.clock->micros() - t0;
  tick_us_last_ = static_cast<uint16_t>(elapsed > 0xFFFFu ? 0xFFFFu : elapsed);
  if (tick_us_last_ > tick_us_max_) tick_us_max_ = tick_us_last_;
  if (elapsed > period_us) ++overruns_;
  probe(kLoopEnd);
}

}  // namespace fw
}  // namespace htetro
