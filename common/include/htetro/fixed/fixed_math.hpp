// Fixed-point scalar helpers for the core's AVR tick (fixed_controller.hpp):
// binary angles, Q-format multiplies, table sin/cos and atan2.
//
// Formats (all int32 unless said):
//   Angle  binary angle, 2^32 = 2 pi (one LSB = 1.46e-9 rad); the int32
//          range is [-pi, pi), so wrapping is the integer's own overflow
//          (done in uint32: signed overflow is undefined in C++).
//   Q30    unit quantities (sin, cos, unit-vector components, ratios in [0, 1]).
//   Q16    SI quantities: m, m/s, rad/s, s, gains [1/s].
//
// Every function is plain integer C++14 (no float, no std headers), so the
// AVR build computes bit-identical results to the host build provided no
// expression depends on the width of int (16 bits on the AVR): every
// product and shift here is done on an explicitly 32- or 64-bit type.
// Right shifts of negative values are arithmetic (GCC's documented
// implementation-defined behaviour, on both targets); there are no left
// shifts of negative values.
//
// Tables (flash on the AVR): sin over a quarter turn and atan over [0, 1],
// 257 entries each, interpolated linearly with a 16-bit fraction: sin/cos
// within 5e-6, atan2 within 2e-6 rad plus the 2^-20 quantisation of its
// ratio (a 20-step restoring division): < 3e-6 rad.
#pragma once

#include <stdint.h>

#if defined(__AVR__)
#include <avr/pgmspace.h>
#define HTETRO_FIXED_FLASH PROGMEM
#else
#define HTETRO_FIXED_FLASH
#endif

