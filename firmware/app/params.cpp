// Firmware: get_param / set_param. Every value is range-checked; the limits
// cannot exceed the hard caps of app/config.hpp. Changes only at rest.
#include "app/firmware.hpp"

namespace htetro {
namespace fw {

namespace {

struct Range {
  float lo;
  float hi;
};

bool in(float v, Range r) { return sm::is_finite(v) && v >= r.lo && v <= r.hi; }

bool is_mask(float v) { return in(v, {0.0f, 127.0f}) && static_cast<float>(static_cast<uint8_t>(v)) == v; }

}  // namespace

CmdResult Firmware::get_param(ParamId id, float* v) const {
  const RobotParams<float>& p = controller_.params();
  const uint8_t k = static_cast<uint8_t>(id);
  if (k >= static_cast<uint8_t>(ParamId::LockMagnets) && k < static_cast<uint8_t>(ParamId::LockMagnets) + kShapeCount) {
    *v = cfg_.lock.shape[k - static_cast<uint8_t>(ParamId::LockMagnets)].magnets;
    return CmdResult::Ok;
  }
  if (k >= static_cast<uint8_t>(ParamId::LockSwitches) && k < static_cast<uint8_t>(ParamId::LockSwitches) + kShapeCount) {
    *v = cfg_.lock.shape[k - static_cast<uint8_t>(ParamId::LockSwitches)].switches;
    return CmdResult::Ok;
  }
  switch (id) {
    case ParamId::BlockSide: *v = p.block_side; break;
    case ParamId::WheelRadius: *v = p.wheel_radius; break;
    case ParamId::WheelToCentre: *v = p.wheel_to_centre; break;
    case ParamId::WheelRateMax: *v = p.wheel_rate_max; break;
    case ParamId::SteerRateMax: *v = p.steer_rate_max; break;
    case ParamId::SteerKp: *v = p.steer_kp; break;
    case ParamId::SteerKi: *v = p.steer_ki; break;
    case ParamId::SteerKd: *v = p.steer_kd; break;
    case ParamId::SteerIntegralMax: *v = p.steer_integral_max; break;
    case ParamId::ParallelTolerance: *v = p.parallel_tolerance; break;
    case ParamId::SpeedEpsilon: *v = p.speed_epsilon; break;
    case ParamId::CountsPerMotorRev: *v = cfg_.motor.counts_per_motor_rev; break;
    case ParamId::GearRatio: *v = cfg_.motor.gear_ratio; break;
    case ParamId::InvertLeftMask: *v = cfg_.motor.invert_left_mask; break;
    case ParamId::InvertRightMask: *v = cfg_.motor.invert_right_mask; break;
    case ParamId::CommandTimeoutMs: *v = cfg_.safety.command_timeout_ms; break;
    case ParamId::WatchdogRamp: *v = cfg_.safety.watchdog_ramp; break;
    case ParamId::WheelAccelMax: *v = cfg_.safety.wheel_accel_max; break;
    case ParamId::LockTimeoutMs: *v = cfg_.safety.lock_timeout_ms; break;
    case ParamId::DebounceMs: *v = cfg_.safety.debounce_ms; break;
    case ParamId::SerialTimeoutTenths: *v = cfg_.bus.serial_timeout_tenths; break;
    default: return CmdResult::InvalidArgument;
  }
  return CmdResult::Ok;
}

CmdResult Firmware::set_param(ParamId id, float v) {
  if (!at_rest()) return CmdResult::RefusedMoving;
  RobotParams<float> p = controller_.params();
  const uint8_t k = static_cast<uint8_t>(id);
  const uint8_t lm = static_cast<uint8_t>(ParamId::LockMagnets);
  const uint8_t ls = static_cast<uint8_t>(ParamId::LockSwitches);
  if ((k >= lm && k < lm + kShapeCount) || (k >= ls && k < ls + kShapeCount)) {
    if (!is_mask(v)) return CmdResult::InvalidArgument;
    LockEntry& e = cfg_.lock.shape[k >= ls ? k - ls : k - lm];
    (k >= ls ? e.switches : e.magnets) = static_cast<uint8_t>(v);
    return CmdResult::Ok;
  }
  bool robot = true;
  bool ok = true;
  switch (id) {
    case ParamId::BlockSide: ok = in(v, {0.05f, 2.0f}); p.block_side = v; break;
    case ParamId::WheelRadius: ok = in(v, {0.005f, 0.5f}); p.wheel_radius = v; break;
    case ParamId::WheelToCentre: ok = in(v, {0.005f, 0.5f}); p.wheel_to_centre = v; break;
    case ParamId::WheelRateMax: ok = in(v, {0.1f, kHardWheelRateMax}); p.wheel_rate_max = v; break;
    case ParamId::SteerRateMax: ok = in(v, {0.05f, kHardSteerRateMax}); p.steer_rate_max = v; break;
    case ParamId::SteerKp: ok = in(v, {0.0f, 100.0f}); p.steer_kp = v; break;
    case ParamId::SteerKi: ok = in(v, {0.0f, 100.0f}); p.steer_ki = v; break;
    case ParamId::SteerKd: ok = in(v, {0.0f, 10.0f}); p.steer_kd = v; break;
    case ParamId::SteerIntegralMax: ok = in(v, {0.0f, 10.0f}); p.steer_integral_max = v; break;
    case ParamId::ParallelTolerance: ok = in(v, {0.0f, 0.5f}); p.parallel_tolerance = v; break;
    case ParamId::SpeedEpsilon: ok = in(v, {0.0f, 0.1f}); p.speed_epsilon = v; break;
    default: robot = false; break;
  }
  if (robot) {
    if (!ok) return CmdResult::InvalidArgument;
    controller_.set_params(p);
    return CmdResult::Ok;
  }
  switch (id) {
    case ParamId::CountsPerMotorRev:
      if (!in(v, {1.0f, 1e6f})) return CmdResult::InvalidArgument;
      cfg_.motor.counts_per_motor_rev = v;
      break;
    case ParamId::GearRatio:
      if (!in(v, {0.01f, 1e4f})) return CmdResult::InvalidArgument;
      cfg_.motor.gear_ratio = v;
      break;
    case ParamId::InvertLeftMask:
    case ParamId::InvertRightMask:
      if (!is_mask(v) || v > 15.0f) return CmdResult::InvalidArgument;
      (id == ParamId::InvertLeftMask ? cfg_.motor.invert_left_mask : cfg_.motor.invert_right_mask) =
          static_cast<uint8_t>(v);
      break;
    case ParamId::CommandTimeoutMs:
      if (!in(v, {20.0f, 1000.0f})) return CmdResult::InvalidArgument;
      cfg_.safety.command_timeout_ms = static_cast<uint16_t>(v);
      break;
    case ParamId::WatchdogRamp:
      if (!in(v, {1.0f, 1000.0f})) return CmdResult::InvalidArgument;
      cfg_.safety.watchdog_ramp = v;
      break;
    case ParamId::WheelAccelMax:
      if (!in(v, {1.0f, 10000.0f})) return CmdResult::InvalidArgument;
      cfg_.safety.wheel_accel_max = v;
      break;
    case ParamId::LockTimeoutMs:
      if (!in(v, {20.0f, 60000.0f})) return CmdResult::InvalidArgument;
      cfg_.safety.lock_timeout_ms = static_cast<uint16_t>(v);
      break;
    case ParamId::DebounceMs:
      if (!in(v, {1.0f, 100.0f})) return CmdResult::InvalidArgument;
      cfg_.safety.debounce_ms = static_cast<uint8_t>(v);
      debouncer_.reset(cfg_.safety.debounce_ms, debouncer_.stable());
      break;
    case ParamId::SerialTimeoutTenths:
      if (!in(v, {1.0f, 50.0f})) return CmdResult::InvalidArgument;
      cfg_.bus.serial_timeout_tenths = static_cast<uint8_t>(v);
      apply_bus_config();
      break;
    default:
      return CmdResult::InvalidArgument;
  }
  return CmdResult::Ok;
}

}  // namespace fw
}  // namespace htetro
