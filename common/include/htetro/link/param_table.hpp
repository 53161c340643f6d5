// The parameter table of Get/SetParam: id, name, unit, range and default.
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

namespace htetro {
namespace link {

enum class ParamId : uint8_t {
  BlockSide = 0,          ///< RobotParams::block_side, read-only
  WheelRadius = 1,        ///< RobotParams::wheel_radius, read-only
  WheelToCentre = 2,      ///< RobotParams::wheel_to_centre, read-only
  WheelRateMax = 3,       ///< RobotParams::wheel_rate_max
  SteerRateMax = 4,       ///< RobotParams::steer_rate_max
  RadiusMax = 5,          ///< RobotParams::radius_max
  KTheta = 6,             ///< RobotParams::k_theta
  YawRateMax = 7,         ///< RobotParams::yaw_rate_max
  SteerKp = 8,            ///< RobotParams::steer_kp
  SteerKi = 9,            ///< RobotParams::steer_ki
  SteerKd = 10,           ///< RobotParams::steer_kd
  SteerIntegralMax = 11,  ///< RobotParams::steer_integral_max
  ParallelTolerance = 12, ///< RobotParams::parallel_tolerance
  SpeedEpsilon = 13,      ///< RobotParams::speed_epsilon
  WatchdogTimeout = 14,   ///< firmware link watchdog (not in RobotParams)
  SteerSettle = 15,       ///< RobotParams::steer_settle
};
constexpr uint8_t kParamCount = 16;

struct ParamInfo {
  float min;       ///< smallest accepted value (inclusive)
  float max;       ///< largest accepted value (inclusive)
  float def;       ///< default, equal to RobotParams<float>{} where it maps there
  bool writable;   ///< false: SetParam answers ReadOnly
};

namespace detail {
/// Field by field, so the constants are immediates: `*out = {...}` would make
/// a constant object that avr-gcc places in .data (SRAM).
inline bool fill(ParamInfo* out, float min, float max, float def, bool writable) {
  out->min = min;
  out->max = max;
  out->def = def;
  out->writable = writable;
  return true;
}
}  // namespace detail

/// Limits of parameter id; false for an unknown id.
inline bool param_info(uint8_t id, ParamInfo* out) {
  switch (static_cast<ParamId>(id)) {
    case ParamId::BlockSide: return detail::fill(out, 0.05f, 1.0f, 0.25f, false);
    case ParamId::WheelRadius: return detail::fill(out, 0.005f, 0.2f, 0.035f, false);
    case ParamId::WheelToCentre: return detail::fill(out, 0.0f, 0.5f, 0.08f, false);
    case ParamId::WheelRateMax: return detail::fill(out, 0.5f, 30.0f, 15.0f, true);
    case ParamId::SteerRateMax: return detail::fill(out, 0.1f, 10.0f, 3.0f, true);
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
  }
  return false;
}

/// snake_case name of parameter id, or nullptr for an unknown id (host side).
inline const char* param_name(uint8_t id) {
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
  }
  return nullptr;
}

/// SI unit of parameter id, or nullptr for an unknown id (host side).
inline const char* param_unit(uint8_t id) {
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
  }
  return nullptr;
}

/// Id of a parameter by name; false when no parameter has that name (host side).
inline bool param_from_name(const char* name, uint8_t* id) {
  for (uint8_t i = 0; i < kParamCount; ++i) {
    if (strcmp(param_name(i), name) == 0) {
      *id = i;
      return true;
    }
  }
  return false;
}

/// The SetParam checks, in order: unknown id, non-finite value, read-only,
/// outside [min, max]. Returns Error::Ok when the value may be applied.
inline Error check_param_value(uint8_t id, float value) {
  ParamInfo info;
  if (!param_info(id, &info)) return Error::UnknownParam;
  if (!is_finite(value)) return Error::NotFinite;
  if (!info.writable) return Error::ReadOnly;
  if (!(value >= info.min && value <= info.max)) return Error::OutOfRange;
  return Error::Ok;
}

}  // namespace link
}  // namespace htetro
