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

link::RunMode Firmware::link_mode() const {
  if (faults_ & link::fault::kMotionBlocking) return link::RunMode::Faulted;
  if (mode_ == link::RunMode::DirectDrive || mode_ == link::RunMode::Transform) return mode_;
  if (lock_.state() != LockState::Locked || lock_.shape() != active_shape_) return link::RunMode::Unlocked;
  return mode_;  // Idle or Twist
}

// Integers the firmware already holds in the wire's units: stores, no
// conversion (docs/protocol.md, "Telemetry").
void Firmware::telemetry(link::Telemetry* t) const {
  t->time_us = tick_start_us_;
  for (uint8_t i = 0; i < 4; ++i) {
    t->beta_e4[i] = beta_e4_[i];
    t->beta_d_e4[i] = beta_d_e4_[i];
    t->encoder[2 * i] = bus_.encoder(i, 0);  // positive forward: MotorBus undid the inversion
    t->encoder[2 * i + 1] = bus_.encoder(i, 1);
    t->wheel_mrad[2 * i] = output_.left[i];
    t->wheel_mrad[2 * i + 1] = output_.right[i];
  }
  t->switches = debouncer_.stable();
  t->magnets = lock_.magnets();
  t->faults = faults_;
  t->mode = link_mode();
  t->shape = active_shape_;
  uint8_t flags = 0;
  if (lock_.state() == LockState::Locked) flags |= link::flag::kLocked;
  if (bus_fault_modules_ == 0) flags |= link::flag::kMotorPower;
  if (params_defaulted_) flags |= link::flag::kParamsDefaulted;
  t->flags = flags;
  t->overruns = overruns_;
  t->transient = transient_mode_;
  t->residual_e4 = residual_e4_;
  t->scale_e4 = scale_e4_;
  t->bus_refused = bus_.refused();
  t->move =
      static_cast<uint8_t>((mover_.hinge() & 0x3u) | ((static_cast<uint8_t>(mover_.phase()) & 0x7u) << 2));
  // The mover's estimate is a float: quantised here, on frames after a hinge move only.
  t->hinge_deg =
      mover_.phase() == MovePhase::Idle ? link::kNoHinge : link::quantize_hinge(mover_.estimate_rad());
  t->lattice = lock_.locked() ? lattice_state_index_by_compare(lock_.lattice()) : link::kNoLattice;
}

void Firmware::diagnostics(Diagnostics* d) const {
  d->tick_count = tick_count_;
  d->tick_us_last = tick_us_last_;
  d->tick_us_max = tick_us_max_;
  d->core_us_last = core_us_last_;
  d->encoder_fault_modules = encoder_fault_modules_;
  d->bus_fault_modules = bus_fault_modules_;
  d->lock_state = static_cast<uint8_t>(lock_.state());
  d->lock_shape = lock_.shape();
  for (uint8_t i = 0; i < 4; ++i) {
    d->beta_dot[i] = beta_dot_rad_s(beta_dot_[i]);
    d->beta_raw[i] = beta_raw_[i];
    d->battery_dv[i] = bus_.battery_decivolts(i);
    d->driver_status[i] = bus_.status(i);
  }
  d->bus_retries = bus_.retries();
  d->bus_failures = bus_.failures();
  d->bus_late = bus_late_;
  d->stack_unused = hal_.system->stack_unused_bytes();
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
