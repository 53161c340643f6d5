// Helpers shared by the message codecs: header and length checks, and float
// field checks that name the offending field in the error detail.
#pragma once

#include <stdint.h>
#include <string.h>

#include "htetro/link/bytes.hpp"
#include "htetro/link/protocol.hpp"

namespace htetro {
namespace link {
namespace detail {

/// Sequence number of a payload: bytes 1..2, or 0 when it is too short.
inline uint16_t seq_of(const uint8_t* p, size_t n) {
  return n >= 3 ? get_u16(p + 1) : 0;
}

/// Checks type byte and exact size. On failure fills *r and returns false.
inline bool check_header(const uint8_t* p, size_t n, MsgType type, size_t size, ParseResult* r) {
  const uint8_t t = static_cast<uint8_t>(type);
  const uint16_t seq = seq_of(p, n);
  if (n < 1 || p[0] != t) {
    *r = parse_error(Error::UnknownType, n >= 1 ? p[0] : 0, seq, 0);
    return false;
  }
  if (n != size) {
    *r = parse_error(Error::BadLength, t, seq, static_cast<uint8_t>(size));
    return false;
  }
  *r = parse_ok(t, seq);
  return true;
}

/// Reads the float at byte offset off of payload p and checks it is finite
/// and |v| <= bound. On failure the detail byte is off.
inline bool check_float(const uint8_t* p, uint8_t off, float bound, ParseResult* r, float* out) {
  const uint8_t field = off;
  const uint32_t bits = get_u32(p + off);
  if (!bits_finite(bits)) {
    *r = parse_error(Error::NotFinite, r->type, r->seq, field);
    return false;
  }
  const float v = float_from_bits(bits);
  if (!(v <= bound && v >= -bound)) {
    *r = parse_error(Error::OutOfRange, r->type, r->seq, field);
    return false;
  }
  *out = v;
  return true;
}

/// Writes type and seq; returns false when cap < size.
inline bool begin(uint8_t* out, size_t cap, MsgType type, uint16_t seq, size_t size) {
  if (cap < size) return false;
  out[0] = static_cast<uint8_t>(type);
  put_u16(out + 1, seq);
  return true;
}

}  // namespace detail
}  // namespace link
}  // namespace htetro
