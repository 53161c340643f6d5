// Firmware: the motion, lock, fault and telemetry commands.
#include "app/firmware.hpp"
#include "htetro/link/telemetry.hpp"
#include "htetro/transform_plan.hpp"

namespace htetro {
namespace fw {

link::Error Firmware::check_motion_allowed() const {
  if (faults_ & link::fault::kMotionBlocking) return link::Error::FaultLatched;
  return link::Error::Ok;
}

link::Error Firmware::set_twist(const BodyTwist<float>& t) {
  if (!sm::is_finite(t.vx) || !sm::is_finite(t.vy) || !sm::is_finite(t.omega)) return link::Error::OutOfRange;
  const link::Error ok = check_motion_allowed();
  if (ok != link::Error::Ok) return ok;
  if (!cal_ok_) return link::Error::FaultLatched;
  if (!lock_.locked_in(active_shape_)) return link::Error::WrongState;
  if (mode_ != link::RunMode::Twist) controller_.reset();
  twist_ = t;
  mode_ = link::RunMode::Twist;
  note_command();
  return link::Error::Ok;
}

link::Error Firmware::set_icr(const IcrForm<float>& f) {
  if (!sm::is_finite(f.gamma) || !sm::is_finite(f.speed) || !sm::is_finite(f.omega)) {
    return link::Error::OutOfRange;
  }
  return set_twist(to_twist(f));
}

link::Error Firmware::stop() {
  if (mode_ == link::RunMode::Transform) abort_move();
  mode_ = link::RunMode::Idle;
  twist_ = {0.0f, 0.0f, 0.0f};
  direct_ = zero_rates();
  stop_now_ = true;
  note_command();
  return link::Error::Ok;
}

link::Error Firmware::release_lock() {
  // Only at rest: releasing the magnets under turning wheels would let the
  // body fold (docs/protocol.md, state table).
  if (!at_rest()) return link::Error::WrongState;
  lock_.release();
  hal_.magnets->set_mask(lock_.magnets());
  return link::Error::Ok;
}

link::Error Firmware::confirm_shape(Shape s) {
  if (static_cast<uint8_t>(s) >= kShapeCount) return link::Error::OutOfRange;
  if (!at_rest()) return link::Error::WrongState;
  lock_.confirm(s, hal_.clock->micros());
  hal_.magnets->set_mask(lock_.magnets());
  return link::Error::Ok;
}

link::Error Firmware::set_active_shape(Shape s) {
  if (static_cast<uint8_t>(s) >= kShapeCount) return link::Error::OutOfRange;
  if (!at_rest()) return link::Error::WrongState;
  active_shape_ = s;
  controller_.set_shape(s);
  return link::Error::Ok;
}

link::Error Firmware::direct_drive(uint8_t module, float left, float right) {
  if (module >= 4 || !sm::is_finite(left) || !sm::is_finite(right)) return link::Error::OutOfRange;
  const link::Error ok = check_motion_allowed();
  if (ok != link::Error::Ok) return ok;
  if (mode_ == link::RunMode::Transform || mode_ == link::RunMode::Twist) return link::Error::WrongState;
  const RobotParams<float>& p = controller_.params();
  // Unlocked (magnets off), the body could fold under the wheels: refused,
  // unless manual mode was asked for (manual_wheel_rate > 0), which caps
  // every wheel at that rate.
  const bool locked = lock_.locked_in(active_shape_);
  if (!locked && !(cfg_.safety.manual_wheel_rate > 0.0f)) return link::Error::WrongState;
  const float w = locked ? p.wheel_rate_max : sm::min(p.wheel_rate_max, cfg_.safety.manual_wheel_rate);
  left = sm::clamp(left, -w, w);
  right = sm::clamp(right, -w, w);
  // Steering-rate limit: on the spot, beta_dot = r_w (w_R - w_L) / (2 d).
  limit_differential(&left, &right, 2.0f * p.wheel_to_centre * p.steer_rate_max / p.wheel_radius);
  if (mode_ != link::RunMode::DirectDrive) direct_ = zero_rates();
  direct_.left[module] = mrad_toward_zero(left);  // toward zero: the caps above hold
  direct_.right[module] = mrad_toward_zero(right);
  mode_ = link::RunMode::DirectDrive;
  note_command();
  return link::Error::Ok;
}

link::Error Firmware::clear_faults() {
  // Not a motion command: it does not feed the command watchdog, and it ends
  // any motion in progress (e.g. the watchdog ramp) so the stale twist or
  // direct-drive rates are never resumed; run_tick() keeps ramping down.
  if (!at_rest()) {
    mode_ = link::RunMode::Idle;
    twist_ = {0.0f, 0.0f, 0.0f};
    direct_ = zero_rates();
  }
  faults_ = 0;
  encoder_fault_modules_ = 0;
  bus_fault_modules_ = 0;
  bus_.reset_offline();
  failsafe_pending_ = 0x0F;  // units powered or reset since boot: cmd 14 again, next tick
  if (!cal_ok_) latch(link::fault::kCalibration);
  return link::Error::Ok;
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
    t->wheel_left_mrad[i] = output_.left[i];
    t->wheel_right_mrad[i] = output_.right[i];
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
  t->move_phase = static_cast<uint8_t>(mover_.phase());
  t->move_hinge = mover_.hinge();
  t->hinge_estimate =
      mover_.phase() == MovePhase::Idle ? link::float_from_bits(0x7FC00000u) : mover_.estimate_rad();
  t->lattice = lock_.locked() ? lattice_state_index(lock_.lattice()) : link::kNoLattice;
}

bool Firmware::set_telemetry_hz(uint8_t hz) {
  if (hz != 50 && hz != 25 && hz != 10) return false;
  cfg_.link.telemetry_hz = hz;
  return true;
}

link::Error Firmware::get_calibration(uint8_t module, ModuleCalibration* out) const {
  if (module >= 4) return link::Error::OutOfRange;
  *out = cal_.module[module];
  return link::Error::Ok;
}

link::Error Firmware::set_calibration(uint8_t module, const ModuleCalibration& c) {
  if (module >= 4) return link::Error::OutOfRange;
  if (!at_rest()) return link::Error::WrongState;
  cal_.module[module] = c;
  cal_ok_ = true;
  return link::Error::Ok;
}

link::Error Firmware::store_calibration() {
  if (!at_rest()) return link::Error::WrongState;
  const CalStatus st = fw::store_calibration(*hal_.storage, cal_);
  return st == CalStatus::Ok ? link::Error::Ok : link::Error::Internal;
}

}  // namespace fw
}  // namespace htetro
