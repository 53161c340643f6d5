// The non-concurrency of the wheel normals in fixed point, for the
// ATmega2560: residual_rad of normals_concurrency (concurrency.hpp), the
// same algorithm in the integer formats of fixed_math.hpp. The double
// reference stays the definition; tests/core/test_fixed_concurrency.cpp
// checks this one against it on random headings over every shape.
//
// The reference solves the 2x2 normal equations for the least-squares ICR
// q* = (N_x, N_y) / det and takes, per used module, the angle between its
// heading h_i and the heading q* asks of it (perpendicular to q* - p_i),
// folded to lines. Here the division is never made: with X_i = N_x - x_i det
// and Y_i = N_y - y_i det (= det (q* - p_i), det > 0), the folded angle is
// atan2(|c X + s Y|, |s X - c Y|), and atan2 does not care about the common
// scale det. Differences from the reference, by design:
//   - "at infinity" when det <= 2^-24 (a spread of ~2e-4 rad between two lines)
//     instead of det <= 1e-12 trace^2: below the smallest parallel_tolerance
//     the firmware accepts (0.001 rad), so the spread test decides there;
//   - the cross and dot products with the heading in Q15 (~3e-5 rad).
// Cycles (ATmega2560): see the README's AVR figures; no data-dependent loops
// beyond the four modules, so the figure is bounded.
#pragma once

#include <stdint.h>

#include "htetro/fixed/fixed_math.hpp"
#include "htetro/shape.hpp"  // kModuleCount

