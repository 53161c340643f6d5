// Fixed-point primitives the ICR path's AVR tick (fixed_icr_path.hpp) needs
// beyond fixed_math.hpp: square roots, general divisions and vector
// normalisation. Plain integer C++14 (no float, no std headers): the AVR
// build computes the same bits as the host build (see fixed_math.hpp for the
// rules on widths and shifts).
#pragma once

#include <stdint.h>

#include "htetro/fixed/fixed_math.hpp"

namespace htetro {
namespace fixed {

/// sqrt(j / 256) for j = 64..256, Q30 (flash on the AVR).
template <typename Tag = void>
struct SqrtTable {
  static const int32_t unit[193];
};
template <typename Tag>
const int32_t SqrtTable<Tag>::unit[193] HTETRO_FIXED_FLASH = {
    536870912L,  541048959L,  545194988L,  549309726L,  553393869L,  557448091L,  561473039L,  565469339L,
    569437594L,  573378385L,  577292276L,  581179810L,  585041513L,  588877892L,  592689439L,  596476630L,
    600239927L,  603979776L,  607696610L,  611390848L,  615062898L,  618713155L,  622342002L,  625949812L,
    629536947L,  633103757L,  636650584L,  640177761L,  643685611L,  647174447L,  650644577L,  654096296L,
    657529896L,  660945659L,  664343859L,  667724766L,  671088640L,  674435736L,  677766303L,  681080584L,
    684378814L,  687661225L,  690928043L,  694179487L,  697415773L,  700637110L,  703843704L,  707035755L,
    710213460L,  713377010L,  716526592L,  719662391L,  722784585L,  725893351L,  728988859L,  732071278L,
    735140772L,  738197504L,  741241630L,  744273306L,  747292683L,  750299909L,  753295130L,  756278489L,
    759250125L,  762210176L,  765158775L,  768096056L,  771022147L,  773937175L,  776841264L,  779734538L,
    782617115L,  785489114L,  788350651L,  791201838L,  794042787L,  796873608L,  799694409L,  802505294L,
    805306368L,  808097733L,  810879489L,  813651735L,  816414567L,  819168081L,  821912370L,  824647527L,
    827373642L,  830090804L,  832799101L,  835498619L,  838189443L,  840871656L,  843545340L,  846210577L,
    848867446L,  851516025L,  854156391L,  856788620L,  859412787L,  862028966L,  864637229L,  867237648L,
    869830292L,  872415232L,  874992535L,  877562269L,  880124500L,  882679294L,  885226714L,  887766825L,
    890299688L,  892825366L,  895343919L,  897855408L,  900359891L,  902857426L,  905348072L,  907831885L,
    910308921L,  912779235L,  915242881L,  917699913L,  920150384L,  922594347L,  925031853L,  927462953L,
    929887697L,  932306134L,  934718315L,  937124286L,  939524096L,  941917792L,  944305420L,  946687026L,
    949062656L,  951432354L,  953796165L,  956154132L,  958506298L,  960852707L,  963193399L,  965528416L,
    967857801L,  970181592L,  972499831L,  974812557L,  977119809L,  979421626L,  981718045L,  984009106L,
    986294844L,  988575298L,  990850503L,  993120495L,  995385311L,  997644986L,  999899554L,  1002149049L,
    1004393507L, 1006632960L, 1008867442L, 1011096986L, 1013321625L, 1015541390L, 1017756314L, 1019966428L,
    1022171763L, 1024372351L, 1026568221L, 1028759405L, 1030945931L, 1033127829L, 1035305130L, 1037477860L,
    1039646051L, 1041809728L, 1043968922L, 1046123659L, 1048273967L, 1050419873L, 1052561404L, 1054698586L,
    1056831447L, 1058960012L, 1061084307L, 1063204358L, 1065320189L, 1067431827L, 1069539296L, 1071642620L,
    1073741824L,
};

/// sqrt(v / 2^32) in Q30 for v in [2^30, 2^32): the table's linear
/// interpolation with a 16-bit fraction (relative error < 4e-6).
inline int32_t sqrt_unit_q30(uint32_t v) {
  return table_lerp(SqrtTable<>::unit, static_cast<uint16_t>(bits16<24>(v) - 64u), bits16<8>(v));
}

/// sqrt of a Q-format value in the same format: sqrt(v / 2^Q) 2^Q, i.e.
/// sqrt(v 2^Q), Q even (relative error < 4e-6 from the table, plus the
/// result's rounding down). The result must fit 32 bits.
template <uint8_t Q>
inline uint32_t sqrt_q(uint32_t v) {
  static_assert((Q & 1) == 0 && Q <= 30, "sqrt_q: even Q <= 30");
  if (v == 0) return 0;
  // Even shift s with v << s in [2^30, 2^32) (bytes first: avr-gcc shifts a
  // 32-bit value by one bit per instruction loop).
  int8_t s = 0;
  while (v < (1UL << 24)) {
    v <<= 8;
    s += 8;
  }
  while (v < (1UL << 30)) {
    v <<= 2;
    s += 2;
  }
  // sqrt(v_orig 2^Q) = sqrt(v 2^-s 2^Q) = r 2^(16 - 30) 2^((Q - s) / 2).
  const uint32_t r = static_cast<uint32_t>(sqrt_unit_q30(v));
  const int8_t k = static_cast<int8_t>((static_cast<int8_t>(Q) - s) / 2 - 14);
  return k >= 0 ? r << k : r >> (-k);
}

/// floor(num 2^K / den) for num, den > 0 when the quotient fits 32 bits:
/// the integer part by subtraction when it is below 4 (the roots' and
/// ratios' usual case), else by one library division (~650 cycles on the
/// AVR, with a 32-bit multiply for the remainder), the fraction by K
/// restoring steps (K <= 31).
inline uint32_t udiv_frac(uint32_t num, uint32_t den, uint8_t k) {
  uint32_t q = 0, rem = num;
  if ((num >> 2) < den) {
    while (rem >= den) {
      rem -= den;
      ++q;
    }
  } else {
    q = num / den;
    rem = num % den;
  }
  if (den >= (1UL << 31)) {
    // fraction_bits needs den < 2^31: halve both (one bit of the fraction).
    return (q << k) | fraction_bits(rem >> 1, den >> 1, k);
  }
  return (q << k) | fraction_bits(rem, den, k);
}

/// A signed num 2^K / den (den > 0), truncated toward zero, saturated to
/// +-(2^31 - 1).
inline int32_t sdiv_frac(int32_t num, uint32_t den, uint8_t k) {
  const uint32_t m = magnitude(num);
  // Saturate when m 2^K / den >= 2^31, i.e. m / den >= 2^(31 - K).
  if ((m >> (31 - k)) >= den) return num < 0 ? -kInt32Max : kInt32Max;
  const uint32_t q = udiv_frac(m, den, k);
  const int32_t r = q > static_cast<uint32_t>(kInt32Max) ? kInt32Max : static_cast<int32_t>(q);
  return num < 0 ? -r : r;
}

/// The largest |v[j]|, j < n (0 for the zero vector).
inline uint32_t max_magnitude(const int32_t* v, uint8_t n) {
  uint32_t m = 0;
  for (uint8_t j = 0; j < n; ++j) {
    const uint32_t a = magnitude(v[j]);
    m = a > m ? a : m;
  }
  return m;
}

/// The shift sh with m 2^sh in [2^top, 2^(top + 1)), m > 0, 8 <= top <= 30
/// (bytes first: avr-gcc shifts a 32-bit value one bit per loop step).
inline int8_t normalising_shift(uint32_t m, uint8_t top) {
  int8_t sh = 0;
  while (m >= (2UL << top)) {
    m >>= 1;
    --sh;
  }
  while (m < (1UL << (top - 8))) {
    m <<= 8;
    sh += 8;
  }
  while (m < (1UL << top)) {
    m <<= 1;
    ++sh;
  }
  return sh;
}

/// v 2^sh (arithmetic for sh < 0; the result must fit).
inline int32_t shifted(int32_t v, int8_t sh) {
  return sh >= 0 ? static_cast<int32_t>(static_cast<uint32_t>(v) << sh) : (v >> (-sh));
}

/// w = v 2^sh with max |w| in [2^27, 2^28) and |w| (|v| 2^sh); returns sh.
/// v is not zero.
inline int8_t scaled_norm(const int32_t* v, uint8_t n, int32_t* w, uint32_t* nw) {
  const int8_t sh = normalising_shift(max_magnitude(v, n), 27);
  uint32_t n2 = 0;  // sum w^2 / 2^28 < 3 2^28
  for (uint8_t j = 0; j < n; ++j) {
    w[j] = shifted(v[j], sh);
    n2 += static_cast<uint32_t>(mul_s32<28>(w[j], w[j]));
  }
  *nw = sqrt_q<28>(n2);  // in [2^27, 2^28 sqrt 3)
  return sh;
}

/// The unit vector of v[0..n) (n <= 3) in Q30 and |v| in v's own format.
/// false (unit and norm untouched) when v is zero.
inline bool unit_vector(const int32_t* v, uint8_t n, int32_t* unit, uint32_t* norm) {
  if (max_magnitude(v, n) == 0) return false;
  int32_t w[3];
  uint32_t nw;
  const int8_t sh = scaled_norm(v, n, w, &nw);
  // 2^58 / |w| by 32 restoring steps from 2^26 < |w|: < 2^31.
  uint32_t inv = fraction_bits(1UL << 26, nw, 32);
  if (inv > static_cast<uint32_t>(kInt32Max)) inv = static_cast<uint32_t>(kInt32Max);
  for (uint8_t j = 0; j < n; ++j) unit[j] = mul_s32<28>(w[j], static_cast<int32_t>(inv));
  *norm = sh >= 0 ? nw >> sh : nw << (-sh);
  return true;
}

/// |v[0..n)| (n <= 3) in v's own format (0 for the zero vector): the norm
/// half of unit_vector, without the division.
inline uint32_t norm_n(const int32_t* v, uint8_t n) {
  if (max_magnitude(v, n) == 0) return 0;
  int32_t w[3];
  uint32_t nw;
  const int8_t sh = scaled_norm(v, n, w, &nw);
  return sh >= 0 ? nw >> sh : nw << (-sh);
}
inline uint32_t hypot2(int32_t x, int32_t y) {
  const int32_t v[2] = {x, y};
  return norm_n(v, 2);
}

/// v[0..n) times a power of two 2^shift with its largest component in
/// [2^28, 2^29) (the direction unchanged); false for the zero vector
/// (shift 0 then).
inline bool scale_to_q28(int32_t* v, uint8_t n, int8_t* shift = nullptr) {
  if (shift != nullptr) *shift = 0;
  const uint32_t m = max_magnitude(v, n);
  if (m == 0) return false;
  const int8_t sh = normalising_shift(m, 28);
  for (uint8_t j = 0; j < n; ++j) v[j] = shifted(v[j], sh);
  if (shift != nullptr) *shift = sh;
  return true;
}

/// n1 / d1 < n2 / d2 for d1, d2 > 0 (exact, by 64-bit cross products).
inline bool ratio_less(int32_t n1, uint32_t d1, int32_t n2, uint32_t d2) {
  if (n1 < 0 && n2 >= 0) return true;
  if (n1 >= 0 && n2 < 0) return false;
  if (n1 >= 0) return product_less(static_cast<uint32_t>(n1), d2, static_cast<uint32_t>(n2), d1);
  return product_less(magnitude(n2), d1, magnitude(n1), d2);
}

/// A 64-bit two's-complement value as two words (avr-gcc's int64 products
/// and shifts are library loops; these are umul32 and word operations).
struct Wide {
  uint32_t hi;
  uint32_t lo;
};
/// a * b exactly.
inline Wide wide_mul(int32_t a, int32_t b) {
  Wide w;
  umul32(static_cast<uint32_t>(a), static_cast<uint32_t>(b), &w.hi, &w.lo);
  if (a < 0) w.hi -= static_cast<uint32_t>(b);
  if (b < 0) w.hi -= static_cast<uint32_t>(a);
  return w;
}
inline Wide wide_sub(Wide x, Wide y) {
  Wide r;
  r.lo = x.lo - y.lo;
  r.hi = x.hi - y.hi - (x.lo < y.lo ? 1u : 0u);
  return r;
}
inline Wide wide_add(Wide x, Wide y) {
  Wide r;
  r.lo = x.lo + y.lo;
  r.hi = x.hi + y.hi + (r.lo < x.lo ? 1u : 0u);
  return r;
}
inline bool wide_negative(Wide x) {
  return (x.hi & 0x80000000UL) != 0;
}
/// a < b for unsigned pairs.
inline bool wide_below(Wide a, Wide b) {
  return a.hi < b.hi || (a.hi == b.hi && a.lo < b.lo);
}
/// sum v[j]^2, j < n, exactly as an unsigned pair (n <= 3, |v[j]| < 2^31).
inline Wide sum_squares(const int32_t* v, uint8_t n) {
  Wide s = {0, 0};
  for (uint8_t j = 0; j < n; ++j) {
    const uint32_t m = magnitude(v[j]);
    Wide p;
    umul32(m, m, &p.hi, &p.lo);
    s = wide_add(s, p);
  }
  return s;
}
/// The number of significant bits of |x| (0 for 0); bytes first (avr-gcc
/// shifts a 32-bit value one bit per loop step).
inline uint8_t wide_bits(Wide x) {
  if (wide_negative(x)) x = wide_sub(Wide{0, 0}, x);
  uint8_t n = 0;
  uint32_t w = x.hi;
  if (w != 0) {
    n = 32;
  } else {
    w = x.lo;
  }
  while (w >= (1UL << 8)) {
    w >>= 8;
    n += 8;
  }
  while (w != 0) {
    w >>= 1;
    ++n;
  }
  return n;
}
/// x 2^-k (k in [-31, 63]), arithmetic; the result must fit int32.
inline int32_t wide_shift(Wide x, int8_t k) {
  if (k <= 0) return static_cast<int32_t>(x.lo << (-k));
  if (k >= 32) return static_cast<int32_t>(x.hi) >> (k - 32 > 31 ? 31 : k - 32);
  return static_cast<int32_t>((x.lo >> k) | (x.hi << (32 - k)));
}

}  // namespace fixed
}  // namespace htetro
