// Firmware: get_param / set_param. Ids and ranges come from the link's
// parameter table (htetro/link/param_table.hpp), the project's only one:
// set_param runs link::check_param_value, then stores. Changes only at rest.
#include "app/firmware.hpp"
#include "htetro/link/param_binding.hpp"

namespace htetro {
namespace fw {

CmdResult Firmware::get_param(ParamId id, float* v) const {
  const uint8_t k = static_cast<uint8_t>(id);
  link::ParamInfo info;
  if (!link::param_info(k, &info)) return CmdResult::InvalidArgument;
  if (link::read_robot_param(controller_.params(), k, v)) return CmdResult::Ok;
  const uint8_t lm = static_cast<uint8_t>(ParamId::LockMagnets);
  const uint8_t ls = static_cast<uint8_t>(ParamId::LockSwitches);
  if (k >= ls) {
    *v = cfg_.lock.shape[k - ls].switches;
    return CmdResult::Ok;
  }
  if (k >= lm) {
    *v = cfg_.lock.shape[k - lm].magnets;
    return CmdResult::Ok;
  }
  switch (id) {
    case ParamId::WatchdogTimeout: *v = static_cast<float>(cfg_.safety.command_timeout_ms) * 1e-3f; break;
    case ParamId::CountsPerMotorRev: *v = cfg_.motor.counts_per_motor_rev; break;
    case ParamId::GearRatio: *v = cfg_.motor.gear_ratio; break;
    case ParamId::InvertLeftMask: *v = cfg_.motor.invert_left_mask; break;
    case ParamId::InvertRightMask: *v = cfg_.motor.invert_right_mask; break;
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
  const uint8_t k = static_cast<uint8_t>(id);
  if (link::check_param_value(k, v) != link::Error::Ok) return CmdResult::InvalidArgument;
  if (!at_rest()) return CmdResult::RefusedMoving;
  RobotParams<float> p = controller_.params();
  if (link::write_robot_param(&p, k, v) == link::Error::Ok) {
    controller_.set_params(p);
    return CmdResult::Ok;
  }
  const uint8_t lm = static_cast<uint8_t>(ParamId::LockMagnets);
  const uint8_t ls = static_cast<uint8_t>(ParamId::LockSwitches);
  if (k >= lm) {
    // A shape's switch mask must watch every hinge (one switch or more in
    // each block's group), else the lock confirms and never reports Lost.
    if (k >= ls && !switches_watch_every_hinge(static_cast<uint8_t>(v))) return CmdResult::InvalidArgument;
    LockEntry& e = cfg_.lock.shape[k >= ls ? k - ls : k - lm];
    (k >= ls ? e.switches : e.magnets) = static_cast<uint8_t>(v);
    return CmdResult::Ok;
  }
  switch (id) {
    case ParamId::WatchdogTimeout: cfg_.safety.command_timeout_ms = static_cast<uint16_t>(v * 1000.0f + 0.5f); break;
    case ParamId::CountsPerMotorRev: cfg_.motor.counts_per_motor_rev = v; break;
    case ParamId::GearRatio: cfg_.motor.gear_ratio = v; break;
    case ParamId::InvertLeftMask: cfg_.motor.invert_left_mask = static_cast<uint8_t>(v); break;
    case ParamId::InvertRightMask: cfg_.motor.invert_right_mask = static_cast<uint8_t>(v); break;
    case ParamId::WatchdogRamp: cfg_.safety.watchdog_ramp = v; break;
    case ParamId::WheelAccelMax: cfg_.safety.wheel_accel_max = v; break;
    case ParamId::LockTimeoutMs: cfg_.safety.lock_timeout_ms = static_cast<uint16_t>(v); break;
    case ParamId::DebounceMs:
      cfg_.safety.debounce_ms = static_cast<uint8_t>(v);
      debouncer_.reset(cfg_.safety.debounce_ms, debouncer_.stable());
      break;
    case ParamId::SerialTimeoutTenths:
      cfg_.bus.serial_timeout_tenths = static_cast<uint8_t>(v);
      apply_bus_config();
      break;
    default: return CmdResult::InvalidArgument;
  }
  return CmdResult::Ok;
}

}  // namespace fw
}  // namespace htetro
