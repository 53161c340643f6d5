// Telemetry, firmware -> host once every telemetry_every_ticks() control
// ticks. 96-byte payload: the type byte, then the fields of
// HTETRO_TELEMETRY_FIELDS (telemetry_fields.hpp) in order, little-endian.
// The struct holds the wire's integers themselves (angles in 1e-4 rad, wheel
// rates in mrad/s, ...): the firmware fills it in those units, encoding is a
// byte copy and decoding loses nothing. The value kNotAvailable (-32768) of
// an int16 field means "not available"; the SI accessors return NaN for it.
#pragma once

#include <stdint.h>
#include <string.h>

#include "htetro/link/bytes.hpp"
#include "htetro/link/codec_util.hpp"
#include "htetro/link/protocol.hpp"
#include "htetro/link/telemetry_fields.hpp"
#include "htetro/shape.hpp"

namespace htetro {
namespace link {

constexpr float kSteerLsb = 1e-4f;        ///< beta_e4, beta_d_e4 resolution [rad] (range +-3.2767)
constexpr float kSteerPerLsb = 1e4f;      ///< 1 / kSteerLsb (a multiply is 3x cheaper than a divide on AVR)
constexpr float kWheelRateLsb = 1e-3f;    ///< wheel_mrad resolution [rad/s] (range +-32.767)
constexpr float kWheelRatePerLsb = 1e3f;  ///< 1 / kWheelRateLsb
constexpr float kScaleLsb = 1e-4f;        ///< residual_e4 [rad] and scale_e4 [-] resolution
constexpr float kScalePerLsb = 1e4f;
constexpr int16_t kNotAvailable = -32768;
constexpr uint8_t kNoLattice = 0xFF;
/// hinge_deg: whole degrees offset by kHingeByteOffsetDeg (-32 .. 222 deg);
/// kNoHinge = not available.
constexpr int16_t kHingeByteOffsetDeg = 32;
constexpr uint8_t kNoHinge = 0xFF;

// Wire value -> SI value, NaN when not available. double: full precision on
// the host (on the AVR double is float; the firmware never calls these).
inline double dequantize(int16_t q, double lsb) {
  return q == kNotAvailable ? static_cast<double>(float_from_bits(0x7FC00000u))
                            : static_cast<double>(q) * lsb;
}
inline double dequantize_hinge(uint8_t b) {
  if (b == kNoHinge) return static_cast<double>(float_from_bits(0x7FC00000u));
  return static_cast<double>(static_cast<int16_t>(b) - kHingeByteOffsetDeg) * 0.017453292519943295;
}

struct Telemetry {
#define HTETRO_TELEMETRY_MEMBER(T, name, unit, by, doc) T name;
#define HTETRO_TELEMETRY_MEMBERS(T, name, n, unit, by, doc) T name[n];
  HTETRO_TELEMETRY_FIELDS(HTETRO_TELEMETRY_MEMBER, HTETRO_TELEMETRY_MEMBERS)
#undef HTETRO_TELEMETRY_MEMBER
#undef HTETRO_TELEMETRY_MEMBERS

