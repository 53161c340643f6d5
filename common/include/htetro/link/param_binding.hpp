// Binds the parameter table to htetro::RobotParams: read a parameter by id,
// or write a checked value. The watchdog timeout is not in RobotParams; the
// firmware keeps it itself (these functions return false for it).
#pragma once

#include <stdint.h>

#include "htetro/link/param_table.hpp"
#include "htetro/params.hpp"

namespace htetro {
namespace link {

/// Pointer to the field of p that parameter id maps to, or nullptr.
template <typename T>
T* robot_param_field(RobotParams<T>* p, uint8_t id) {
  switch (static_cast<ParamId>(id)) {
    case ParamId::BlockSide: return &p->block_side;
    case ParamId::WheelRadius: return &p->wheel_radius;
    case ParamId::WheelToCentre: return &p->wheel_to_centre;
    case ParamId::WheelRateMax: return &p->wheel_rate_max;
    case ParamId::SteerRateMax: return &p->steer_rate_max;
    case ParamId::RadiusMax: return &p->radius_max;
    case ParamId::KTheta: return &p->k_theta;
    case ParamId::YawRateMax: return &p->yaw_rate_max;
    case ParamId::SteerKp: return &p->steer_kp;
    case ParamId::SteerKi: return &p->steer_ki;
    case ParamId::SteerKd: return &p->steer_kd;
    case ParamId::SteerIntegralMax: return &p->steer_integral_max;
    case ParamId::ParallelTolerance: return &p->parallel_tolerance;
    case ParamId::SpeedEpsilon: return &p->speed_epsilon;
    case ParamId::SteerSettle: return &p->steer_settle;
    default: return nullptr;  // the watchdog and the firmware-only ids (>= kRobotParamIds)
  }
  return nullptr;
}

/// Reads parameter id from p into *value; false if id does not map to RobotParams.
template <typename T>
bool read_robot_param(const RobotParams<T>& p, uint8_t id, float* value) {
  const T* f = robot_param_field(const_cast<RobotParams<T>*>(&p), id);
  if (f == nullptr) return false;
  *value = static_cast<float>(*f);
  return true;
}

/// Checks value (check_param_value) and stores it in p. Returns the check's
/// error, or Error::UnknownParam for an id that does not map to RobotParams.
template <typename T>
Error write_robot_param(RobotParams<T>* p, uint8_t id, float value) {
  const Error e = check_param_value(id, value);
  if (e != Error::Ok) return e;
  T* f = robot_param_field(p, id);
  if (f == nullptr) return Error::UnknownParam;
  *f = static_cast<T>(value);
  return Error::Ok;
}

}  // namespace link
}  // namespace htetro