namespace htetro {
namespace fixed {

typedef int32_t Angle;

constexpr int32_t kQ30One = 1L << 30;
constexpr int32_t kQ16One = 1L << 16;
constexpr Angle kAngleQuarter = 1L << 30;  ///< pi / 2
constexpr int32_t kInt32Max = 0x7FFFFFFFL;
constexpr int32_t kInt32Min = -kInt32Max - 1;  // avr-libc needs __STDC_LIMIT_MACROS for kInt32Min

/// a + b and a - b with binary-angle wrap-around.
inline Angle angle_add(Angle a, Angle b) {
  return static_cast<Angle>(static_cast<uint32_t>(a) + static_cast<uint32_t>(b));
}
inline Angle angle_sub(Angle a, Angle b) {
  return static_cast<Angle>(static_cast<uint32_t>(a) - static_cast<uint32_t>(b));
}
/// An angle folded to a line direction, [-pi/2, pi/2).
inline Angle angle_half_wrap(Angle a) {
  return static_cast<Angle>(static_cast<uint32_t>(a) << 1) >> 1;
}
/// |a| for an angle, saturating -pi to the largest positive angle.
inline Angle angle_abs(Angle a) {
  return a < 0 ? (a == kInt32Min ? kInt32Max : -a) : a;
}

/// a * b for 16-bit operands, the full 32-bit product. On the AVR four MUL
/// instructions (~14 cycles): avr-gcc 5.4 at -Os calls the 32 x 32
/// __mulsi3 for this expression instead.
#if defined(__GNUC__)
#define HTETRO_FIXED_INLINE inline __attribute__((always_inline))
#else
#define HTETRO_FIXED_INLINE inline
#endif

HTETRO_FIXED_INLINE uint32_t mul16(uint16_t a, uint16_t b) {
#if defined(__AVR__)
  uint32_t r;
  __asm__(
      "mul %A1, %A2\n\t"
      "movw %A0, r0\n\t"
      "mul %B1, %B2\n\t"
      "movw %C0, r0\n\t"
      "mul %A1, %B2\n\t"
      "add %B0, r0\n\t"
      "adc %C0, r1\n\t"
      "clr r1\n\t"
      "adc %D0, r1\n\t"
      "mul %B1, %A2\n\t"
      "add %B0, r0\n\t"
      "adc %C0, r1\n\t"
      "clr r1\n\t"
      "adc %D0, r1\n\t"
      : "=&r"(r)
      : "r"(a), "r"(b)
      : "r0");
  return r;
#else
  return static_cast<uint32_t>(a) * b;
#endif
}

/// a * b for unsigned 32-bit operands as a 64-bit (hi, lo) pair, from four
/// 16 x 16 -> 32 products (avr-gcc's 64-bit multiply and shifts are library
/// loops ~10x slower).
HTETRO_FIXED_INLINE void umul32(uint32_t a, uint32_t b, uint32_t* hi, uint32_t* lo) {
#if defined(__AVR__)
  // Column by column (byte k of the product from the MULs with i + j = k):
  // each MUL adds into bytes k, k + 1 and its carry into byte k + 2, which
  // holds only carries then (< 5), so no carry ripples further: ~85 cycles
  // (a carry rippled to the top after every MUL: ~120), no stack spills.
  uint32_t l, h;
  uint8_t zero;
  __asm__(
      "clr %2\n\t"
      "mul %A3, %A4\n\t"
      "movw %A0, r0\n\t"
      "clr %C0\n\t"
      "clr %D0\n\t"
      "clr %A1\n\t"
      "clr %B1\n\t"
      "clr %C1\n\t"
      "clr %D1\n\t"
      "mul %A3, %B4\n\t"
      "add %B0, r0\n\t"
      "adc %C0, r1\n\t"
      "adc %D0, %2\n\t"
      "mul %B3, %A4\n\t"
      "add %B0, r0\n\t"
      "adc %C0, r1\n\t"
      "adc %D0, %2\n\t"
      "mul %A3, %C4\n\t"
      "add %C0, r0\n\t"
      "adc %D0, r1\n\t"
      "adc %A1, %2\n\t"
      "mul %B3, %B4\n\t"
      "add %C0, r0\n\t"
      "adc %D0, r1\n\t"
      "adc %A1, %2\n\t"
      "mul %C3, %A4\n\t"
      "add %C0, r0\n\t"
      "adc %D0, r1\n\t"
      "adc %A1, %2\n\t"
      "mul %A3, %D4\n\t"
      "add %D0, r0\n\t"
      "adc %A1, r1\n\t"
      "adc %B1, %2\n\t"
      "mul %B3, %C4\n\t"
      "add %D0, r0\n\t"
      "adc %A1, r1\n\t"
      "adc %B1, %2\n\t"
      "mul %C3, %B4\n\t"
      "add %D0, r0\n\t"
      "adc %A1, r1\n\t"
      "adc %B1, %2\n\t"
      "mul %D3, %A4\n\t"
      "add %D0, r0\n\t"
      "adc %A1, r1\n\t"
      "adc %B1, %2\n\t"
      "mul %B3, %D4\n\t"
      "add %A1, r0\n\t"
      "adc %B1, r1\n\t"
      "adc %C1, %2\n\t"
      "mul %C3, %C4\n\t"
      "add %A1, r0\n\t"
      "adc %B1, r1\n\t"
      "adc %C1, %2\n\t"
      "mul %D3, %B4\n\t"
      "add %A1, r0\n\t"
      "adc %B1, r1\n\t"
      "adc %C1, %2\n\t"
      "mul %C3, %D4\n\t"
      "add %B1, r0\n\t"
      "adc %C1, r1\n\t"
      "adc %D1, %2\n\t"
      "mul %D3, %C4\n\t"
      "add %B1, r0\n\t"
      "adc %C1, r1\n\t"
      "adc %D1, %2\n\t"
      "mul %D3, %D4\n\t"
      "add %C1, r0\n\t"
      "adc %D1, r1\n\t"
      "clr r1\n\t"
      : "=&r"(l), "=&r"(h), "=&r"(zero)
      : "r"(a), "r"(b)
      : "r0");
  *hi = h;
  *lo = l;
#else
  const uint16_t a0 = static_cast<uint16_t>(a), a1 = static_cast<uint16_t>(a >> 16);
  const uint16_t b0 = static_cast<uint16_t>(b), b1 = static_cast<uint16_t>(b >> 16);
  const uint32_t p00 = mul16(a0, b0);
  const uint32_t p01 = mul16(a0, b1);
  const uint32_t p10 = mul16(a1, b0);
  const uint32_t p11 = mul16(a1, b1);
  const uint32_t mid = p01 + p10;
  const uint32_t mid_carry = mid < p01 ? 0x10000UL : 0u;  // carry out of the middle sum: bit 48
  const uint32_t l = p00 + (mid << 16);
  *hi = p11 + (mid >> 16) + mid_carry + (l < p00 ? 1u : 0u);
  *lo = l;
#endif
}

/// floor(a * b / 2^S) for a 16-bit signed b, S in 14..16 (|a b| < 2^47, so
/// the result fits int32 whenever |b| <= 2^S). The fast multiply of the
/// tick: unit quantities in Q15 (q15()), dt and small gains in 16 bits. On
/// the AVR eight unsigned MULs and the two's-complement corrections (-a's
/// sign: - b 2^16, -b's sign: - a), ~60 cycles inline with no call or
/// register saves (mul_shift<S>: ~300 with its call). Unsigned MUL only: the
/// FMULS form gave wrong results under simavr.
template <uint8_t S>
HTETRO_FIXED_INLINE int32_t mul_s16(int32_t a, int16_t b) {
  static_assert(S >= 14 && S <= 16, "mul_s16: 14 <= S <= 16");
#if defined(__AVR__)
  int32_t r;  // bits 16..47 of the 48-bit product, then shifted to bits S..S+31
  uint8_t low, zero;
  __asm__(
      "clr %2\n\t"
      "mul %A3, %A4\n\t"
      "mov %1, r1\n\t"
      "clr %A0\n\t"
      "clr %B0\n\t"
      "clr %C0\n\t"
      "clr %D0\n\t"
      "mul %B3, %A4\n\t"
      "add %1, r0\n\t"
      "adc %A0, r1\n\t"
      "mul %A3, %B4\n\t"
      "add %1, r0\n\t"
      "adc %A0, r1\n\t"
      "adc %B0, %2\n\t"
      "mul %C3, %A4\n\t"
      "add %A0, r0\n\t"
      "adc %B0, r1\n\t"
      "adc %C0, %2\n\t"
      "mul %B3, %B4\n\t"
      "add %A0, r0\n\t"
      "adc %B0, r1\n\t"
      "adc %C0, %2\n\t"
      "mul %D3, %A4\n\t"
      "add %B0, r0\n\t"
      "adc %C0, r1\n\t"
      "adc %D0, %2\n\t"
      "mul %C3, %B4\n\t"
      "add %B0, r0\n\t"
      "adc %C0, r1\n\t"
      "adc %D0, %2\n\t"
      "mul %D3, %B4\n\t"
      "add %C0, r0\n\t"
      "adc %D0, r1\n\t"
      "clr r1\n\t"
      "sbrs %D3, 7\n\t"
      "rjmp 1f\n\t"
      "sub %C0, %A4\n\t"
      "sbc %D0, %B4\n\t"
      "1:\n\t"
      "sbrs %B4, 7\n\t"
      "rjmp 2f\n\t"
      "sub %A0, %A3\n\t"
      "sbc %B0, %B3\n\t"
      "sbc %C0, %C3\n\t"
      "sbc %D0, %D3\n\t"
      "2:\n\t"
      : "=&r"(r), "=&r"(low), "=&r"(zero)
      : "r"(a), "r"(b)
      : "r0");
  // Bits 16 - S.. of the low byte (bit 15, then bit 14) shifted in.
  if (S <= 15) {
    __asm__("lsl %1\n\trol %A0\n\trol %B0\n\trol %C0\n\trol %D0" : "+r"(r), "+r"(low));
  }
  if (S == 14) {
    __asm__("lsl %1\n\trol %A0\n\trol %B0\n\trol %C0\n\trol %D0" : "+r"(r), "+r"(low));
  }
  return r;
#else
  return static_cast<int32_t>((static_cast<int64_t>(a) * b) >> S);
#endif
}

/// A Q30 unit quantity in [-1, 1] as Q15 for mul_s16<15>: 1 saturates to
/// 32767 / 32768 (-3e-5).
HTETRO_FIXED_INLINE int16_t q15(int32_t q30) {
  if (q30 >= kQ30One) return 32767;
  // q30 >> 15 from the top three bytes (a 32-bit shift by 15 is a bit loop
  // under avr-gcc 5.4).
  const uint32_t u = static_cast<uint32_t>(q30);
  return static_cast<int16_t>(
      static_cast<uint16_t>((static_cast<uint16_t>(u >> 16) << 1) | (static_cast<uint8_t>(u >> 8) >> 7)));
}

inline uint32_t magnitude(int32_t a) {
  return a < 0 ? 0u - static_cast<uint32_t>(a) : static_cast<uint32_t>(a);
}

/// Hides a value from the optimiser (no code): keeps avr-gcc from fusing a
/// byte extraction and a small shift back into one 32-bit shift.
template <typename T>
inline T opaque(T x) {
#if defined(__AVR__)
  __asm__("" : "+r"(x));
#endif
  return x;
}

/// x >> N, x << N (16 bits) and x >> N (8 bits) for a constant N, the bit
/// steps unrolled: avr-gcc 5.4 at -Os compiles a 16-bit shift by more than
/// two (and an 8-bit one, promoted to int) as a loop of single-bit steps
/// (~5 cycles a bit against 2; cos_q30's three shifts by 6 cost ~100).
template <uint8_t N>
HTETRO_FIXED_INLINE uint16_t shr16(uint16_t x) {
  static_assert(N < 16, "shr16: N < 16");
#if defined(__AVR__)
  if (N >= 8) x = static_cast<uint16_t>(static_cast<uint8_t>(x >> 8));  // a byte move
  if (N & 4)
    __asm__("lsr %B0\n\tror %A0\n\tlsr %B0\n\tror %A0\n\tlsr %B0\n\tror %A0\n\tlsr %B0\n\tror %A0" : "+r"(x));
  if (N & 2) __asm__("lsr %B0\n\tror %A0\n\tlsr %B0\n\tror %A0" : "+r"(x));
  if (N & 1) __asm__("lsr %B0\n\tror %A0" : "+r"(x));
  return x;
#else
  return static_cast<uint16_t>(x >> N);
#endif
}
template <uint8_t N>
HTETRO_FIXED_INLINE uint16_t shl16(uint16_t x) {
  static_assert(N < 16, "shl16: N < 16");
#if defined(__AVR__)
  if (N >= 8) x = static_cast<uint16_t>(static_cast<uint16_t>(static_cast<uint8_t>(x)) << 8);  // a byte move
  if (N & 4)
    __asm__("lsl %A0\n\trol %B0\n\tlsl %A0\n\trol %B0\n\tlsl %A0\n\trol %B0\n\tlsl %A0\n\trol %B0" : "+r"(x));
  if (N & 2) __asm__("lsl %A0\n\trol %B0\n\tlsl %A0\n\trol %B0" : "+r"(x));
  if (N & 1) __asm__("lsl %A0\n\trol %B0" : "+r"(x));
  return x;
#else
  return static_cast<uint16_t>(x << N);
#endif
}
template <uint8_t N>
HTETRO_FIXED_INLINE uint8_t shr8(uint8_t x) {
  static_assert(N < 8, "shr8: N < 8");
#if defined(__AVR__)
  if (N & 4) __asm__("lsr %0\n\tlsr %0\n\tlsr %0\n\tlsr %0" : "+r"(x));
  if (N & 2) __asm__("lsr %0\n\tlsr %0" : "+r"(x));
  if (N & 1) __asm__("lsr %0" : "+r"(x));
  return x;
#else
  return static_cast<uint8_t>(x >> N);
#endif
}

/// (uint16_t)(x >> S) for a constant S, from x's bytes: avr-gcc 5.4
/// compiles a 32-bit shift by a constant as a loop of single-bit shifts
/// (x >> 22 alone ~150 cycles); here at most one byte move and unrolled
/// 16- and 8-bit shifts by < 8 (and for S < 16 the byte shifted in from above).
template <uint8_t S>
HTETRO_FIXED_INLINE uint16_t bits16(uint32_t x) {
  static_assert(S <= 16 + 15, "bits16: S < 32");
  if (S >= 24) return shr8<((S - 24) & 7)>(opaque(static_cast<uint8_t>(x >> 24)));
  if (S >= 16) return shr16<((S - 16) & 15)>(opaque(static_cast<uint16_t>(x >> 16)));
  if (S >= 8) {
    const uint16_t mid = shr16<((S - 8) & 7)>(opaque(static_cast<uint16_t>(x >> 8)));
    const uint16_t top = shl16<((24 - S) & 15)>(static_cast<uint16_t>(opaque(static_cast<uint8_t>(x >> 24))));
    return S == 8 ? mid : static_cast<uint16_t>(mid | top);
  }
  const uint16_t mid = shl16<((8 - S) & 15)>(opaque(static_cast<uint16_t>(x >> 8)));
  return static_cast<uint16_t>(mid | shr8<(S & 7)>(static_cast<uint8_t>(x)));
}

/// (hi:lo) >> S, low 32 bits, 1 <= S <= 32. The low word's shift starts from
/// its top byte or half: avr-gcc 5.4 compiles a 32-bit shift by a constant
/// as a loop of single-bit shifts (lo >> 30 alone ~150 cycles).
template <uint8_t S>
inline uint32_t shift_pair(uint32_t hi, uint32_t lo) {
  if (S == 32) return hi;
#if defined(__AVR__)
  if (S > 24) {
    // hi and the low word's top byte shifted left together 32 - S < 8 times
    // (five cycles each; the compiled shifts are loops of ~7 a bit on both
    // words: ~45 cycles for S = 30).
    uint32_t r = hi;
    uint8_t x = static_cast<uint8_t>(lo >> 24);
    for (uint8_t k = 0; k < static_cast<uint8_t>(32 - S); ++k) {
      __asm__("lsl %1\n\trol %A0\n\trol %B0\n\trol %C0\n\trol %D0" : "+r"(r), "+r"(x));
    }
    return r;
  }
#endif
  const uint32_t top = hi << ((32 - S) & 31);
  if (S >= 24)
    return top | static_cast<uint32_t>(
                     static_cast<uint8_t>(opaque(static_cast<uint8_t>(lo >> 24)) >> ((S - 24) & 7)));
  if (S >= 16)
    return top | static_cast<uint32_t>(
                     static_cast<uint16_t>(opaque(static_cast<uint16_t>(lo >> 16)) >> ((S - 16) & 15)));
  return top | (lo >> (S & 31));
}

/// (a * b) / 2^S rounded toward zero, 1 <= S <= 32; the result must fit
/// int32. The shifts are compile-time (byte moves on the AVR for S = 8, 16,
/// 24, 32).
template <uint8_t S>
inline int32_t mul_shift(int32_t a, int32_t b) {
  static_assert(S >= 1 && S <= 32, "mul_shift: 1 <= S <= 32");
  uint32_t hi, lo;
  umul32(magnitude(a), magnitude(b), &hi, &lo);
  const uint32_t r = shift_pair<S>(hi, lo);
  return ((a < 0) != (b < 0)) ? static_cast<int32_t>(0u - r) : static_cast<int32_t>(r);
}
/// mul_shift<S>, saturated to +-(2^31 - 1) when the result does not fit.
template <uint8_t S>
inline int32_t mul_shift_sat(int32_t a, int32_t b) {
  static_assert(S >= 1 && S < 32, "mul_shift_sat: 1 <= S < 32");
  uint32_t hi, lo;
  umul32(magnitude(a), magnitude(b), &hi, &lo);
  const uint32_t shifted = shift_pair<S>(hi, lo);
  const bool fits = (hi >> (S & 31)) == 0 && (shifted & 0x80000000UL) == 0;
  const uint32_t r = fits ? shifted : 0x7FFFFFFFUL;
  return ((a < 0) != (b < 0)) ? static_cast<int32_t>(0u - r) : static_cast<int32_t>(r);
}
inline int32_t mul_q30(int32_t a, int32_t b) {
  return mul_shift<30>(a, b);
}

/// mul_shift<S> (a * b / 2^S rounded toward zero, the low 32 bits; the
/// caller keeps the result in range), 16 <= S <= 32, inline: umul32's
/// sixteen MULs on the raw bits, the two's-complement corrections on the
/// high word (a < 0: - b 2^32, b < 0: - a 2^32), 2^S - 1 added to a
/// negative product (toward zero), then byte-aligned shifts: ~170 cycles
/// with no call, register saves or magnitudes (mul_shift<S>: ~350).
template <uint8_t S>
HTETRO_FIXED_INLINE int32_t mul_s32(int32_t a, int32_t b) {
  static_assert(S >= 16 && S <= 32, "mul_s32: 16 <= S <= 32");
#if defined(__AVR__)
  uint32_t hi, lo;
  umul32(static_cast<uint32_t>(a), static_cast<uint32_t>(b), &hi, &lo);
  if (a < 0) hi -= static_cast<uint32_t>(b);
  if (b < 0) hi -= static_cast<uint32_t>(a);
  if ((a < 0) != (b < 0)) {
    const uint32_t mask = S == 32 ? 0xFFFFFFFFUL : ((1UL << (S & 31)) - 1u);
    const uint32_t l2 = lo + mask;
    hi += l2 < lo ? 1u : 0u;
    lo = l2;
  }
  return static_cast<int32_t>(shift_pair<S>(hi, lo));
#else
  return static_cast<int32_t>((static_cast<int64_t>(a) * b) / (static_cast<int64_t>(1) << S));
#endif
}
inline int32_t mul_q16(int32_t a, int32_t b) {
  return mul_shift<16>(a, b);
}

#if defined(__GNUC__)
#define HTETRO_FIXED_NOINLINE __attribute__((noinline))
#else
#define HTETRO_FIXED_NOINLINE
#endif
/// floor(a b / 2^30) (rounded down; the caller keeps the result in range),
/// out of line: the lambda rule's and the scales' twenty call sites share
/// one copy (inline, ~400 B of flash each). Rounded down rather than toward
/// zero as mul_s32<30>: no sticky test of the low 30 bits (~20 cycles of
/// ~120 a call, ~90 calls in a lambda tick); the results differ by one Q30
/// LSB (1e-9) on negative inexact products. Out of range: the low 32 bits
/// of floor(a b / 2^30) on every target.
#if defined(__AVR__)
// Hand-written (naked: the compiled forms moved a into call-saved registers
// and pushed four to eight of them, ~30 cycles of ~110 a call). avr-gcc's
// ABI: a in r22..r25, b in r18..r21, the result in r22..r25; r26, r27, r30,
// r31 and r0 are free to clobber, r1 must be zero on return. Column by
// column as umul32 (byte k + 2 holds only carries while column k adds),
// but byte 0 of the product is never stored, bytes 1..3 rotate through the
// four free registers, and byte 3 waits on the stack while bytes 4..7 take
// the two's-complement corrections (a's sign: - b 2^32, b's sign: - a 2^32)
// and columns 4..6 (a0, b0 free then: a0 is the zero; the corrections left
// any value in bytes 6, 7, so column 4's carries ripple to byte 7). Bits
// 30..61 by two 5-byte shifts.
__attribute__((naked, noinline)) inline int32_t mul_q30_shared(int32_t, int32_t) {
  __asm__ volatile(
      // column 0: byte 1 -> r30; byte 2 r31, byte 3 r27, zero r26
      "mul r22, r18\n\t"
      "mov r30, r1\n\t"
      "clr r31\n\t"
      "clr r27\n\t"
      "clr r26\n\t"
      // column 1 -> bytes 1, 2, carry 3
      "mul r22, r19\n\t"
      "add r30, r0\n\t"
      "adc r31, r1\n\t"
      "adc r27, r26\n\t"
      "mul r23, r18\n\t"
      "add r30, r0\n\t"
      "adc r31, r1\n\t"
      "adc r27, r26\n\t"
      // column 2 -> bytes 2, 3, carry 4 (r26); zero r30 (byte 1 done)
      "clr r30\n\t"
      "mul r22, r20\n\t"
      "add r31, r0\n\t"
      "adc r27, r1\n\t"
      "adc r26, r30\n\t"
      "mul r23, r19\n\t"
      "add r31, r0\n\t"
      "adc r27, r1\n\t"
      "adc r26, r30\n\t"
      "mul r24, r18\n\t"
      "add r31, r0\n\t"
      "adc r27, r1\n\t"
      "adc r26, r30\n\t"
      // column 3 -> bytes 3, 4, carry 5 (r30); zero r31 (byte 2 done)
      "clr r31\n\t"
      "mul r22, r21\n\t"
      "add r27, r0\n\t"
      "adc r26, r1\n\t"
      "adc r30, r31\n\t"
      "mul r23, r20\n\t"
      "add r27, r0\n\t"
      "adc r26, r1\n\t"
      "adc r30, r31\n\t"
      "mul r24, r19\n\t"
      "add r27, r0\n\t"
      "adc r26, r1\n\t"
      "adc r30, r31\n\t"
      "mul r25, r18\n\t"
      "add r27, r0\n\t"
      "adc r26, r1\n\t"
      "adc r30, r31\n\t"
      // byte 3 to the stack; bytes 4..7 in r26, r27, r30, r31
      "push r27\n\t"
      "mov r27, r30\n\t"
      "clr r30\n\t"
      "sbrs r25, 7\n\t"
      "rjmp 1f\n\t"
      "sub r26, r18\n\t"
      "sbc r27, r19\n\t"
      "sbc r30, r20\n\t"
      "sbc r31, r21\n\t"
      "1:\n\t"
      "sbrs r21, 7\n\t"
      "rjmp 2f\n\t"
      "sub r26, r22\n\t"
      "sbc r27, r23\n\t"
      "sbc r30, r24\n\t"
      "sbc r31, r25\n\t"
      "2:\n\t"
      "clr r22\n\t"
      // column 4 -> bytes 4, 5, carries 6, 7
      "mul r23, r21\n\t"
      "add r26, r0\n\t"
      "adc r27, r1\n\t"
      "adc r30, r22\n\t"
      "adc r31, r22\n\t"
      "mul r24, r20\n\t"
      "add r26, r0\n\t"
      "adc r27, r1\n\t"
      "adc r30, r22\n\t"
      "adc r31, r22\n\t"
      "mul r25, r19\n\t"
      "add r26, r0\n\t"
      "adc r27, r1\n\t"
      "adc r30, r22\n\t"
      "adc r31, r22\n\t"
      // column 5 -> bytes 5, 6, carry 7
      "mul r24, r21\n\t"
      "add r27, r0\n\t"
      "adc r30, r1\n\t"
      "adc r31, r22\n\t"
      "mul r25, r20\n\t"
      "add r27, r0\n\t"
      "adc r30, r1\n\t"
      "adc r31, r22\n\t"
      // column 6 -> bytes 6, 7 (modulo 2^32: what leaves byte 7 is dropped)
      "mul r25, r21\n\t"
      "add r30, r0\n\t"
      "adc r31, r1\n\t"
      "clr r1\n\t"
      // bits 30..61: bytes 3..7 shifted left twice, the top four returned
      "pop r0\n\t"
      "lsl r0\n\t"
      "rol r26\n\t"
      "rol r27\n\t"
      "rol r30\n\t"
      "rol r31\n\t"
      "lsl r0\n\t"
      "rol r26\n\t"
      "rol r27\n\t"
      "rol r30\n\t"
      "rol r31\n\t"
      "movw r22, r26\n\t"
      "movw r24, r30\n\t"
      "ret\n\t");
}
#else
HTETRO_FIXED_NOINLINE inline int32_t mul_q30_shared(int32_t a, int32_t b) {
  return static_cast<int32_t>((static_cast<int64_t>(a) * b) >> 30);
}
#endif

/// ax^2 + ay^2 >= r^2 for ax, ay < r < 2^31, exactly: at_least's slow path,
/// out of line (three 64-bit products; the moving ticks rarely get here).
HTETRO_FIXED_NOINLINE inline bool at_least_products(uint32_t ax, uint32_t ay, uint32_t r) {
  if (ax + ay < r) return false;  // |(a, b)| <= |a| + |b| (no overflow: both < r < 2^32 / 2)
  uint32_t h1, l1, h2, l2, hr, lr;
  umul32(ax, ax, &h1, &l1);
  umul32(ay, ay, &h2, &l2);
  umul32(r, r, &hr, &lr);
  const uint32_t l = l1 + l2;
  const uint32_t h = h1 + h2 + (l < l1 ? 1u : 0u);
  return h > hr || (h == hr && l >= lr);
}
/// a^2 + b^2 >= r^2, exactly (r >= 0). The common answer, a component at
/// least r, inline (the call and its register saves were ~110 cycles, four
/// a tick); the products out of line.
HTETRO_FIXED_INLINE bool at_least(int32_t a, int32_t b, uint32_t r) {
  const uint32_t ax = magnitude(a), ay = magnitude(b);
  if (ax >= r || ay >= r) return true;
  return at_least_products(ax, ay, r);
}

/// a * b < c * d for non-negative operands (exact, 64-bit products).
inline bool product_less(uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  uint32_t h1, l1, h2, l2;
  umul32(a, b, &h1, &l1);
  umul32(c, d, &h2, &l2);
  return h1 < h2 || (h1 == h2 && l1 < l2);
}

inline int32_t clamp32(int32_t x, int32_t lo, int32_t hi) {
  return x < lo ? lo : (x > hi ? hi : x);
}
inline int32_t abs32(int32_t x) {
  return x < 0 ? -x : x;
}
inline int32_t min32(int32_t a, int32_t b) {
  return a < b ? a : b;
}
inline int32_t max32(int32_t a, int32_t b) {
  return a > b ? a : b;
}
/// a + b saturated to +-(2^31 - 1) (the overflow from the signs, no int64).
HTETRO_FIXED_INLINE int32_t sat_add32(int32_t a, int32_t b) {
  const uint32_t r = static_cast<uint32_t>(a) + static_cast<uint32_t>(b);
  const bool overflow = ((a < 0) == (b < 0)) && ((static_cast<int32_t>(r) < 0) != (a < 0));
  if (overflow) return a < 0 ? -kInt32Max : kInt32Max;
  return static_cast<int32_t>(r);
}
/// Saturates a 64-bit value to int32.
inline int32_t sat32(int64_t x) {
  return x > kInt32Max ? kInt32Max : (x < kInt32Min ? kInt32Min : static_cast<int32_t>(x));
}

/// floor(num 2^bits / den) for 0 <= num < den < 2^31 and bits <= 32 by
/// restoring division (bits steps of shift-compare-subtract: the same bits
/// on every target, no library division). On the AVR the loop in asm, the
/// quotient bits shifted in inverted from the compare's carry: ~18 cycles a
/// step (the compiled loop ~21).
HTETRO_FIXED_INLINE uint32_t fraction_bits(uint32_t num, uint32_t den, uint8_t bits) {
#if defined(__AVR__)
  if (bits == 0) return 0;
  uint32_t q;
  uint8_t steps = bits;
  if (bits <= 24 && den < (1UL << 23)) {
    // The remainder stays below den < 2^23, shifted below 2^24, and the
    // quotient has at most 24 bits: the same steps on three bytes (~15
    // cycles a step; atan2's ratios of components below 0.5 m/s in Q24).
    __asm__(
        "clr %A0\n\t"
        "clr %B0\n\t"
        "clr %C0\n\t"
        "1:\n\t"
        "lsl %A1\n\t"
        "rol %B1\n\t"
        "rol %C1\n\t"
        "cp %A1, %A3\n\t"
        "cpc %B1, %B3\n\t"
        "cpc %C1, %C3\n\t"
        "brcs 2f\n\t"
        "sub %A1, %A3\n\t"
        "sbc %B1, %B3\n\t"
        "sbc %C1, %C3\n\t"
        "2:\n\t"
        "rol %A0\n\t"
        "rol %B0\n\t"
        "rol %C0\n\t"
        "dec %2\n\t"
        "brne 1b\n\t"
        : "=&r"(q), "+r"(num), "+r"(steps)
        : "r"(den));
    // As below; the top byte (never written) is masked off (bits <= 24).
    return ~q & ((1UL << (bits & 31)) - 1u);
  }
  __asm__(
      "clr %A0\n\t"
      "clr %B0\n\t"
      "clr %C0\n\t"
      "clr %D0\n\t"
      "1:\n\t"
      "lsl %A1\n\t"
      "rol %B1\n\t"
      "rol %C1\n\t"
      "rol %D1\n\t"
      "cp %A1, %A3\n\t"
      "cpc %B1, %B3\n\t"
      "cpc %C1, %C3\n\t"
      "cpc %D1, %D3\n\t"
      "brcs 2f\n\t"
      "sub %A1, %A3\n\t"
      "sbc %B1, %B3\n\t"
      "sbc %C1, %C3\n\t"
      "sbc %D1, %D3\n\t"
      "2:\n\t"
      "rol %A0\n\t"
      "rol %B0\n\t"
      "rol %C0\n\t"
      "rol %D0\n\t"
      "dec %2\n\t"
      "brne 1b\n\t"
      : "=&r"(q), "+r"(num), "+r"(steps)
      : "r"(den));
  // The carry was set where the bit is 0; above the quotient's bits only 1s
  // came in (the register started at 0, complemented now).
  q = ~q;
  return bits >= 32 ? q : q & ((1UL << (bits & 31)) - 1u);
#else
  uint32_t r = 0;
  for (uint8_t k = 0; k < bits; ++k) {
    num <<= 1;
    r <<= 1;
    if (num >= den) {
      num -= den;
      r |= 1u;
    }
  }
  return r;
#endif
}

/// clamp(num / den, 0, 1) in Q30 for den > 0 (30-step restoring division).
inline int32_t ratio_q30(int32_t num, int32_t den) {
  if (num >= den) return kQ30One;
  if (num <= 0) return 0;
  return static_cast<int32_t>(fraction_bits(static_cast<uint32_t>(num), static_cast<uint32_t>(den), 30));
}

template <typename Tag = void>
struct Tables {
  static const int32_t sin_quarter[257];  ///< sin(i pi/512), Q30
  static const int32_t atan_unit[257];    ///< atan(i / 256), Angle
  static const int32_t inv_hypot[257];    ///< 1 / sqrt(1 + (i / 256)^2) = cos(atan(i / 256)), Q30
};

template <typename Tag>
const int32_t Tables<Tag>::inv_hypot[257] HTETRO_FIXED_FLASH = {
    1073741824L, 1073733632L, 1073709057L, 1073668104L, 1073610776L, 1073537083L, 1073447033L, 1073340641L,
    1073217920L, 1073078886L, 1072923560L, 1072751962L, 1072564116L, 1072360048L, 1072139785L, 1071903357L,
    1071650796L, 1071382137L, 1071097417L, 1070796674L, 1070479948L, 1070147283L, 1069798723L, 1069434316L,
    1069054110L, 1068658156L, 1068246509L, 1067819221L, 1067376351L, 1066917958L, 1066444103L, 1065954848L,
    1065450257L, 1064930399L, 1064395340L, 1063845151L, 1063279905L, 1062699675L, 1062104536L, 1061494566L,
    1060869843L, 1060230449L, 1059576465L, 1058907974L, 1058225064L, 1057527819L, 1056816329L, 1056090684L,
    1055350975L, 1054597294L, 1053829736L, 1053048397L, 1052253372L, 1051444761L, 1050622662L, 1049787177L,
    1048938407L, 1048076454L, 1047201424L, 1046313422L, 1045412553L, 1044498926L, 1043572647L, 1042633828L,
    1041682578L, 1040719008L, 1039743230L, 1038755357L, 1037755503L, 1036743782L, 1035720310L, 1034685203L,
    1033638576L, 1032580548L, 1031511236L, 1030430759L, 1029339235L, 1028236784L, 1027123526L, 1025999582L,
    1024865073L, 1023720119L, 1022564842L, 1021399364L, 1020223809L, 1019038297L, 1017842952L, 1016637896L,
    1015423254L, 1014199148L, 1012965702L, 1011723039L, 1010471282L, 1009210557L, 1007940985L, 1006662691L,
    1005375799L, 1004080432L, 1002776713L, 1001464766L, 1000144713L, 998816679L,  997480786L,  996137156L,
    994785912L,  993427177L,  992061071L,  990687716L,  989307235L,  987919747L,  986525373L,  985124233L,
    983716448L,  982302136L,  980881416L,  979454407L,  978021226L,  976581991L,  975136819L,  973685827L,
    972229129L,  970766843L,  969299081L,  967825958L,  966347588L,  964864084L,  963375557L,  961882120L,
    960383883L,  958880957L,  957373451L,  955861474L,  954345134L,  952824539L,  951299795L,  949771008L,
    948238283L,  946701726L,  945161439L,  943617526L,  942070088L,  940519227L,  938965043L,  937407637L,
    935847107L,  934283551L,  932717066L,  931147750L,  929575697L,  928001002L,  926423759L,  924844061L,
    923262001L,  921677670L,  920091157L,  918502554L,  916911948L,  915319428L,  913725080L,  912128991L,
    910531246L,  908931929L,  907331124L,  905728913L,  904125379L,  902520602L,  900914662L,  899307638L,
    897699609L,  896090651L,  894480842L,  892870257L,  891258971L,  889647058L,  888034590L,  886421640L,
    884808279L,  883194577L,  881580605L,  879966430L,  878352121L,  876737744L,  875123366L,  873509052L,
    871894866L,  870280872L,  868667133L,  867053711L,  865440666L,  863828060L,  862215951L,  860604398L,
    858993459L,  857383191L,  855773651L,  854164893L,  852556972L,  850949943L,  849343858L,  847738769L,
    846134728L,  844531786L,  842929993L,  841329398L,  839730049L,  838131995L,  836535281L,  834939955L,
    833346062L,  831753647L,  830162753L,  828573425L,  826985705L,  825399634L,  823815255L,  822232607L,
    820651732L,  819072667L,  817495451L,  815920123L,  814346719L,  812775277L,  811205831L,  809638419L,
    808073073L,  806509828L,  804948718L,  803389776L,  801833033L,  800278521L,  798726272L,  797176315L,
    795628681L,  794083398L,  792540496L,  791000003L,  789461945L,  787926351L,  786393246L,  784862657L,
    783334608L,  781809126L,  780286233L,  778765954L,  777248313L,  775733331L,  774221032L,  772711437L,
    771204567L,  769700443L,  768199086L,  766700516L,  765204751L,  763711812L,  762221715L,  760734481L,
    759250125L,
};

template <typename Tag>
const int32_t Tables<Tag>::sin_quarter[257] HTETRO_FIXED_FLASH = {
    0L,          6588356L,    13176464L,   19764076L,   26350943L,   32936819L,   39521455L,   46104602L,
    52686014L,   59265442L,   65842639L,   72417357L,   78989349L,   85558366L,   92124163L,   98686491L,
    105245103L,  111799753L,  118350194L,  124896179L,  131437462L,  137973796L,  144504935L,  151030634L,
    157550647L,  164064728L,  170572633L,  177074115L,  183568930L,  190056834L,  196537583L,  203010932L,
    209476638L,  215934457L,  222384147L,  228825464L,  235258165L,  241682010L,  248096755L,  254502159L,
    260897982L,  267283981L,  273659918L,  280025552L,  286380643L,  292724951L,  299058239L,  305380268L,
    311690799L,  317989595L,  324276419L,  330551034L,  336813204L,  343062693L,  349299266L,  355522689L,
    361732726L,  367929144L,  374111709L,  380280190L,  386434353L,  392573967L,  398698801L,  404808624L,
    410903207L,  416982319L,  423045732L,  429093217L,  435124548L,  441139496L,  447137835L,  453119340L,
    459083786L,  465030947L,  470960600L,  476872522L,  482766489L,  488642281L,  494499676L,  500338453L,
    506158392L,  511959275L,  517740883L,  523502998L,  529245404L,  534967884L,  540670223L,  546352205L,
    552013618L,  557654248L,  563273883L,  568872310L,  574449320L,  580004702L,  585538248L,  591049748L,
    596538995L,  602005783L,  607449906L,  612871159L,  618269338L,  623644239L,  628995660L,  634323400L,
    639627258L,  644907034L,  650162530L,  655393548L,  660599890L,  665781362L,  670937767L,  676068911L,
    681174602L,  686254647L,  691308855L,  696337036L,  701339000L,  706314559L,  711263525L,  716185713L,
    721080937L,  725949013L,  730789757L,  735602987L,  740388522L,  745146182L,  749875788L,  754577161L,
    759250125L,  763894504L,  768510122L,  773096806L,  777654384L,  782182683L,  786681534L,  791150767L,
    795590213L,  799999706L,  804379079L,  808728167L,  813046808L,  817334838L,  821592095L,  825818421L,
    830013654L,  834177638L,  838310216L,  842411232L,  846480531L,  850517961L,  854523370L,  858496606L,
    862437520L,  866345964L,  870221790L,  874064853L,  877875009L,  881652112L,  885396022L,  889106597L,
    892783698L,  896427186L,  900036924L,  903612776L,  907154608L,  910662286L,  914135678L,  917574653L,
    920979082L,  924348837L,  927683790L,  930983817L,  934248793L,  937478595L,  940673101L,  943832191L,
    946955747L,  950043650L,  953095785L,  956112036L,  959092290L,  962036435L,  964944360L,  967815955L,
    970651112L,  973449725L,  976211688L,  978936898L,  981625251L,  984276646L,  986890984L,  989468165L,
    992008094L,  994510675L,  996975812L,  999403415L,  1001793390L, 1004145648L, 1006460100L, 1008736660L,
    1010975242L, 1013175761L, 1015338134L, 1017462281L, 1019548121L, 1021595575L, 1023604567L, 1025575020L,
    1027506862L, 1029400018L, 1031254418L, 1033069992L, 1034846671L, 1036584389L, 1038283080L, 1039942680L,
    1041563127L, 1043144360L, 1044686319L, 1046188946L, 1047652185L, 1049075980L, 1050460278L, 1051805027L,
    1053110176L, 1054375676L, 1055601479L, 1056787540L, 1057933813L, 1059040255L, 1060106826L, 1061133483L,
    1062120190L, 1063066909L, 1063973603L, 1064840240L, 1065666786L, 1066453210L, 1067199483L, 1067905576L,
    1068571464L, 1069197120L, 1069782521L, 1070327646L, 1070832474L, 1071296985L, 1071721163L, 1072104991L,
    1072448455L, 1072751542L, 1073014240L, 1073236540L, 1073418433L, 1073559913L, 1073660973L, 1073721611L,
    1073741824L,
};

template <typename Tag>
const int32_t Tables<Tag>::atan_unit[257] HTETRO_FIXED_FLASH = {
    0L,         2670163L,   5340245L,   8010164L,   10679838L,  13349187L,  16018129L,  18686582L,
    21354465L,  24021698L,  26688200L,  29353889L,  32018685L,  34682507L,  37345276L,  40006910L,
    42667331L,  45326458L,  47984212L,  50640513L,  53295284L,  55948444L,  58599915L,  61249621L,
    63897482L,  66543421L,  69187361L,  71829226L,  74468939L,  77106424L,  79741605L,  82374407L,
    85004756L,  87632577L,  90257796L,  92880340L,  95500135L,  98117110L,  100731191L, 103342309L,
    105950391L, 108555367L, 111157167L, 113755721L, 116350962L, 118942819L, 121531227L, 124116117L,
    126697423L, 129275078L, 131849018L, 134419178L, 136985493L, 139547900L, 142106335L, 144660738L,
    147211045L, 149757197L, 152299132L, 154836791L, 157370116L, 159899047L, 162423527L, 164943499L,
    167458907L, 169969696L, 172475810L, 174977196L, 177473799L, 179965568L, 182452450L, 184934394L,
    187411349L, 189883266L, 192350096L, 194811789L, 197268300L, 199719579L, 202165583L, 204606264L,
    207041579L, 209471483L, 211895933L, 214314887L, 216728303L, 219136141L, 221538359L, 223934919L,
    226325781L, 228710908L, 231090262L, 233463808L, 235831508L, 238193329L, 240549235L, 242899194L,
    245243172L, 247581137L, 249913059L, 252238905L, 254558647L, 256872255L, 259179700L, 261480955L,
    263775993L, 266064788L, 268347313L, 270623543L, 272893455L, 275157025L, 277414230L, 279665048L,
    281909457L, 284147437L, 286378966L, 288604026L, 290822599L, 293034664L, 295240206L, 297439207L,
    299631651L, 301817523L, 303996806L, 306169488L, 308335554L, 310494991L, 312647786L, 314793928L,
    316933406L, 319066208L, 321192324L, 323311746L, 325424463L, 327530468L, 329629752L, 331722309L,
    333808132L, 335887214L, 337959550L, 340025134L, 342083962L, 344136031L, 346181336L, 348219874L,
    350251643L, 352276640L, 354294865L, 356306316L, 358310992L, 360308894L, 362300021L, 364284375L,
    366261957L, 368232767L, 370196809L, 372154086L, 374104599L, 376048352L, 377985350L, 379915596L,
    381839095L, 383755852L, 385665872L, 387569162L, 389465727L, 391355574L, 393238710L, 395115141L,
    396984877L, 398847924L, 400704291L, 402553986L, 404397019L, 406233399L, 408063135L, 409886237L,
    411702716L, 413512582L, 415315845L, 417112518L, 418902610L, 420686135L, 422463104L, 424233528L,
    425997422L, 427754796L, 429505665L, 431250041L, 432987938L, 434719370L, 436444350L, 438162893L,
    439875013L, 441580724L, 443280042L, 444972981L, 446659557L, 448339785L, 450013680L, 451681259L,
    453342536L, 454997530L, 456646255L, 458288728L, 459924966L, 461554985L, 463178803L, 464796437L,
    466407904L, 468013221L, 469612406L, 471205476L, 472792449L, 474373344L, 475948178L, 477516969L,
    479079736L, 480636498L, 482187271L, 483732076L, 485270931L, 486803855L, 488330866L, 489851983L,
    491367227L, 492876615L, 494380167L, 495877903L, 497369841L, 498856002L, 500336404L, 501811068L,
    503280012L, 504743258L, 506200824L, 507652730L, 509098996L, 510539643L, 511974689L, 513404156L,
    514828063L, 516246430L, 517659277L, 519066625L, 520468494L, 521864904L, 523255875L, 524641427L,
    526021581L, 527396357L, 528765775L, 530129856L, 531488619L, 532842087L, 534190278L, 535533213L,
    536870912L,
};

HTETRO_FIXED_INLINE int32_t table_read(const int32_t* t, uint16_t i) {
#if defined(__AVR__)
  return static_cast<int32_t>(pgm_read_dword(t + i));
#else
  return t[i];
#endif
}

/// (a * f) / 2^16 rounded toward zero for a 16-bit f: two 16 x 16 products
/// (equal to mul_shift<16>(a, f)).
HTETRO_FIXED_INLINE int32_t mul_u16_shift16(int32_t a, uint16_t f) {
  const uint32_t m = magnitude(a);
  const uint32_t r = mul16(static_cast<uint16_t>(m >> 16), f) + (mul16(static_cast<uint16_t>(m), f) >> 16);
  return a < 0 ? static_cast<int32_t>(0u - r) : static_cast<int32_t>(r);
}

/// t[i] + (t[i+1] - t[i]) * frac / 2^16, frac in [0, 2^16).
HTETRO_FIXED_INLINE int32_t table_lerp(const int32_t* t, uint16_t i, uint16_t frac) {
  const int32_t a = table_read(t, i);
  const int32_t b = table_read(t, static_cast<uint16_t>(i + 1));
  return a + mul_u16_shift16(b - a, frac);
}

/// sin of the first quarter: x in [0, 2^30] (0 .. pi/2), Q30.
HTETRO_FIXED_INLINE int32_t sin_first_quarter(uint32_t x) {
  if (x >= (1UL << 30)) return kQ30One;
  return table_lerp(Tables<>::sin_quarter, bits16<22>(x), bits16<6>(x));
}

/// sin and cos of an angle, Q30.
inline void sincos(Angle a, int32_t* s, int32_t* c) {
  const uint32_t u = static_cast<uint32_t>(a);
  const uint8_t quadrant = static_cast<uint8_t>(bits16<30>(u));
  const uint32_t x = u & ((1UL << 30) - 1u);
  const int32_t sx = sin_first_quarter(x);
  const int32_t cx = sin_first_quarter((1UL << 30) - x);
  switch (quadrant) {
    case 0:
      *s = sx;
      *c = cx;
      break;
    case 1:
      *s = cx;
      *c = -sx;
      break;
    case 2:
      *s = -sx;
      *c = -cx;
      break;
    default:
      *s = -cx;
      *c = sx;
      break;
  }
}

/// cos of an angle, Q30, from one table interpolation (sincos needs two).
HTETRO_FIXED_INLINE int32_t cos_q30(Angle a) {
  const uint32_t u = static_cast<uint32_t>(a) + (1UL << 30);  // cos a = sin(a + pi/2)
  const uint8_t quadrant = static_cast<uint8_t>(bits16<30>(u));
  const uint32_t x = u & ((1UL << 30) - 1u);
  const int32_t v = sin_first_quarter((quadrant & 1) ? (1UL << 30) - x : x);
  return quadrant >= 2 ? -v : v;
}

/// The octant reduction both atan2 forms share: |y|, |x| ordered, their
/// ratio min / max in [0, 1] with 20 fraction bits.
struct Octant {
  uint32_t ratio;  ///< min(|x|, |y|) / max(|x|, |y|), Q20
  bool swap;       ///< |y| > |x|
};
HTETRO_FIXED_INLINE Octant octant(int32_t y, int32_t x) {
  // Magnitudes in uint32 (|kInt32Min| fits).
  uint32_t ax = magnitude(x);
  uint32_t ay = magnitude(y);
  Octant o;
  o.swap = ay > ax;
  uint32_t num = o.swap ? ax : ay;
  uint32_t den = o.swap ? ay : ax;
  // The ratio num/den in [0, 1] with 20 fraction bits (den < 2^31 first):
  // table index r >> 12 (0..256), fraction (r & 0xFFF) << 4.
  if (den >= (1UL << 31)) {
    den >>= 1;
    num >>= 1;
  }
  o.ratio = num >= den ? (1UL << 20) : fraction_bits(num, den, 20);
  return o;
}
/// A table at a Q20 ratio in [0, 1].
HTETRO_FIXED_INLINE int32_t table_at_ratio(const int32_t* t, uint32_t r) {
  return r >= (1UL << 20) ? table_read(t, 256) : table_lerp(t, bits16<12>(r), shl16<4>(bits16<0>(r)));
}
/// The octant's angle, atan(ratio) folded out to the quadrants of (x, y).
HTETRO_FIXED_INLINE Angle octant_angle(const Octant& o, int32_t y, int32_t x) {
  uint32_t t = static_cast<uint32_t>(table_at_ratio(Tables<>::atan_unit, o.ratio));
  if (o.swap) t = (1UL << 30) - t;  // atan(1/q) = pi/2 - atan(q)
  uint32_t a = t;
  if (x < 0) a = (1UL << 31) - a;  // pi - angle
  if (y < 0) a = 0u - a;
  return static_cast<Angle>(a);
}

/// atan2(y, x) as an angle, for any common scale of y and x; atan2(0, 0) = 0.
inline Angle atan2(int32_t y, int32_t x) {
  if (x == 0 && y == 0) return 0;
  return octant_angle(octant(y, x), y, x);
}

/// atan2(y, x) and the unit vector (c, s) of (x, y) in Q30 from the same
/// ratio q: the larger component cos(atan q) = 1 / sqrt(1 + q^2) by table
/// (within 2e-6), the smaller q times it (within 3e-6), instead
/// of a sincos of the angle. (x, y) != (0, 0).
HTETRO_FIXED_INLINE Angle atan2_unit(int32_t y, int32_t x, int32_t* c, int32_t* s) {
  const Octant o = octant(y, x);
  const int32_t major = table_at_ratio(Tables<>::inv_hypot, o.ratio);
  // Q30 x Q20 >> 20 (a Q15 q, ~4e-5, moved lambda ticks across their branch
  // thresholds), both >= 0: the high word of major x (ratio 2^12), the
  // shift a byte move and a 16-bit one (mul_s32<20>'s 32-bit shifts by 12
  // and 20 are bit loops under avr-gcc 5.4), exactly floor(major ratio / 2^20).
  int32_t minor = major;
  if (o.ratio < (1UL << 20)) {
    const uint32_t r12 = (static_cast<uint32_t>(bits16<4>(o.ratio)) << 16) |
                         static_cast<uint16_t>(static_cast<uint16_t>(o.ratio) << 12);
    uint32_t hi, lo;
    umul32(static_cast<uint32_t>(major), r12, &hi, &lo);
    minor = static_cast<int32_t>(hi);
  }
  const int32_t ux = o.swap ? minor : major;
  const int32_t uy = o.swap ? major : minor;
  *c = x < 0 ? -ux : ux;
  *s = y < 0 ? -uy : uy;
  return octant_angle(o, y, x);
}

}  // namespace fixed
}  // namespace htetro