  // The same facts in SI units (host side; NaN when not available).
  double beta(uint8_t i) const {
    return dequantize(beta_e4[i], 1e-4);
  }  ///< [rad]
  double beta_d(uint8_t i) const {
    return dequantize(beta_d_e4[i], 1e-4);
  }  ///< [rad]
  double wheel_rate(uint8_t w) const {
    return dequantize(wheel_mrad[w], 1e-3);
  }  ///< [rad/s]
  double residual_rad() const {
    return dequantize(residual_e4, 1e-4);
  }  ///< [rad]
  double propulsion_scale() const {
    return dequantize(scale_e4, 1e-4);
  }  ///< [-]
  double hinge_estimate() const {
    return dequantize_hinge(hinge_deg);
  }  ///< [rad]
  uint8_t move_phase() const {
    return static_cast<uint8_t>((move >> 2) & 0x7u);
  }  ///< fw MovePhase
  uint8_t move_hinge() const {
    return static_cast<uint8_t>(move & 0x3u);
  }  ///< 0..2
};

/// Payload byte offset of each field (the type byte is at 0).
namespace telemetry_at {
enum : uint8_t {
  kTypeByte = 0,
#define HTETRO_TELEMETRY_AT(T, name, unit, by, doc) name, name##_last_ = name + sizeof(T) - 1,
#define HTETRO_TELEMETRY_AT_N(T, name, n, unit, by, doc) name, name##_last_ = name + (n) * sizeof(T) - 1,
  HTETRO_TELEMETRY_FIELDS(HTETRO_TELEMETRY_AT, HTETRO_TELEMETRY_AT_N)
#undef HTETRO_TELEMETRY_AT
#undef HTETRO_TELEMETRY_AT_N
      kEnd
};
}  // namespace telemetry_at
static_assert(telemetry_at::kEnd == kTelemetrySize, "telemetry fields and kTelemetrySize disagree");

/// True where a Telemetry's bytes in memory are its wire bytes after the
/// type byte: little-endian, one-byte enums, no padding (the AVR; not x86-64,
/// whose alignment pads). Encoding is then the struct's bytes as they are.
constexpr bool kTelemetryStructIsWire =
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    sizeof(Telemetry) + 1 == kTelemetrySize
#define HTETRO_TELEMETRY_SAME_AT(T, name, ...) &&__builtin_offsetof(Telemetry, name) + 1 == telemetry_at::name
                                 HTETRO_TELEMETRY_FIELDS(HTETRO_TELEMETRY_SAME_AT, HTETRO_TELEMETRY_SAME_AT)
#undef HTETRO_TELEMETRY_SAME_AT
#else
    false
#endif
    ;
#if defined(__AVR__)
static_assert(kTelemetryStructIsWire,
              "on the AVR a Telemetry's bytes are its wire bytes (send.hpp relies on it)");
#endif

#define HTETRO_TELEMETRY_COUNT(...) +1
/// Rows of HTETRO_TELEMETRY_FIELDS.
constexpr uint8_t kTelemetryFieldCount =
    0 HTETRO_TELEMETRY_FIELDS(HTETRO_TELEMETRY_COUNT, HTETRO_TELEMETRY_COUNT);
#undef HTETRO_TELEMETRY_COUNT

/// Name of telemetry field k (wire order, 0 .. kTelemetryFieldCount - 1):
/// "beta_e4"; nullptr past the last. Host only (the firmware never calls it).
inline const char* telemetry_field_name(uint8_t k) {
  static const char* const kNames[] = {
#define HTETRO_TELEMETRY_NAME(T, name, ...) #name,
      HTETRO_TELEMETRY_FIELDS(HTETRO_TELEMETRY_NAME, HTETRO_TELEMETRY_NAME)
#undef HTETRO_TELEMETRY_NAME
  };
  return k < kTelemetryFieldCount ? kNames[k] : nullptr;
}

// One wire value of each field type, little-endian.
inline void put_field(uint8_t* p, uint8_t v) {
  p[0] = v;
}
inline void put_field(uint8_t* p, uint16_t v) {
  put_u16(p, v);
}
inline void put_field(uint8_t* p, uint32_t v) {
  put_u32(p, v);
}
inline void put_field(uint8_t* p, int16_t v) {
  put_i16(p, v);
}
inline void put_field(uint8_t* p, int32_t v) {
  put_i32(p, v);
}
inline void put_field(uint8_t* p, RunMode v) {
  p[0] = static_cast<uint8_t>(v);
}
inline void put_field(uint8_t* p, Shape v) {
  p[0] = static_cast<uint8_t>(v);
}
/// Reads one wire value; false for an enum byte out of range.
inline bool get_field(const uint8_t* p, uint8_t* v) {
  *v = p[0];
  return true;
}
inline bool get_field(const uint8_t* p, uint16_t* v) {
  *v = get_u16(p);
  return true;
}
inline bool get_field(const uint8_t* p, uint32_t* v) {
  *v = get_u32(p);
  return true;
}
inline bool get_field(const uint8_t* p, int16_t* v) {
  *v = get_i16(p);
  return true;
}
inline bool get_field(const uint8_t* p, int32_t* v) {
  *v = get_i32(p);
  return true;
}
inline bool get_field(const uint8_t* p, RunMode* v) {
  *v = static_cast<RunMode>(p[0]);
  return p[0] < kRunModeCount;
}
inline bool get_field(const uint8_t* p, Shape* v) {
  *v = static_cast<Shape>(p[0]);
  return p[0] < kShapeCount;
}

inline size_t encode(const Telemetry& m, uint8_t* out, size_t cap) {
  if (cap < kTelemetrySize) return 0;
  out[0] = static_cast<uint8_t>(MsgType::Telemetry);
#define HTETRO_TELEMETRY_PUT(T, name, unit, by, doc) put_field(out + telemetry_at::name, m.name);
#define HTETRO_TELEMETRY_PUT_N(T, name, n, unit, by, doc) \
  for (uint8_t k = 0; k < (n); ++k) put_field(out + telemetry_at::name + k * sizeof(T), m.name[k]);
  HTETRO_TELEMETRY_FIELDS(HTETRO_TELEMETRY_PUT, HTETRO_TELEMETRY_PUT_N)
#undef HTETRO_TELEMETRY_PUT
#undef HTETRO_TELEMETRY_PUT_N
  return kTelemetrySize;
}

/// Telemetry has no seq; ParseResult::seq is 0. BadEnum's detail is the
/// offset of the byte out of range (mode 65, shape 66).
inline ParseResult decode(const uint8_t* p, size_t n, Telemetry* out) {
  const uint8_t t = static_cast<uint8_t>(MsgType::Telemetry);
  if (n < 1 || p[0] != t) return parse_error(Error::UnknownType, n >= 1 ? p[0] : 0, 0, 0);
  if (n != kTelemetrySize) return parse_error(Error::BadLength, t, 0, static_cast<uint8_t>(kTelemetrySize));
  Telemetry m;
#define HTETRO_TELEMETRY_GET(T, name, unit, by, doc) \
  if (!get_field(p + telemetry_at::name, &m.name))   \
    return parse_error(Error::BadEnum, t, 0, telemetry_at::name);
#define HTETRO_TELEMETRY_GET_N(T, name, n, unit, by, doc)                             \
  for (uint8_t k = 0; k < (n); ++k) {                                                 \
    const uint8_t at = static_cast<uint8_t>(telemetry_at::name + k * sizeof(T));      \
    if (!get_field(p + at, &m.name[k])) return parse_error(Error::BadEnum, t, 0, at); \
  }
  HTETRO_TELEMETRY_FIELDS(HTETRO_TELEMETRY_GET, HTETRO_TELEMETRY_GET_N)
#undef HTETRO_TELEMETRY_GET
#undef HTETRO_TELEMETRY_GET_N
  *out = m;
  return parse_ok(t, 0);
}

// --- wire units from SI values (configuration time and the float fallbacks;
// the firmware's tick fills integers it already has) ---

/// v * per_lsb rounded to nearest, saturated to +-32767; non-finite -> kNotAvailable.
inline int16_t quantize(float v, float per_lsb) {
  if (!is_finite(v)) return kNotAvailable;
  const float s = v * per_lsb;
  if (s >= 32767.0f) return 32767;
  if (s <= -32767.0f) return -32767;
  return static_cast<int16_t>(s >= 0.0f ? s + 0.5f : s - 0.5f);
}
/// Hinge angle [rad] -> hinge_deg (saturated to 0 .. 254; non-finite -> kNoHinge).
inline uint8_t quantize_hinge(float rad) {
  if (!is_finite(rad)) return kNoHinge;
  const float d = rad * 57.29577951308232f + static_cast<float>(kHingeByteOffsetDeg);
  if (d <= 0.0f) return 0;
  if (d >= 254.0f) return 254;
  return static_cast<uint8_t>(d + 0.5f);
}

}  // namespace link
}  // namespace htetro
