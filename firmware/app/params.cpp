// Firmware: get_param / set_param and the parameter block in EEPROM. Ids,
// ranges and bindings come from the one parameter list
// (htetro/param_list.hpp): every switch below is generated from it.
// set_param runs link::check_param_value, changes only at rest, and stores
// the block (app/param_store.hpp) after every accepted value.
#include "app/firmware.hpp"
#include "app/param_store.hpp"
#include "htetro/link/param_binding.hpp"

namespace htetro {
namespace fw {

namespace {

/// A FirmwareConfig field from a wire value / SCALE: float as is, integer
/// fields rounded (their ranges are >= 0 and whole).
inline void assign(float* f, float v) {
  *f = v;
}
inline void assign(uint8_t* f, float v) {
  *f = static_cast<uint8_t>(v + 0.5f);
}
inline void assign(uint16_t* f, float v) {
  *f = static_cast<uint16_t>(v + 0.5f);
}

/// The i-th writable id (table order), for the EEPROM block; false past the last.
bool writable_id(uint8_t i, uint8_t* id) {
  uint8_t n = 0;
  for (uint8_t k = 0; k < link::kParamIdLimit; ++k) {
    link::ParamInfo info;
    if (!link::param_info(k, &info) || !info.writable) continue;
    if (n++ == i) {
      *id = k;
      return true;
    }
  }
  return false;
}

bool block_entry(const void* context, uint8_t i, uint8_t* id, float* value) {
  if (!writable_id(i, id)) return false;
  return static_cast<const Firmware*>(context)->get_param(static_cast<ParamId>(*id), value) ==
         link::Error::Ok;
}

}  // namespace

link::Error Firmware::get_param(ParamId id, float* v) const {
  const uint8_t k = static_cast<uint8_t>(id);
  const RobotParams<float>& p = controller_.params();
  (void)p;
  switch (k) {
#define HTETRO_X(KIND, E, ID, N, U, MN, MX, DEF, W, I, F, S, DOC)                                   \
  HTETRO_PARAM_IF_ROBOT_##KIND(case (ID)                                                            \
                               : * v = p.N;                                                         \
                               return link::Error::Ok;)                                             \
      HTETRO_PARAM_IF_FIRMWARE_##KIND(case (ID)                                                     \
                                      : * v = static_cast<float>(cfg_.F) * static_cast<float>(S);   \
                                      return link::Error::Ok;)                                      \
          HTETRO_PARAM_IF_LOCK_##KIND(HTETRO_PARAM_CASES_lock(ID)* v = cfg_.lock.shape[k - (ID)].F; \
                                      return link::Error::Ok;)
    HTETRO_PARAM_LIST(HTETRO_X)
#undef HTETRO_X
    default:
      break;
  }
  return link::Error::OutOfRange;
}

bool Firmware::param_allowed(uint8_t k, float v) const {
  if (link::check_param_value(k, v) != link::Error::Ok) return false;
  if (k == static_cast<uint8_t>(ParamId::TransientMode) && v > 0.5f && !IcrPathTick::kBuilt) return false;
  // A shape's switch mask must watch every hinge (one switch or more in
  // each block's group), else the lock confirms and never reports Lost.
  // The telemetry rate is one of the three whole-tick divisors of 50 Hz.
  if (k == static_cast<uint8_t>(ParamId::TelemetryHz)) {  // a whole number in [10, 50] here
    const uint8_t hz = static_cast<uint8_t>(v);
    return hz == 50 || hz == 25 || hz == 10;
  }
  const uint8_t ls = static_cast<uint8_t>(ParamId::LockSwitches);
  if (k >= ls && k < ls + kShapeCount) {
    return switches_watch_every_hinge(static_cast<uint8_t>(v));
  }
  return true;
}

void Firmware::apply_param(uint8_t k, float v, RobotParams<float>* p) {
  (void)p;
  switch (k) {
#define HTETRO_X(KIND, E, ID, N, U, MN, MX, DEF, W, I, F, S, DOC)                          \
  HTETRO_PARAM_IF_ROBOT_##KIND(case (ID)                                                   \
                               : p->N = v;                                                 \
                               break;)                                                     \
      HTETRO_PARAM_IF_FIRMWARE_##KIND(case (ID)                                            \
                                      : assign(&cfg_.F, v*(1.0f / static_cast<float>(S))); \
                                      break;)                                              \
          HTETRO_PARAM_IF_LOCK_##KIND(                                                     \
              HTETRO_PARAM_CASES_lock(ID) cfg_.lock.shape[k - (ID)].F = static_cast<uint8_t>(v); break;)
    HTETRO_PARAM_LIST(HTETRO_X)
#undef HTETRO_X
    default:
      break;
  }
}

link::Error Firmware::set_param(ParamId id, float v) {
  const uint8_t k = static_cast<uint8_t>(id);
  if (!param_allowed(k, v)) return link::Error::OutOfRange;
  if (!at_rest()) return link::Error::WrongState;
  RobotParams<float> p = controller_.params();
  apply_param(k, v, &p);
  if (link::robot_param_field(&p, k) != nullptr) controller_.set_params(p);
  if (id == ParamId::DebounceMs) debouncer_.reset(cfg_.safety.debounce_ms, debouncer_.stable());
  if (id == ParamId::SerialTimeoutTenths) apply_bus_config();
  refresh_output_scales();
  return store_params();
}

link::Error Firmware::store_params() {
  if (store_param_block(*hal_.storage, block_entry, this) != ParamBlockStatus::Ok)
    return link::Error::Internal;
  params_defaulted_ = false;  // the block now holds the values in use
  return link::Error::Ok;
}

void Firmware::load_params() {
  uint8_t n = 0;
  const ParamBlockStatus st = check_param_block(*hal_.storage, &n);
  if (st == ParamBlockStatus::Blank) return;  // never stored: the defaults, silently
  bool ok = st == ParamBlockStatus::Ok;
  RobotParams<float> p = controller_.params();  // the defaults (begin())
  for (uint8_t i = 0; ok && i < n; ++i) {
    uint8_t k = 0;
    float v = 0.0f;
    link::ParamInfo info;
    ok = read_param_entry(*hal_.storage, i, &k, &v) && link::param_info(k, &info) && info.writable &&
         param_allowed(k, v);
    if (ok) apply_param(k, v, &p);
  }
  if (ok) {
    controller_.set_params(p);
    return;
  }
  // Corrupt, another version, or a value the table refuses: all defaults.
#define HTETRO_X(KIND, E, ID, N, U, MN, MX, DEF, W, I, F, S, DOC) \
  HTETRO_PARAM_IF_FIRMWARE_##KIND(assign(&cfg_.F, FieldDefault<ParamId::E>::value);)
  HTETRO_PARAM_LIST(HTETRO_X)
#undef HTETRO_X
  cfg_.lock = default_lock_table();
  controller_.set_params(RobotParams<float>());
  params_defaulted_ = true;
}

}  // namespace fw
}  // namespace htetro
