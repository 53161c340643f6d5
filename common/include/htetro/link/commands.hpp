// Host -> firmware commands: typed structs, encode into payload bytes, and
// strict decode. Every command starts with [type u8][seq u16]; layouts in
// docs/protocol.md. decode() rejects wrong length, NaN/inf, values outside the
// protocol's sanity bounds, and out-of-range enums, and never reads past n.
// On failure *out is left untouched.
#pragma once

#include <stdint.h>
#include <string.h>

#include "htetro/link/bytes.hpp"
#include "htetro/link/codec_util.hpp"
#include "htetro/link/param_table.hpp"
#include "htetro/link/protocol.hpp"
#include "htetro/shape.hpp"

namespace htetro {
namespace link {

struct HelloCmd {
  uint16_t seq;
  uint16_t protocol_version;  ///< the host's kProtocolVersion
};
struct TwistCmd {
  uint16_t seq;
  float vx;     ///< [m/s], |vx| <= kMaxLinearSpeed
  float vy;     ///< [m/s]
  float omega;  ///< [rad/s], |omega| <= kMaxYawRate
};
struct IcrTwistCmd {
  uint16_t seq;
  float gamma;  ///< driving angle, |gamma| <= pi/2 [rad] (twist.hpp IcrForm)
  float speed;  ///< signed centroid speed V [m/s]
  float omega;  ///< [rad/s]
};
struct StopCmd {
  uint16_t seq;
};
struct ReleaseLockCmd {
  uint16_t seq;
};
struct ConfirmShapeCmd {
  uint16_t seq;
  Shape shape;
};
struct SetShapeCmd {
  uint16_t seq;
  Shape shape;
};
/// One hinge move of a transformation (docs/transformation.md): hinge 0..2
/// (the paper's 1..3) to a lattice angle 0, 90 or 180 [deg]. Resent with the
/// same hinge and target while the move runs, it is the keep-alive that
/// feeds the command watchdog.
struct MoveHingeCmd {
  uint16_t seq;
  uint8_t hinge;
  int16_t target_deg;
};
struct DriveModuleCmd {
  uint16_t seq;
  uint8_t module;  ///< 0..3
  float left;      ///< wheel rate [rad/s], |.| <= kMaxWheelRate
  float right;     ///< [rad/s]
};
struct DriveAllCmd {
  uint16_t seq;
  float rate[kWheels];  ///< wheel w = 2 module + side (0 left, 1 right) [rad/s]
};
struct ClearFaultsCmd {
  uint16_t seq;
  uint16_t mask;  ///< fault bits to clear (fault::kAll for all)
};
struct GetParamCmd {
  uint16_t seq;
  uint8_t id;
};
struct SetParamCmd {
  uint16_t seq;
  uint8_t id;
  float value;
};

// ---- encode: returns the payload size, or 0 when cap is too small --------

inline size_t encode(const HelloCmd& m, uint8_t* out, size_t cap) {
  if (!detail::begin(out, cap, MsgType::Hello, m.seq, kHelloSize)) return 0;
  put_u16(out + 3, m.protocol_version);
  return kHelloSize;
}
inline size_t encode(const TwistCmd& m, uint8_t* out, size_t cap) {
  if (!detail::begin(out, cap, MsgType::Twist, m.seq, kTwistSize)) return 0;
  put_f32(out + 3, m.vx);
  put_f32(out + 7, m.vy);
  put_f32(out + 11, m.omega);
  return kTwistSize;
}
inline size_t encode(const IcrTwistCmd& m, uint8_t* out, size_t cap) {
  if (!detail::begin(out, cap, MsgType::IcrTwist, m.seq, kIcrTwistSize)) return 0;
  put_f32(out + 3, m.gamma);
  put_f32(out + 7, m.speed);
  put_f32(out + 11, m.omega);
  return kIcrTwistSize;
}
inline size_t encode(const StopCmd& m, uint8_t* out, size_t cap) {
  return detail::begin(out, cap, MsgType::Stop, m.seq, kStopSize) ? kStopSize : 0;
}
inline size_t encode(const ReleaseLockCmd& m, uint8_t* out, size_t cap) {
  return detail::begin(out, cap, MsgType::ReleaseLock, m.seq, kReleaseLockSize) ? kReleaseLockSize : 0;
}
inline size_t encode(const ConfirmShapeCmd& m, uint8_t* out, size_t cap) {
  if (!detail::begin(out, cap, MsgType::ConfirmShape, m.seq, kConfirmShapeSize)) return 0;
  out[3] = static_cast<uint8_t>(m.shape);
  return kConfirmShapeSize;
}
inline size_t encode(const MoveHingeCmd& m, uint8_t* out, size_t cap) {
  if (!detail::begin(out, cap, MsgType::MoveHinge, m.seq, kMoveHingeSize)) return 0;
  out[3] = m.hinge;
  put_i16(out + 4, m.target_deg);
  return kMoveHingeSize;
}
inline size_t encode(const SetShapeCmd& m, uint8_t* out, size_t cap) {
  if (!detail::begin(out, cap, MsgType::SetShape, m.seq, kSetShapeSize)) return 0;
  out[3] = static_cast<uint8_t>(m.shape);
  return kSetShapeSize;
}
inline size_t encode(const DriveModuleCmd& m, uint8_t* out, size_t cap) {
  if (!detail::begin(out, cap, MsgType::DriveModule, m.seq, kDriveModuleSize)) return 0;
  out[3] = m.module;
  put_f32(out + 4, m.left);
  put_f32(out + 8, m.right);
  return kDriveModuleSize;
}
inline size_t encode(const DriveAllCmd& m, uint8_t* out, size_t cap) {
  if (!detail::begin(out, cap, MsgType::DriveAll, m.seq, kDriveAllSize)) return 0;
  for (uint8_t w = 0; w < kWheels; ++w) put_f32(out + 3 + 4 * w, m.rate[w]);
  return kDriveAllSize;
}
inline size_t encode(const ClearFaultsCmd& m, uint8_t* out, size_t cap) {
  if (!detail::begin(out, cap, MsgType::ClearFaults, m.seq, kClearFaultsSize)) return 0;
  put_u16(out + 3, m.mask);
  return kClearFaultsSize;
}
inline size_t encode(const GetParamCmd& m, uint8_t* out, size_t cap) {
  if (!detail::begin(out, cap, MsgType::GetParam, m.seq, kGetParamSize)) return 0;
  out[3] = m.id;
  return kGetParamSize;
}
inline size_t encode(const SetParamCmd& m, uint8_t* out, size_t cap) {
  if (!detail::begin(out, cap, MsgType::SetParam, m.seq, kSetParamSize)) return 0;
  out[3] = m.id;
  put_f32(out + 4, m.value);
  return kSetParamSize;
}

// ---- decode ---------------------------------------------------------------

inline ParseResult decode(const uint8_t* p, size_t n, HelloCmd* out) {
  ParseResult r;
  if (!detail::check_header(p, n, MsgType::Hello, kHelloSize, &r)) return r;
  out->seq = r.seq;
  out->protocol_version = get_u16(p + 3);
  return r;
}

namespace detail {
/// Three bounded floats at offsets 3, 7, 11 (bounds as arguments, not a
/// local array: on the AVR that array would be copied from SRAM).
inline bool three_floats(const uint8_t* p, float b0, float b1, float b2, ParseResult* r, float v[3]) {
  return check_float(p, 3, b0, r, &v[0]) && check_float(p, 7, b1, r, &v[1]) &&
         check_float(p, 11, b2, r, &v[2]);
}
inline bool shape_byte(uint8_t b, ParseResult* r, Shape* s) {
  if (b >= kShapeCount) {
    *r = parse_error(Error::BadEnum, r->type, r->seq, 3);
    return false;
  }
  *s = static_cast<Shape>(b);
  return true;
}
}  // namespace detail

inline ParseResult decode(const uint8_t* p, size_t n, TwistCmd* out) {
  ParseResult r;
  if (!detail::check_header(p, n, MsgType::Twist, kTwistSize, &r)) return r;
  float v[3];
  if (!detail::three_floats(p, kMaxLinearSpeed, kMaxLinearSpeed, kMaxYawRate, &r, v)) return r;
  *out = TwistCmd{r.seq, v[0], v[1], v[2]};
  return r;
}
inline ParseResult decode(const uint8_t* p, size_t n, IcrTwistCmd* out) {
  ParseResult r;
  if (!detail::check_header(p, n, MsgType::IcrTwist, kIcrTwistSize, &r)) return r;
  float v[3];
  if (!detail::three_floats(p, kMaxGamma, kMaxLinearSpeed, kMaxYawRate, &r, v)) return r;
  *out = IcrTwistCmd{r.seq, v[0], v[1], v[2]};
  return r;
}
inline ParseResult decode(const uint8_t* p, size_t n, StopCmd* out) {
  ParseResult r;
  if (detail::check_header(p, n, MsgType::Stop, kStopSize, &r)) out->seq = r.seq;
  return r;
}
inline ParseResult decode(const uint8_t* p, size_t n, ReleaseLockCmd* out) {
  ParseResult r;
  if (detail::check_header(p, n, MsgType::ReleaseLock, kReleaseLockSize, &r)) out->seq = r.seq;
  return r;
}
inline ParseResult decode(const uint8_t* p, size_t n, ConfirmShapeCmd* out) {
  ParseResult r;
  Shape s;
  if (!detail::check_header(p, n, MsgType::ConfirmShape, kConfirmShapeSize, &r)) return r;
  if (!detail::shape_byte(p[3], &r, &s)) return r;
  *out = ConfirmShapeCmd{r.seq, s};
  return r;
}
inline ParseResult decode(const uint8_t* p, size_t n, MoveHingeCmd* out) {
  ParseResult r;
  if (!detail::check_header(p, n, MsgType::MoveHinge, kMoveHingeSize, &r)) return r;
  if (p[3] > 2) return parse_error(Error::BadEnum, r.type, r.seq, 3);
  const int16_t deg = get_i16(p + 4);
  if (deg != 0 && deg != 90 && deg != 180) return parse_error(Error::OutOfRange, r.type, r.seq, 4);
  *out = MoveHingeCmd{r.seq, p[3], deg};
  return r;
}
inline ParseResult decode(const uint8_t* p, size_t n, SetShapeCmd* out) {
  ParseResult r;
  Shape s;
  if (!detail::check_header(p, n, MsgType::SetShape, kSetShapeSize, &r)) return r;
  if (!detail::shape_byte(p[3], &r, &s)) return r;
  *out = SetShapeCmd{r.seq, s};
  return r;
}
inline ParseResult decode(const uint8_t* p, size_t n, DriveModuleCmd* out) {
  ParseResult r;
  if (!detail::check_header(p, n, MsgType::DriveModule, kDriveModuleSize, &r)) return r;
  if (p[3] >= kModules) return parse_error(Error::BadEnum, r.type, r.seq, 3);
  float left, right;
  if (!detail::check_float(p, 4, kMaxWheelRate, &r, &left)) return r;
  if (!detail::check_float(p, 8, kMaxWheelRate, &r, &right)) return r;
  *out = DriveModuleCmd{r.seq, p[3], left, right};
  return r;
}
inline ParseResult decode(const uint8_t* p, size_t n, DriveAllCmd* out) {
  ParseResult r;
  if (!detail::check_header(p, n, MsgType::DriveAll, kDriveAllSize, &r)) return r;
  DriveAllCmd m;
  m.seq = r.seq;
  for (uint8_t w = 0; w < kWheels; ++w) {
    if (!detail::check_float(p, static_cast<uint8_t>(3 + 4 * w), kMaxWheelRate, &r, &m.rate[w])) return r;
  }
  *out = m;
  return r;
}
inline ParseResult decode(const uint8_t* p, size_t n, ClearFaultsCmd* out) {
  ParseResult r;
  if (!detail::check_header(p, n, MsgType::ClearFaults, kClearFaultsSize, &r)) return r;
  *out = ClearFaultsCmd{r.seq, get_u16(p + 3)};
  return r;
}
inline ParseResult decode(const uint8_t* p, size_t n, GetParamCmd* out) {
  ParseResult r;
  ParamInfo info;
  if (!detail::check_header(p, n, MsgType::GetParam, kGetParamSize, &r)) return r;
  if (!param_info(p[3], &info)) return parse_error(Error::UnknownParam, r.type, r.seq, p[3]);
  *out = GetParamCmd{r.seq, p[3]};
  return r;
}
/// Applies the whole parameter check (check_param_value): unknown id,
/// non-finite, read-only, out of range; detail = parameter id.
inline ParseResult decode(const uint8_t* p, size_t n, SetParamCmd* out) {
  ParseResult r;
  if (!detail::check_header(p, n, MsgType::SetParam, kSetParamSize, &r)) return r;
  const float v = get_f32(p + 4);
  const Error e = check_param_value(p[3], v);
  if (e != Error::Ok) return parse_error(e, r.type, r.seq, p[3]);
  *out = SetParamCmd{r.seq, p[3], v};
  return r;
}

}  // namespace link
}  // namespace htetro
