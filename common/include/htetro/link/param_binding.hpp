// Binds the parameter table to htetro::RobotParams: read a parameter by id,
// or write a checked value. Only the `robot` rows of param_list.hpp live in
// RobotParams; the firmware keeps the others itself (these functions return
// false / UnknownParam for them).
#pragma once

#include <stdint.h>

#include "htetro/link/param_table.hpp"
#include "htetro/params.hpp"

namespace htetro {
namespace link {

/// Pointer to the field of p that parameter id maps to (the `robot` rows of
/// param_list.hpp), or nullptr.
template <typename T>
T* robot_param_field(RobotParams<T>* p, uint8_t id) {
  switch (id) {
#define HTETRO_X(KIND, E, ID, N, U, MN, MX, DEF, W, I, F, S, DOC) \
  HTETRO_PARAM_IF_ROBOT_##KIND(case (ID) : return &p->N;)
    HTETRO_PARAM_LIST(HTETRO_X)
#undef HTETRO_X
    default:
      break;  // the firmware's rows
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
