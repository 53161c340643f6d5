// Telemetry, firmware -> host once per control tick (50 Hz). 96-byte payload;
// angles and rates are sent as scaled int16 to keep it compact (layout in
// docs/protocol.md); the wheel rates are kept as the wire's integers (mrad/s, no quantising
// per frame). The wire value -32768 means "not available" and decodes
// to NaN; encoding a NaN or inf sends it.
#pragma once

#include <stdint.h>
#include <string.h>

#include "htetro/link/bytes.hpp"
#include "htetro/link/codec_util.hpp"
#include "htetro/link/protocol.hpp"
#include "htetro/shape.hpp"

namespace htetro {
namespace link {

constexpr float kSteerLsb = 1e-4f;        ///< steering angle resolution [rad] (range +-3.2767)
constexpr float kSteerPerLsb = 1e4f;      ///< 1 / kSteerLsb (a multiply is 3x cheaper than a divide on AVR)
constexpr float kWheelRateLsb = 1e-3f;    ///< wheel rate resolution [rad/s] (range +-32.767)
constexpr float kWheelRatePerLsb = 1e3f;  ///< 1 / kWheelRateLsb
constexpr float kScaleLsb = 1e-4f;        ///< residual_rad [rad] and propulsion_scale [-] resolution
constexpr float kScalePerLsb = 1e4f;
constexpr int16_t kNotAvailable = -32768;

struct Telemetry {
  uint32_t time_us;             ///< firmware clock at the start of the tick [us], wraps
  float steer[kModules];        ///< steering angles beta_i [rad]
  int32_t encoder[kWheels];     ///< wheel encoder counts, wheel w = 2 module + side
  int16_t wheel_mrad[kWheels];  ///< wheel rates commanded to the motor drivers this tick [mrad/s],
                                ///< the wire's integer (kNotAvailable: unknown); wheel_rate(w) in rad/s
                                ///< (measured rates: differences of encoder[] over time_us)
  uint8_t switches;             ///< switch inputs, bit i = input i
  uint8_t magnets;              ///< hinge magnets energised, bit i = magnet i
  uint16_t faults;              ///< latched faults, fault::k*
  RunMode mode;
  Shape shape;             ///< active shape
  uint8_t flags;           ///< flag::k*
  uint16_t overruns;       ///< control ticks that overran, wraps
  uint16_t bad_frames;     ///< frames dropped: truncated, too short or overlong, wraps
  uint16_t bad_crc;        ///< frames with a CRC mismatch, wraps
  uint16_t rejected;       ///< commands NACKed, wraps
  uint16_t last_seq;       ///< seq of the last accepted command
  float beta_d[kModules];  ///< layer-2 steering targets beta_i,d [rad] (the core's ModuleTarget)
  uint8_t transient;       ///< htetro::TransientMode of the core's last step
  float residual_rad;      ///< non-concurrency of the commanded headings [rad]
  float propulsion_scale;  ///< common propulsion scale s of section III-C [-]
  uint16_t bus_refused;    ///< RoboClaw requests refused by a full engine queue, wraps
  uint8_t move;            ///< hinge move: bits 0-1 hinge (0..2), bits 2-4 fw MovePhase (0 idle)
  float
      hinge_estimate;  ///< the moving hinge's estimated angle [rad], 1 deg resolution (NaN when no move ran)
  uint8_t lattice;     ///< lattice state index h1/90 + 3 h2/90 + 9 h3/90 of the lock, kNoLattice when unknown
  /// Wheel w's commanded rate [rad/s] (NaN when not available).
  inline float wheel_rate(uint8_t w) const;
};
constexpr uint8_t kNoLattice = 0xFF;
/// Phase of a hinge move in Telemetry::move (bits 2-4), as the firmware's MovePhase.
inline uint8_t move_phase(uint8_t move) {
  return static_cast<uint8_t>((move >> 2) & 0x7u);
}
inline uint8_t move_hinge(uint8_t move) {
  return static_cast<uint8_t>(move & 0x3u);
}

/// v * per_lsb rounded to nearest, saturated to +-32767; non-finite -> kNotAvailable.
inline int16_t quantize(float v, float per_lsb) {
  if (!is_finite(v)) return kNotAvailable;
  const float s = v * per_lsb;
  if (s >= 32767.0f) return 32767;
  if (s <= -32767.0f) return -32767;
  return static_cast<int16_t>(s >= 0.0f ? s + 0.5f : s - 0.5f);
}
/// Hinge angle in one byte: whole degrees offset by kHingeByteOffsetDeg
/// (-32 .. 222 deg), 0xFF = not available.
constexpr int16_t kHingeByteOffsetDeg = 32;
inline uint8_t quantize_hinge(float rad) {
  if (!is_finite(rad)) return 0xFF;
  const float d = rad * 57.29577951308232f + static_cast<float>(kHingeByteOffsetDeg);
  if (d <= 0.0f) return 0;
  if (d >= 254.0f) return 254;
  return static_cast<uint8_t>(d + 0.5f);
}
inline float dequantize_hinge(uint8_t b) {
  if (b == 0xFF) return float_from_bits(0x7FC00000u);
  return static_cast<float>(static_cast<int16_t>(b) - kHingeByteOffsetDeg) * 0.017453292519943295f;
}
inline float dequantize(int16_t q, float lsb) {
  return q == kNotAvailable ? float_from_bits(0x7FC00000u) : static_cast<float>(q) * lsb;
}

inline float Telemetry::wheel_rate(uint8_t w) const {
  return dequantize(wheel_mrad[w], kWheelRateLsb);
}

inline size_t encode(const Telemetry& m, uint8_t* out, size_t cap) {
  if (cap < kTelemetrySize) return 0;
  out[0] = static_cast<uint8_t>(MsgType::Telemetry);
  put_u32(out + 1, m.time_us);
  for (uint8_t i = 0; i < kModules; ++i) put_i16(out + 5 + 2 * i, quantize(m.steer[i], kSteerPerLsb));
  for (uint8_t w = 0; w < kWheels; ++w) put_i32(out + 13 + 4 * w, m.encoder[w]);
  for (uint8_t w = 0; w < kWheels; ++w) put_i16(out + 45 + 2 * w, m.wheel_mrad[w]);  // integer: no quantising
  out[61] = m.switches;
  out[62] = m.magnets;
  put_u16(out + 63, m.faults);
  out[65] = static_cast<uint8_t>(m.mode);
  out[66] = static_cast<uint8_t>(m.shape);
  out[67] = m.flags;
  put_u16(out + 68, m.overruns);
  put_u16(out + 70, m.bad_frames);
  put_u16(out + 72, m.bad_crc);
  put_u16(out + 74, m.rejected);
  put_u16(out + 76, m.last_seq);
  for (uint8_t i = 0; i < kModules; ++i) put_i16(out + 78 + 2 * i, quantize(m.beta_d[i], kSteerPerLsb));
  out[86] = m.transient;
  put_i16(out + 87, quantize(m.residual_rad, kScalePerLsb));
  put_i16(out + 89, quantize(m.propulsion_scale, kScalePerLsb));
  put_u16(out + 91, m.bus_refused);
  out[93] = m.move;
  out[94] = quantize_hinge(m.hinge_estimate);
  out[95] = m.lattice;
  return kTelemetrySize;
}

/// Telemetry has no seq; ParseResult::seq is 0.
inline ParseResult decode(const uint8_t* p, size_t n, Telemetry* out) {
  const uint8_t t = static_cast<uint8_t>(MsgType::Telemetry);
  if (n < 1 || p[0] != t) return parse_error(Error::UnknownType, n >= 1 ? p[0] : 0, 0, 0);
  if (n != kTelemetrySize) return parse_error(Error::BadLength, t, 0, static_cast<uint8_t>(kTelemetrySize));
  if (p[65] >= kRunModeCount) return parse_error(Error::BadEnum, t, 0, 65);
  if (p[66] >= kShapeCount) return parse_error(Error::BadEnum, t, 0, 66);
  Telemetry m;
  m.time_us = get_u32(p + 1);
  for (uint8_t i = 0; i < kModules; ++i) m.steer[i] = dequantize(get_i16(p + 5 + 2 * i), kSteerLsb);
  for (uint8_t w = 0; w < kWheels; ++w) m.encoder[w] = get_i32(p + 13 + 4 * w);
  for (uint8_t w = 0; w < kWheels; ++w) m.wheel_mrad[w] = get_i16(p + 45 + 2 * w);
  m.switches = p[61];
  m.magnets = p[62];
  m.faults = get_u16(p + 63);
  m.mode = static_cast<RunMode>(p[65]);
  m.shape = static_cast<Shape>(p[66]);
  m.flags = p[67];
  m.overruns = get_u16(p + 68);
  m.bad_frames = get_u16(p + 70);
  m.bad_crc = get_u16(p + 72);
  m.rejected = get_u16(p + 74);
  m.last_seq = get_u16(p + 76);
  for (uint8_t i = 0; i < kModules; ++i) m.beta_d[i] = dequantize(get_i16(p + 78 + 2 * i), kSteerLsb);
  m.transient = p[86];
  m.residual_rad = dequantize(get_i16(p + 87), kScaleLsb);
  m.propulsion_scale = dequantize(get_i16(p + 89), kScaleLsb);
  m.bus_refused = get_u16(p + 91);
  m.move = p[93];
  m.hinge_estimate = dequantize_hinge(p[94]);
  m.lattice = p[95];
  *out = m;
  return parse_ok(t, 0);
}

}  // namespace link
}  // namespace htetro
