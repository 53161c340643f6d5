// The parameter table of Get/SetParam: id, name, unit, range and default,
// generated from the one parameter list (htetro/param_list.hpp). The
// firmware's CommandInterface::get_param/set_param take these ids
// (fw::ParamId is this enum) and check values with check_param_value() below.
//
// param_info reads one row of a constant table (ranges, default, flags) that
// lives in flash on the AVR (PROGMEM: 0 bytes of .data, checked by the ctest
// link_avr_footprint; ~500 B against ~1.3 KB of immediates in a switch); the
// rest is expanded as switch statements, so that the name strings are only
// linked (into SRAM) by a build that calls param_name()/param_unit()/param_doc()
// - the host does, the firmware need not.
#pragma once

#include <stdint.h>
#include <string.h>

#include "htetro/link/bytes.hpp"
#include "htetro/link/protocol.hpp"
#include "htetro/param_list.hpp"
#include "htetro/shape.hpp"

#if defined(__AVR__)
#include <avr/pgmspace.h>
#define HTETRO_PARAM_FLASH PROGMEM
#else
#define HTETRO_PARAM_FLASH
#endif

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
/// One row of the list as data: range and default, W and INT as flag bits
/// (the ids of a row: param_row_of).
struct ParamRow {
  float min;
  float max;
  float def;
  uint8_t flags;
};
constexpr uint8_t kRowWritable = 1;
constexpr uint8_t kRowInteger = 2;
#define HTETRO_X(...) +1
constexpr uint8_t kParamRowCount = 0 HTETRO_PARAM_LIST(HTETRO_X);
#undef HTETRO_X
/// Index of the row that holds id (table order), kParamRowCount for an
/// unknown id; evaluated by the compiler for the id map below.
constexpr uint8_t param_row_of(uint8_t id) {
  uint8_t r = 0;
#define HTETRO_X(KIND, E, ID, ...)                                          \
  if (static_cast<uint8_t>(id - (ID)) < HTETRO_PARAM_SPAN_##KIND) return r; \
  ++r;
  HTETRO_PARAM_LIST(HTETRO_X)
#undef HTETRO_X
  return kParamRowCount;
}

/// The rows and the id -> row map, a template only so that a header can
/// define them once for the whole program (C++14 has no inline variables).
template <typename Tag = void>
struct ParamTables {
  static const ParamRow row[kParamRowCount];
  static const uint8_t row_of_id[kParamIdLimit];
};

template <typename Tag>
const ParamRow ParamTables<Tag>::row[kParamRowCount] HTETRO_PARAM_FLASH = {
#define HTETRO_X(KIND, E, ID, N, U, MN, MX, DEF, W, I, F, S, DOC)           \
  {static_cast<float>(MN), static_cast<float>(MX), static_cast<float>(DEF), \
   static_cast<uint8_t>(((W) ? kRowWritable : 0) | ((I) ? kRowInteger : 0))},
    HTETRO_PARAM_LIST(HTETRO_X)
#undef HTETRO_X
};

static_assert(kParamIdLimit == 47, "row_of_id lists ids 0 .. 46: extend it with kParamIdLimit");
#define HTETRO_ROWS_OF_8(B)                                                                   \
  param_row_of((B) + 0), param_row_of((B) + 1), param_row_of((B) + 2), param_row_of((B) + 3), \
      param_row_of((B) + 4), param_row_of((B) + 5), param_row_of((B) + 6), param_row_of((B) + 7)
template <typename Tag>
const uint8_t ParamTables<Tag>::row_of_id[kParamIdLimit] HTETRO_PARAM_FLASH = {
    HTETRO_ROWS_OF_8(0),  HTETRO_ROWS_OF_8(8), HTETRO_ROWS_OF_8(16), HTETRO_ROWS_OF_8(24),
    HTETRO_ROWS_OF_8(32), param_row_of(40),    param_row_of(41),     param_row_of(42),
    param_row_of(43),     param_row_of(44),    param_row_of(45),     param_row_of(46)};
#undef HTETRO_ROWS_OF_8
}  // namespace detail

/// The table's row for parameter id (range, default, flags), used by the
/// parser (SetParam), the firmware's set_param and the host. false for an
/// unknown id.
inline bool param_info(uint8_t id, ParamInfo* out) {
  if (id >= kParamIdLimit) return false;
  detail::ParamRow row;
#if defined(__AVR__)
  const uint8_t r = pgm_read_byte(&detail::ParamTables<>::row_of_id[id]);
  if (r >= detail::kParamRowCount) return false;
  memcpy_P(&row, &detail::ParamTables<>::row[r], sizeof row);
#else
  const uint8_t r = detail::ParamTables<>::row_of_id[id];
  if (r >= detail::kParamRowCount) return false;
  row = detail::ParamTables<>::row[r];
#endif
  out->min = row.min;
  out->max = row.max;
  out->def = row.def;
  out->writable = (row.flags & detail::kRowWritable) != 0;
  out->integer = (row.flags & detail::kRowInteger) != 0;
  return true;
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