namespace htetro {
namespace fixed {

/// Spread of headings [Angle] as lines (mod pi) over the used modules,
/// measured from the first used one (htetro::heading_spread).
HTETRO_FIXED_INLINE Angle heading_spread(const Angle phi[kModuleCount], const bool use[kModuleCount]) {
  Angle lo = 0, hi = 0, base = 0;
  bool first = true;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    if (!use[i]) continue;
    if (first) {
      base = phi[i];
      first = false;
    }
    const Angle d = angle_half_wrap(angle_sub(phi[i], base));
    lo = d < lo ? d : lo;
    hi = d > hi ? d : hi;
  }
  return static_cast<Angle>(static_cast<uint32_t>(hi) - static_cast<uint32_t>(lo));
}

namespace residual_detail {
// residual_angle runs one tick in ten (the firmware's non-concurrency
// measurement): its ~40 products go through one out-of-line copy of each
// multiply instead of the always-inline ones (the same results; on the
// AVR ~5 KB less flash for a call and return per product).
template <uint8_t S>
HTETRO_FIXED_NOINLINE int32_t mul32(int32_t a, int32_t b) {
  return mul_s32<S>(a, b);
}
template <uint8_t S>
HTETRO_FIXED_NOINLINE int32_t mul16(int32_t a, int16_t b) {
  return mul_s16<S>(a, b);
}
}  // namespace residual_detail

/// normals_concurrency(...).residual_rad as an Angle in [0, pi/2]: phi[i]
/// the wheel headings in F_b, use[i] the modules that count, x[i], y[i] the
/// steering axes [m, Q14, |x|, |y| <= 1.5 m], parallel_tolerance as an Angle.
inline Angle residual_angle(const int16_t x[kModuleCount], const int16_t y[kModuleCount],
                            const Angle phi[kModuleCount], const bool use[kModuleCount],
                            Angle parallel_tolerance) {
  int32_t c[kModuleCount], s[kModuleCount];
  // Normal matrix [Q28, entries <= 4] and right-hand side [m, Q27, |b| <= 6].
  int32_t m00 = 0, m01 = 0, m11 = 0, b0 = 0, b1 = 0;
  uint8_t lines = 0;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    if (!use[i]) continue;
    sincos(phi[i], &s[i], &c[i]);
    // The table's linear interpolation leaves |(c, s)| up to ~5e-6 short of
    // 1, which weights the lines unevenly and moves an ill-conditioned q*:
    // one Newton step to unit length, (c, s) (1 + eps / 2), eps = 1 - c^2 - s^2.
    const int32_t eps = static_cast<int32_t>(1L << 28) - residual_detail::mul32<32>(c[i], c[i]) -
                        residual_detail::mul32<32>(s[i], s[i]);  // Q28
    c[i] += residual_detail::mul32<29>(c[i], eps);
    s[i] += residual_detail::mul32<29>(s[i], eps);
    // hp = h . p [m], Q30 x Q14 >> 16 = Q28 (|hp| <= 1.5 m * sqrt 2).
    const int32_t hp = residual_detail::mul16<16>(c[i], x[i]) + residual_detail::mul16<16>(s[i], y[i]);
    m00 += residual_detail::mul32<32>(c[i], c[i]);
    m01 += residual_detail::mul32<32>(c[i], s[i]);
    m11 += residual_detail::mul32<32>(s[i], s[i]);
    b0 += residual_detail::mul32<31>(c[i], hp);
    b1 += residual_detail::mul32<31>(s[i], hp);
    ++lines;
  }
  // det = m00 m11 - m01^2 as the sum over pairs of the squared cross
  // products (Lagrange's identity, as the reference): no cancellation for
  // nearly parallel lines, where the ICR moves with det's relative error. Q28.
  int32_t det = 0;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    if (!use[i]) continue;
    for (uint8_t j = static_cast<uint8_t>(i + 1); j < kModuleCount; ++j) {
      if (!use[j]) continue;
      const int32_t cross = residual_detail::mul32<30>(c[i], s[j]) - residual_detail::mul32<30>(s[i], c[j]);
      det += residual_detail::mul32<32>(cross, cross);
    }
  }
  Angle residual = 0;
  if (lines < 2 || det <= 16 || heading_spread(phi, use) <= parallel_tolerance) {
    // At infinity: against the dominant heading, the eigenvector of M with
    // the larger eigenvalue, atan2(2 m01, m00 - m11) / 2.
    const Angle mean = atan2(m01 * 2, m00 - m11) >> 1;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (!use[i]) continue;
      const Angle e = angle_abs(angle_half_wrap(angle_sub(phi[i], mean)));
      residual = e > residual ? e : residual;
    }
    return residual;
  }
  // Two lines that are not parallel meet: concurrent by definition (the
  // reference's residual is its rounding, ~1e-15 rad).
  if (lines == 2) return 0;
  // det q* = (m11 b0 - m01 b1, m00 b1 - m01 b0) [m], Q28 x Q27 >> 29 = Q26:
  // |m11 b0| <= m11 sqrt(m00) sqrt(sum hp^2) <= 3.08 x 4.24 = 13 (m00 + m11
  // <= 4, |hp| <= 2.12 m), and det |p_i| <= 6: |det (q* - p_i)| < 19 < 2^5.
  const int32_t nx = residual_detail::mul32<29>(m11, b0) - residual_detail::mul32<29>(m01, b1);
  const int32_t ny = residual_detail::mul32<29>(m00, b1) - residual_detail::mul32<29>(m01, b0);
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    if (!use[i]) continue;
    // det (q* - p_i): Q28 x Q14 >> 16 = Q26.
    const int32_t dx = nx - residual_detail::mul16<16>(det, x[i]);
    const int32_t dy = ny - residual_detail::mul16<16>(det, y[i]);
    const int16_t ci = q15(c[i]), si = q15(s[i]);
    // sin and cos of (phi_i - need_i), scaled by det |q* - p_i|: Q26 x Q15 >> 15.
    const int32_t sin_e = residual_detail::mul16<15>(dx, ci) + residual_detail::mul16<15>(dy, si);
    const int32_t cos_e = residual_detail::mul16<15>(dx, si) - residual_detail::mul16<15>(dy, ci);
    const Angle e =
        atan2(static_cast<int32_t>(magnitude(sin_e) >> 1), static_cast<int32_t>(magnitude(cos_e) >> 1));
    residual = e > residual ? e : residual;
  }
  return residual;
}

}  // namespace fixed
}  // namespace htetro
