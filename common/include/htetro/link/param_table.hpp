// The parameter table of Get/SetParam: id, name, unit, range and default,
// generated from the one parameter list (htetro/param_list.hpp). The
// firmware's CommandInterface::get_param/set_param take these ids
// (fw::ParamId is this enum) and check values with check_param_value() below.
//
// Expanded as switch statements rather than an array so that, on the AVR, the
// limits are immediates in flash (0 bytes of .data, checked by the ctest
// link_avr_footprint) and the name strings are only linked (into SRAM) by a
// build that calls param_name()/param_unit()/param_doc() - the host does, the
// firmware need not.
#pragma once

#include <stdint.h>
#include <string.h>

#include "htetro/link/bytes.hpp"
#include "htetro/link/protocol.hpp"
#include "htetro/param_list.hpp"
#include "htetro/shape.hpp"

namespace htetro {
namespace link {

enum class ParamId : uint8_t {
#define HTETRO_X(KIND, E, ID, N, U, MN, MX, DEF, W, I, F, S, DOC) E = ID,
  HTETRO_PARAM_LIST(HTETRO_X)
#undef HTETRO_X
};
/// Ids are below this; not every id below it exists (param_info() says).
constexpr uint8_t kParamIdLimit = 47;

static_assert(kShapeCount == 7, "lock families span HTETRO_PARAM_SPAN_lock = 7 ids (param_list.hpp)");
#define HTETRO_X(KIND, E, ID, N, U, MN, MX, DEF, W, I, F, S, DOC)                                \
  static_assert((ID) + HTETRO_PARAM_SPAN_##KIND <= kParamIdLimit, #N ": id past kParamIdLimit"); \
  static_assert((MN) <= (DEF) && (DEF) <= (MX), #N ": default outside its range");
HTETRO_PARAM_LIST(HTETRO_X)
#undef HTETRO_X

/// Hard caps the host cannot raise (the ranges of the table end there).
constexpr float kHardWheelRateMax = 30.0f;  ///< [rad/s]
constexpr float kHardSteerRateMax = 6.0f;   ///< [rad/s]

struct ParamInfo {
  float min;      ///< smallest accepted value (inclusive)
  float max;      ///< largest accepted value (inclusive)
  float def;      ///< default: RobotParams<float>{} / the firmware's config defaults;
                  ///< lock entries: 0 here, the firmware's default_lock_table() at boot
  bool writable;  ///< false: SetParam answers ReadOnly
  bool integer;   ///< true: the value must be a whole number (masks, milliseconds)
};

namespace detail {
/// Field by field, so the constants are immediates: `*out = {...}` would make
/// a constant object that avr-gcc places in .data (SRAM).
inline bool fill(ParamInfo* out, float min, float max, float def, bool writable, bool integer) {
  out->min = min;
  out->max = max;
  out->def = def;
  out->writable = writable;
  out->integer = integer;
  return true;
}
}  // namespace detail

/// The table's row for parameter id (range, default, flags), used by the
/// parser (SetParam), the firmware's set_param and the host. false for an
/// unknown id.
inline bool param_info(uint8_t id, ParamInfo* out) {
  switch (id) {
#define HTETRO_X(KIND, E, ID, N, U, MN, MX, DEF, W, I, F, S, DOC)                                        \
  HTETRO_PARAM_CASES_##KIND(ID) return detail::fill(out, static_cast<float>(MN), static_cast<float>(MX), \
                                                    static_cast<float>(DEF), W, I);
    HTETRO_PARAM_LIST(HTETRO_X)
#undef HTETRO_X
    default:
      break;
  }
  return false;
}

/// Default of parameter id (0 for an unknown id); a constant expression, for
/// the firmware's config initialisers.
constexpr float param_default(ParamId id) {
  switch (static_cast<uint8_t>(id)) {
#define HTETRO_X(KIND, E, ID, N, U, MN, MX, DEF, W, I, F, S, DOC) \
  HTETRO_PARAM_CASES_##KIND(ID) return static_cast<float>(DEF);
    HTETRO_PARAM_LIST(HTETRO_X)
#undef HTETRO_X
    default:
      break;
  }
  return 0.0f;
}

/// First id of the row id belongs to (the family's base for a lock entry);
/// kParamIdLimit for an unknown id.
inline uint8_t param_row_base(uint8_t id) {
  switch (id) {
#define HTETRO_X(KIND, E, ID, N, U, MN, MX, DEF, W, I, F, S, DOC) HTETRO_PARAM_CASES_##KIND(ID) return ID;
    HTETRO_PARAM_LIST(HTETRO_X)
#undef HTETRO_X
    default:
      break;
  }
  return kParamIdLimit;
}

/// snake_case name of parameter id, or nullptr for an unknown id (host side:
/// the firmware does not call it, so the strings are not linked there).
/// Lock entries are named <family>_<shape letter>, e.g. lock_switches_Z.
inline const char* param_name(uint8_t id) {
  switch (id) {
#define HTETRO_X(KIND, E, ID, N, U, MN, MX, DEF, W, I, F, S, DOC)                           \
  HTETRO_PARAM_IF_SCALAR_##KIND(case (ID)                                                   \
                                : return #N;) HTETRO_PARAM_IF_LOCK_##KIND(case (ID) + 0     \
                                                                          : return #N "_I"; \
                                                                          case (ID) + 1     \
                                                                          : return #N "_L"; \
                                                                          case (ID) + 2     \
                                                                          : return #N "_Z"; \
                                                                          case (ID) + 3     \
                                                                          : return #N "_O"; \
                                                                          case (ID) + 4     \
                                                                          : return #N "_T"; \
                                                                          case (ID) + 5     \
                                                                          : return #N "_S"; \
                                                                          case (ID) + 6     \
                                                                          : return #N "_J";)
    HTETRO_PARAM_LIST(HTETRO_X)
#undef HTETRO_X
    default:
      break;
  }
  return nullptr;
}

/// SI unit of parameter id, or nullptr for an unknown id (host side).
inline const char* param_unit(uint8_t id) {
  switch (id) {
#define HTETRO_X(KIND, E, ID, N, U, MN, MX, DEF, W, I, F, S, DOC) HTETRO_PARAM_CASES_##KIND(ID) return U;
    HTETRO_PARAM_LIST(HTETRO_X)
#undef HTETRO_X
    default:
      break;
  }
  return nullptr;
}

/// One-line description of parameter id, or nullptr for an unknown id (host side).
inline const char* param_doc(uint8_t id) {
  switch (id) {
#define HTETRO_X(KIND, E, ID, N, U, MN, MX, DEF, W, I, F, S, DOC) HTETRO_PARAM_CASES_##KIND(ID) return DOC;
    HTETRO_PARAM_LIST(HTETRO_X)
#undef HTETRO_X
    default:
      break;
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
