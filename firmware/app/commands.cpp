// Firmware: the motion, lock, fault and telemetry commands.
#include "app/firmware.hpp"

namespace htetro {
namespace fw {

CmdResult Firmware::check_motion_allowed() const {
  if (faults_ & kMotionBlockingFaults) return CmdResult::RefusedFaulted;
  return CmdResult::Ok;
}

CmdResult Firmware::set_twist(const BodyTwist<float>& t) {
  if (!sm::is_finite(t.vx) || !sm::is_finite(t.vy) || !sm::is_finite(t.omega)) return CmdResult::InvalidArgument;
  const CmdResult ok = check_motion_allowed();
  if (ok != CmdResult::Ok) return ok;
  if (!cal_ok_) return CmdResult::RefusedCalibration;
  if (!lock_.locked_in(active_shape_)) return CmdResult::RefusedUnlocked;
  if (mode_ != DriveMode::ClosedLoop) controller_.reset();
  twist_ = t;
  mode_ = DriveMode::ClosedLoop;
  note_command();
  return CmdResult::Ok;
}

CmdResult Firmware::set_icr(const IcrForm<float>& f) {
  if (!sm::is_finite(f.gamma) || !sm::is_finite(f.speed) || !sm::is_finite(f.omega)) {
    return CmdResult::InvalidArgument;
  }
  return set_twist(to_twist(f));
}

CmdResult Firmware::stop() {
  mode_ = DriveMode::Idle;
  twist_ = {0.0f, 0.0f, 0.0f};
  direct_ = zero_wheels();
  stop_now_ = true;
  note_command();
  return CmdResult::Ok;
}

CmdResult Firmware::release_lock() {
  if (mode_ == DriveMode::ClosedLoop) stop();
  lock_.release();
  hal_.magnets->set_mask(lock_.magnets());
  return CmdResult::Ok;
}

CmdResult Firmware::confirm_shape(Shape s) {
  if (static_cast<uint8_t>(s) >= kShapeCount) return CmdResult::InvalidArgument;
  if (mode_ == DriveMode::ClosedLoop) return CmdResult::RefusedMoving;
  lock_.confirm(s, hal_.clock->micros());
  hal_.magnets->set_mask(lock_.magnets());
  return CmdResult::Ok;
}

CmdResult Firmware::set_active_shape(Shape s) {
  if (static_cast<uint8_t>(s) >= kShapeCount) return CmdResult::InvalidArgument;
  if (mode_ == DriveMode::ClosedLoop) return CmdResult::RefusedMoving;
  active_shape_ = s;
  controller_.set_shape(s);
  return CmdResult::Ok;
}

CmdResult Firmware::direct_drive(uint8_t module, float left, float right) {
  if (module >= 4 || !sm::is_finite(left) || !sm::is_finite(right)) return CmdResult::InvalidArgument;
  const CmdResult ok = check_motion_allowed();
  if (ok != CmdResult::Ok) return ok;
  const RobotParams<float>& p = controller_.params();
  const float w = p.wheel_rate_max;
  left = sm::clamp(left, -w, w);
  right = sm::clamp(right, -w, w);
  // Steering-rate limit: on the spot, beta_dot = r_w (w_R - w_L) / (2 d).
  limit_differential(&left, &right, 2.0f * p.wheel_to_centre * p.steer_rate_max / p.wheel_radius);
  if (mode_ != DriveMode::Direct) direct_ = zero_wheels();
  direct_.left[module] = left;
  direct_.right[module] = right;
  mode_ = DriveMode::Direct;
  note_command();
  return CmdResult::Ok;
}

CmdResult Firmware::clear_faults() {
  // Not a motion command: it does not feed the command watchdog, and it ends
  // any motion in progress (e.g. the watchdog ramp) so the stale twist or
  // direct-drive rates are never resumed; run_tick() keeps ramping down.
  if (!at_rest()) {
    mode_ = DriveMode::Idle;
    twist_ = {0.0f, 0.0f, 0.0f};
    direct_ = zero_wheels();
  }
  faults_ = 0;
  encoder_fault_modules_ = 0;
  bus_fault_modules_ = 0;
  bus_.reset_offline();
  failsafe_pending_ = 0x0F;  // units powered or reset since boot: cmd 14 again, next tick
  if (!cal_ok_) latch(kFaultCalibration);
  return CmdResult::Ok;
}

void Firmware::telemetry(Telemetry* t) const {
  t->tick_count = tick_count_;
  t->tick_start_us = tick_start_us_;
  t->transient_mode = transient_mode_;
  t->overruns = overruns_;
  t->tick_us_last = tick_us_last_;
  t->tick_us_max = tick_us_max_;
  t->core_us_last = core_us_last_;
  t->faults = faults_;
  t->params_defaulted = params_defaulted_;
  t->encoder_fault_modules = encoder_fault_modules_;
  t->bus_fault_modules = bus_fault_modules_;
  t->mode = mode_;
  t->lock_state = static_cast<uint8_t>(lock_.state());
  t->lock_shape = lock_.shape();
  t->active_shape = active_shape_;
  t->switches = debouncer_.stable();
  t->magnets = lock_.magnets();
  for (uint8_t i = 0; i < 4; ++i) {
    t->beta[i] = beta_[i];
    t->beta_d[i] = beta_d_[i];
    t->beta_dot[i] = beta_dot_[i];
    t->beta_raw[i] = beta_raw_[i];
    t->wheel_left[i] = output_.left[i];
    t->wheel_right[i] = output_.right[i];
    t->wheel_count_left[i] = bus_.encoder(i, 0);
    t->wheel_count_right[i] = bus_.encoder(i, 1);
    t->battery_dv[i] = bus_.battery_decivolts(i);
    t->driver_status[i] = bus_.status(i);
  }
  t->residual_rad = residual_rad_;
  t->propulsion_scale = propulsion_scale_;
  t->bus_retries = bus_.retries();
  t->bus_failures = bus_.failures();
  t->bus_late = bus_late_;
  t->bus_refused = bus_.refused();
  t->stack_unused = hal_.system->stack_unused_bytes();
}

CmdResult Firmware::get_calibration(uint8_t module, ModuleCalibration* out) const {
  if (module >= 4) return CmdResult::InvalidArgument;
  *out = cal_.module[module];
  return CmdResult::Ok;
}

CmdResult Firmware::set_calibration(uint8_t module, const ModuleCalibration& c) {
  if (module >= 4) return CmdResult::InvalidArgument;
  if (!at_rest()) return CmdResult::RefusedMoving;
  cal_.module[module] = c;
  cal_ok_ = true;
  return CmdResult::Ok;
}

CmdResult Firmware::store_calibration() {
  if (!at_rest()) return CmdResult::RefusedMoving;
  const CalStatus st = fw::store_calibration(*hal_.storage, cal_);
  return st == CalStatus::Ok ? CmdResult::Ok : CmdResult::StorageError;
}

}  // namespace fw
}  // namespace htetro
