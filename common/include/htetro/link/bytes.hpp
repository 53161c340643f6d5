// Little-endian byte packing for the link: integers and IEEE-754 float32.
//
// Contract: C++14, only <stdint.h>/<string.h>. Callers guarantee the buffer
// holds the bytes touched (the message codecs check lengths first). float is
// 32-bit IEEE-754 on every target of the project (AVR float == double == 32 bit).
#pragma once

#include <stdint.h>
#include <string.h>

namespace htetro {
namespace link {

static_assert(sizeof(float) == 4, "link floats are IEEE-754 binary32");

inline void put_u8(uint8_t* p, uint8_t v) {
  p[0] = v;
}
inline void put_u16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v & 0xFFu);
  p[1] = static_cast<uint8_t>(v >> 8);
}
inline void put_u32(uint8_t* p, uint32_t v) {
  p[0] = static_cast<uint8_t>(v & 0xFFu);
  p[1] = static_cast<uint8_t>((v >> 8) & 0xFFu);
  p[2] = static_cast<uint8_t>((v >> 16) & 0xFFu);
  p[3] = static_cast<uint8_t>(v >> 24);
}
inline void put_i16(uint8_t* p, int16_t v) {
  put_u16(p, static_cast<uint16_t>(v));
}
inline void put_i32(uint8_t* p, int32_t v) {
  put_u32(p, static_cast<uint32_t>(v));
}

/// Raw bit pattern of a float (no conversion).
inline uint32_t float_bits(float f) {
  uint32_t u;
  memcpy(&u, &f, sizeof u);
  return u;
}
inline float float_from_bits(uint32_t u) {
  float f;
  memcpy(&f, &u, sizeof f);
  return f;
}
inline void put_f32(uint8_t* p, float v) {
  put_u32(p, float_bits(v));
}

inline uint8_t get_u8(const uint8_t* p) {
  return p[0];
}
inline uint16_t get_u16(const uint8_t* p) {
  return static_cast<uint16_t>(p[0] | (static_cast<uint16_t>(p[1]) << 8));
}
inline uint32_t get_u32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}
inline int16_t get_i16(const uint8_t* p) {
  const uint16_t u = get_u16(p);
  int16_t v;
  memcpy(&v, &u, sizeof v);  // two's complement reinterpretation, no UB
  return v;
}
inline int32_t get_i32(const uint8_t* p) {
  const uint32_t u = get_u32(p);
  int32_t v;
  memcpy(&v, &u, sizeof v);
  return v;
}
inline float get_f32(const uint8_t* p) {
  return float_from_bits(get_u32(p));
}

/// True unless the bit pattern is NaN or +-inf (exponent all ones). Works on
/// the bits, so it does not depend on -ffast-math or libm.
inline bool bits_finite(uint32_t u) {
  return (u & 0x7F800000u) != 0x7F800000u;
}
inline bool is_finite(float f) {
  return bits_finite(float_bits(f));
}

}  // namespace link
}  // namespace htetro
