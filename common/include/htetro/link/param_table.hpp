// The parameter table of Get/SetParam: id, name, unit, range and default.
// The project's one list of parameter ids and limits: the firmware's
// CommandInterface::get_param/set_param take these ids (fw::ParamId is this
// enum) and check values with check_param_value() below.
//
// Written as switch statements rather than an array so that, on the AVR, the
// limits are immediates in flash (0 bytes of .data, checked by the ctest
// link_avr_footprint) and the name strings are only linked (into SRAM) by a
// build that calls param_name()/param_unit() - the host does, the firmware
// need not. Defaults equal RobotParams<float>{} (tests check this).
#pragma once

#include <stdint.h>
#include <string.h>

#include "htetro/link/bytes.hpp"
#include "htetro/link/protocol.hpp"
#include "htetro/shape.hpp"

namespace htetro {
namespace link {

enum class ParamId : uint8_t {
  // --- the core's RobotParams (param_binding.hpp) ---
  BlockSide = 0,          ///< RobotParams::block_side, read-only
  WheelRadius = 1,        ///< RobotParams::wheel_radius, read-only
  WheelToCentre = 2,      ///< RobotParams::wheel_to_centre, read-only
  WheelRateMax = 3,       ///< RobotParams::wheel_rate_max (hard cap 30 rad/s)
  SteerRateMax = 4,       ///< RobotParams::steer_rate_max (hard cap 6 rad/s)
  RadiusMax = 5,          ///< RobotParams::radius_max
  KTheta = 6,             ///< RobotParams::k_theta
  YawRateMax = 7,         ///< RobotParams::yaw_rate_max
  SteerKp = 8,            ///< RobotParams::steer_kp
  SteerKi = 9,            ///< RobotParams::steer_ki
  SteerKd = 10,           ///< RobotParams::steer_kd
  SteerIntegralMax = 11,  ///< RobotParams::steer_integral_max
  ParallelTolerance = 12, ///< RobotParams::parallel_tolerance
  SpeedEpsilon = 13,      ///< RobotParams::speed_epsilon
  WatchdogTimeout = 14,   ///< firmware command watchdog [s] (SafetyConfig::command_timeout_ms)
  SteerSettle = 15,       ///< RobotParams::steer_settle
  // --- firmware: motors (MotorConfig) ---
  CountsPerMotorRev = 16, ///< quadrature counts per motor revolution
  GearRatio = 17,         ///< motor revolutions per wheel revolution
  InvertLeftMask = 18,    ///< bit i: module i's left motor runs backwards (integer 0..15)
  InvertRightMask = 19,   ///< same for the right motors
  // --- firmware: safety, bus (SafetyConfig, BusConfig) ---
  WatchdogRamp = 25,      ///< wheel deceleration after a watchdog timeout [rad/s^2]
  WheelAccelMax = 26,     ///< wheel-rate slew limit [rad/s^2]
  LockTimeoutMs = 27,     ///< confirm_shape: switches must close within this [ms] (integer)
  DebounceMs = 28,        ///< limit-switch debounce [ms] (integer)
  SerialTimeoutTenths = 29,  ///< RoboClaw cmd 14 failsafe [x 100 ms] (integer)
  // --- firmware: the lock table, + shape index (Shape order I L Z O T S J) ---
  LockMagnets = 32,       ///< 32..38: magnets a shape energises (mask, integer 0..127)
  LockSwitches = 40,      ///< 40..46: switches that must be closed (mask, integer 0..127)
};
/// Ids are below this; not every id below it exists (param_info() says).
constexpr uint8_t kParamIdLimit = 47;
/// Ids 0..kRobotParamIds-1 are the core's RobotParams plus the watchdog.
constexpr uint8_t kRobotParamIds = 16;

/// Hard caps the host cannot raise (the ranges below end there).
constexpr float kHardWheelRateMax = 30.0f;  ///< [rad/s]
constexpr float kHardSteerRateMax = 6.0f;   ///< [rad/s]

struct ParamInfo {
  float min;       ///< smallest accepted value (inclusive)
  float max;       ///< largest accepted value (inclusive)
  float def;       ///< default: RobotParams<float>{} / the firmware's config defaults;
                   ///< lock entries: 0 here, the firmware's default_lock_table() at boot
  bool writable;   ///< false: SetParam answers ReadOnly
  bool integer;    ///< true: the value must be a whole number (masks, milliseconds)
};

namespace detail {
/// Field by field, so the constants are immediates: `*out = {...}` would make
/// a constant object that avr-gcc places in .data (SRAM).
inline bool fill(ParamInfo* out, float min, float max, float def, bool writable, bool integer = false) {
  out->min = min;
  out->max = max;
  out->def = def;
  out->writable = writable;
  out->integer = integer;
  return true;
}
inline bool is_lock_magnets(uint8_t id) { return id >= 32 && id < 32 + kShapeCount; }
inline bool is_lock_switches(uint8_t id) { return id >= 40 && id < 40 + kShapeCount; }
}  // namespace detail

/// The one table of parameter ids and limits, used by the parser (SetParam),
/// the firmware's set_param and the host. false for an unknown id.
inline bool param_info(uint8_t id, ParamInfo* out) {
  if (detail::is_lock_magnets(id) || detail::is_lock_switches(id)) {
    return detail::fill(out, 0.0f, 127.0f, 0.0f, true, true);
  }
  switch (static_cast<ParamId>(id)) {
    case ParamId::BlockSide: return detail::fill(out, 0.05f, 1.0f, 0.25f, false);
    case ParamId::WheelRadius: return detail::fill(out, 0.005f, 0.2f, 0.035f, false);
    case ParamId::WheelToCentre: return detail::fill(out, 0.0f, 0.5f, 0.08f, false);
    case ParamId::WheelRateMax: return detail::fill(out, 0.5f, kHardWheelRateMax, 15.0f, true);
    case ParamId::SteerRateMax: return detail::fill(out, 0.1f, kHardSteerRateMax, 3.0f, true);
    case ParamId::RadiusMax: return detail::fill(out, 1.0f, 1000.0f, 250.0f, true);
    case ParamId::KTheta: return detail::fill(out, 0.0f, 10.0f, 1.5f, true);
    case ParamId::YawRateMax: return detail::fill(out, 0.05f, 5.0f, 1.0f, true);
    case ParamId::SteerKp: return detail::fill(out, 0.0f, 50.0f, 6.0f, true);
    case ParamId::SteerKi: return detail::fill(out, 0.0f, 50.0f, 0.0f, true);
    case ParamId::SteerKd: return detail::fill(out, 0.0f, 5.0f, 0.0f, true);
    case ParamId::SteerIntegralMax: return detail::fill(out, 0.0f, 5.0f, 0.5f, true);
    case ParamId::ParallelTolerance: return detail::fill(out, 0.001f, 0.2f, 0.035f, true);
    case ParamId::SpeedEpsilon: return detail::fill(out, 1e-6f, 0.01f, 1e-4f, true);
    case ParamId::WatchdogTimeout: return detail::fill(out, 0.05f, 2.0f, 0.25f, true);
    case ParamId::SteerSettle: return detail::fill(out, 1e-4f, 0.1f, 0.0025f, true);
    case ParamId::CountsPerMotorRev: return detail::fill(out, 1.0f, 1e6f, 2048.0f, true);
    case ParamId::GearRatio: return detail::fill(out, 0.01f, 1e4f, 30.0f, true);
    case ParamId::InvertLeftMask: return detail::fill(out, 0.0f, 15.0f, 0.0f, true, true);
    case ParamId::InvertRightMask: return detail::fill(out, 0.0f, 15.0f, 15.0f, true, true);
    case ParamId::WatchdogRamp: return detail::fill(out, 1.0f, 1000.0f, 30.0f, true);
    case ParamId::WheelAccelMax: return detail::fill(out, 1.0f, 10000.0f, 150.0f, true);
    case ParamId::LockTimeoutMs: return detail::fill(out, 20.0f, 60000.0f, 2000.0f, true, true);
    case ParamId::DebounceMs: return detail::fill(out, 1.0f, 100.0f, 5.0f, true, true);
    case ParamId::SerialTimeoutTenths: return detail::fill(out, 1.0f, 50.0f, 3.0f, true, true);
    default: break;
  }
  return false;
}

/// snake_case name of parameter id, or nullptr for an unknown id (host side).
/// Lock entries are named lock_magnets_<shape letter> / lock_switches_<letter>.
inline const char* param_name(uint8_t id) {
  static const char* const kLockMagnets[kShapeCount] = {"lock_magnets_I", "lock_magnets_L", "lock_magnets_Z",
                                                        "lock_magnets_O", "lock_magnets_T", "lock_magnets_S",
                                                        "lock_magnets_J"};
  static const char* const kLockSwitches[kShapeCount] = {"lock_switches_I", "lock_switches_L", "lock_switches_Z",
                                                         "lock_switches_O", "lock_switches_T", "lock_switches_S",
                                                         "lock_switches_J"};
  if (detail::is_lock_magnets(id)) return kLockMagnets[id - 32];
  if (detail::is_lock_switches(id)) return kLockSwitches[id - 40];
  switch (static_cast<ParamId>(id)) {
    case ParamId::BlockSide: return "block_side";
    case ParamId::WheelRadius: return "wheel_radius";
    case ParamId::WheelToCentre: return "wheel_to_centre";
    case ParamId::WheelRateMax: return "wheel_rate_max";
    case ParamId::SteerRateMax: return "steer_rate_max";
    case ParamId::RadiusMax: return "radius_max";
    case ParamId::KTheta: return "k_theta";
    case ParamId::YawRateMax: return "yaw_rate_max";
    case ParamId::SteerKp: return "steer_kp";
    case ParamId::SteerKi: return "steer_ki";
    case ParamId::SteerKd: return "steer_kd";
    case ParamId::SteerIntegralMax: return "steer_integral_max";
    case ParamId::ParallelTolerance: return "parallel_tolerance";
    case ParamId::SpeedEpsilon: return "speed_epsilon";
    case ParamId::WatchdogTimeout: return "watchdog_timeout";
    case ParamId::SteerSettle: return "steer_settle";
    case ParamId::CountsPerMotorRev: return "counts_per_motor_rev";
    case ParamId::GearRatio: return "gear_ratio";
    case ParamId::InvertLeftMask: return "invert_left_mask";
    case ParamId::InvertRightMask: return "invert_right_mask";
    case ParamId::WatchdogRamp: return "watchdog_ramp";
    case ParamId::WheelAccelMax: return "wheel_accel_max";
    case ParamId::LockTimeoutMs: return "lock_timeout_ms";
    case ParamId::DebounceMs: return "debounce_ms";
    case ParamId::SerialTimeoutTenths: return "serial_timeout_tenths";
    default: break;
  }
  return nullptr;
}

/// SI unit of parameter id, or nullptr for an unknown id (host side).
inline const char* param_unit(uint8_t id) {
  if (detail::is_lock_magnets(id) || detail::is_lock_switches(id)) return "mask";
  switch (static_cast<ParamId>(id)) {
    case ParamId::BlockSide:
    case ParamId::WheelRadius:
    case ParamId::WheelToCentre:
    case ParamId::RadiusMax: return "m";
    case ParamId::WheelRateMax:
    case ParamId::SteerRateMax:
    case ParamId::YawRateMax: return "rad/s";
    case ParamId::KTheta:
    case ParamId::SteerKp: return "1/s";
    case ParamId::SteerKi: return "1/s^2";
    case ParamId::SteerKd: return "-";
    case ParamId::SteerIntegralMax: return "rad s";
    case ParamId::ParallelTolerance:
    case ParamId::SteerSettle: return "rad";
    case ParamId::SpeedEpsilon: return "m/s";
    case ParamId::WatchdogTimeout: return "s";
    case ParamId::CountsPerMotorRev: return "counts";
    case ParamId::GearRatio: return "-";
    case ParamId::InvertLeftMask:
    case ParamId::InvertRightMask: return "mask";
    case ParamId::WatchdogRamp:
    case ParamId::WheelAccelMax: return "rad/s^2";
    case ParamId::LockTimeoutMs:
    case ParamId::DebounceMs: return "ms";
    case ParamId::SerialTimeoutTenths: return "100 ms";
    default: break;
  }
  return nullptr;
}

/// Id of a parameter by name; false when no parameter has that name (host side).
inline bool param_from_name(const char* name, uint8_t* id) {
  for (uint8_t i = 0; i < kParamIdLimit; ++i) {
    const char* n = param_name(i);
    if (n != nullptr && strcmp(n, name) == 0) {
      *id = i;
      return true;
    }
  }
  return false;
}

/// The SetParam checks, in order: unknown id, non-finite value, read-only,
/// outside [min, max], not a whole number where one is required. Returns
/// Error::Ok when the value may be applied. The only range check of the
/// project: the parser (SetParam) and the firmware's set_param both call it.
inline Error check_param_value(uint8_t id, float value) {
  ParamInfo info;
  if (!param_info(id, &info)) return Error::UnknownParam;
  if (!is_finite(value)) return Error::NotFinite;
  if (!info.writable) return Error::ReadOnly;
  if (!(value >= info.min && value <= info.max)) return Error::OutOfRange;
  if (info.integer && static_cast<float>(static_cast<int32_t>(value)) != value) return Error::OutOfRange;
  return Error::Ok;
}

}  // namespace link
}  // namespace htetro
