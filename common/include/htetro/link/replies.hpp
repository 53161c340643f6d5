// Firmware -> host replies other than telemetry: HelloReply, Ack, Nack,
// ParamValue. Same conventions as commands.hpp: [type u8][seq u16] first,
// seq echoing the command answered; strict decode.
#pragma once

#include <stdint.h>
#include <string.h>

#include "htetro/link/bytes.hpp"
#include "htetro/link/codec_util.hpp"
#include "htetro/link/param_table.hpp"
#include "htetro/link/protocol.hpp"

namespace htetro {
namespace link {

/// True for the host -> firmware types of MsgType.
inline bool is_command_type(uint8_t t) {
  return t >= 0x01 && t <= 0x0D;
}

struct HelloReply {
  uint16_t seq;               ///< seq of the Hello answered
  uint16_t protocol_version;  ///< the firmware's kProtocolVersion
  uint8_t fw_major;
  uint8_t fw_minor;
  uint8_t fw_patch;
  uint32_t build_id;  ///< e.g. first 8 hex digits of the git commit
  Error status;       ///< Ok, or VersionMismatch when the Hello's version differs
};
struct Ack {
  uint16_t seq;  ///< seq of the command accepted
  uint8_t type;  ///< its type byte
};
struct Nack {
  uint16_t seq;    ///< seq of the command rejected (0 if the payload was too short to hold one)
  uint8_t type;    ///< its type byte, whatever it was
  Error error;     ///< never Error::Ok
  uint8_t detail;  ///< see Error
};
struct ParamValue {
  uint16_t seq;  ///< seq of the GetParam/SetParam answered
  uint8_t id;
  float value;  ///< value now in effect
};

inline size_t encode(const HelloReply& m, uint8_t* out, size_t cap) {
  if (!detail::begin(out, cap, MsgType::HelloReply, m.seq, kHelloReplySize)) return 0;
  put_u16(out + 3, m.protocol_version);
  out[5] = m.fw_major;
  out[6] = m.fw_minor;
  out[7] = m.fw_patch;
  put_u32(out + 8, m.build_id);
  out[12] = static_cast<uint8_t>(m.status);
  return kHelloReplySize;
}
inline size_t encode(const Ack& m, uint8_t* out, size_t cap) {
  if (!detail::begin(out, cap, MsgType::Ack, m.seq, kAckSize)) return 0;
  out[3] = m.type;
  return kAckSize;
}
inline size_t encode(const Nack& m, uint8_t* out, size_t cap) {
  if (!detail::begin(out, cap, MsgType::Nack, m.seq, kNackSize)) return 0;
  out[3] = m.type;
  out[4] = static_cast<uint8_t>(m.error);
  out[5] = m.detail;
  return kNackSize;
}
inline size_t encode(const ParamValue& m, uint8_t* out, size_t cap) {
  if (!detail::begin(out, cap, MsgType::ParamValue, m.seq, kParamValueSize)) return 0;
  out[3] = m.id;
  put_f32(out + 4, m.value);
  return kParamValueSize;
}

inline ParseResult decode(const uint8_t* p, size_t n, HelloReply* out) {
  ParseResult r;
  if (!detail::check_header(p, n, MsgType::HelloReply, kHelloReplySize, &r)) return r;
  if (p[12] >= kErrorCount) return parse_error(Error::BadEnum, r.type, r.seq, 12);
  *out = HelloReply{r.seq, get_u16(p + 3), p[5], p[6], p[7], get_u32(p + 8), static_cast<Error>(p[12])};
  return r;
}
inline ParseResult decode(const uint8_t* p, size_t n, Ack* out) {
  ParseResult r;
  if (!detail::check_header(p, n, MsgType::Ack, kAckSize, &r)) return r;
  if (!is_command_type(p[3])) return parse_error(Error::BadEnum, r.type, r.seq, 3);
  *out = Ack{r.seq, p[3]};
  return r;
}
inline ParseResult decode(const uint8_t* p, size_t n, Nack* out) {
  ParseResult r;
  if (!detail::check_header(p, n, MsgType::Nack, kNackSize, &r)) return r;
  if (p[4] == 0 || p[4] >= kErrorCount) return parse_error(Error::BadEnum, r.type, r.seq, 4);
  *out = Nack{r.seq, p[3], static_cast<Error>(p[4]), p[5]};
  return r;
}
inline ParseResult decode(const uint8_t* p, size_t n, ParamValue* out) {
  ParseResult r;
  ParamInfo info;
  if (!detail::check_header(p, n, MsgType::ParamValue, kParamValueSize, &r)) return r;
  if (!param_info(p[3], &info)) return parse_error(Error::UnknownParam, r.type, r.seq, p[3]);
  float v;
  if (!detail::check_float(p, 4, 3.0e38f, &r, &v)) return r;
  *out = ParamValue{r.seq, p[3], v};
  return r;
}

/// The NACK answering a failed parse (or a command the firmware refused).
inline Nack make_nack(const ParseResult& r) {
  return Nack{r.seq, r.type, r.error, r.detail};
}

}  // namespace link
}  // namespace htetro
