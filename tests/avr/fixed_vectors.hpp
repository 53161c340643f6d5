// Deterministic test vectors for the fixed-point tick, shared by the AVR
// program (fixed_vectors_avr.cpp, run under simavr) and the host test
// (test_fixed_core_avr.cpp): the same integer generator, the same cases,
// and an FNV-1a hash of every output field, so "bit-identical" is one
// comparison. Plain C++14, <stdint.h> only (it compiles for the AVR).
#pragma once

#include <stdint.h>

#include "htetro/fixed/fixed_concurrency.hpp"
#include "htetro/fixed/fixed_controller.hpp"

namespace htetro {
namespace fixed_vectors {

/// xorshift32: the same sequence everywhere.
struct Rng32 {
  uint32_t s;
  uint32_t next() {
    s ^= s << 13;
    s ^= s >> 17;
    s ^= s << 5;
    return s;
  }
  /// Uniform in [-range, range] (range < 2^31).
  int32_t symmetric(uint32_t range) {
    return static_cast<int32_t>(next() % (2UL * range + 1UL)) - static_cast<int32_t>(range);
  }
};

struct Hash {
  uint32_t h = 2166136261u;
  void add(uint32_t v) {
    for (uint8_t k = 0; k < 4; ++k) {
      h ^= static_cast<uint8_t>(v >> (8 * k));
      h *= 16777619u;
    }
  }
  void add(const fixed::FixedCommand& c) {
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      add(static_cast<uint32_t>(c.left[i]));
      add(static_cast<uint32_t>(c.right[i]));
      add(static_cast<uint32_t>(c.beta_d[i]));
      add(static_cast<uint32_t>(c.delta[i]));
      add(static_cast<uint32_t>(c.beta_dot[i]));
      add(static_cast<uint32_t>(c.speed[i]));
    }
    add(static_cast<uint32_t>(c.propulsion_scale));
    add(static_cast<uint32_t>(c.mode) | (static_cast<uint32_t>(c.reference) << 8));
  }
};

constexpr uint16_t kTicksPerCase = 4;

/// Runs `cases` random cases of kTicksPerCase ticks; around every step calls
/// before() and after(mode) (the AVR program's probe markers), and around the
/// non-concurrency of each step's commanded headings (residual_angle)
/// residual(true) and residual(false). Returns the hash.
/// The fast multiplies on operands of every size and sign, the extremes
/// included (the AVR's inline asm against the host's 64-bit arithmetic).
inline void hash_multiplies(Hash* hash, uint16_t count) {
  Rng32 rng = {0x9E3779B9u};
  const int32_t edge_a[4] = {fixed::kInt32Min, fixed::kInt32Max, -1, 0};
  const int16_t edge_b[4] = {-32768, 32767, -1, 1};
  for (uint16_t n = 0; n < count; ++n) {
    int32_t a = static_cast<int32_t>(rng.next());
    a >>= static_cast<uint8_t>(n % 31);  // every magnitude
    int16_t b = static_cast<int16_t>(rng.next());
    if (n < 16) {
      a = edge_a[n % 4];
      b = edge_b[n / 4];
    }
    hash->add(static_cast<uint32_t>(fixed::mul_s16<16>(a, b)));
    // mul_s16<15> and <14> for the operands whose result fits int32
    // (|b| <= 2^S or a small enough).
    const int32_t a15 = a >> 1, a14 = a >> 2;
    hash->add(static_cast<uint32_t>(fixed::mul_s16<15>(a15, b)));
    hash->add(static_cast<uint32_t>(fixed::mul_s16<14>(a14, b)));
    hash->add(static_cast<uint32_t>(static_cast<uint16_t>(fixed::q15(a))));
    // mul_s32 against the out-of-line mul_shift (both toward zero), and
    // the byte-built shifts.
    const int32_t c = static_cast<int32_t>(rng.next()) >> static_cast<uint8_t>((n / 31) % 31);
    hash->add(static_cast<uint32_t>(fixed::mul_s32<16>(a >> 8, c)));
    hash->add(static_cast<uint32_t>(fixed::mul_s32<30>(a, c >> 2)));
    hash->add(static_cast<uint32_t>(fixed::mul_q30_shared(a >> 1, c >> 1)));  // |a b| / 2^30 < 2^30
    // Full range (the AVR's hand-written routine): the low 32 bits of
    // floor(a b / 2^30), also against the edges (-2^31 x -2^31: 2^62).
    hash->add(static_cast<uint32_t>(fixed::mul_q30_shared(a, c)));
    hash->add(static_cast<uint32_t>(fixed::mul_q30_shared(c, edge_a[n % 4])));
    hash->add(static_cast<uint32_t>(fixed::mul_q30_shared(edge_a[n % 4], edge_a[(n / 4) % 4])));
    hash->add(static_cast<uint32_t>(fixed::mul_s32<32>(a, c)));
    hash->add(fixed::mul_s32<32>(a, c) == fixed::mul_shift<32>(a, c) ? 1u : 0u);
    hash->add(static_cast<uint32_t>(fixed::bits16<22>(static_cast<uint32_t>(a))) |
              (static_cast<uint32_t>(fixed::bits16<6>(static_cast<uint32_t>(c))) << 16));
    hash->add(static_cast<uint32_t>(fixed::sat_add32(a, c)));
    // The restoring division (asm on the AVR) on num < den < 2^31 of every size.
    const uint32_t den = (fixed::magnitude(c) >> 1) | 1u, num = (fixed::magnitude(a) >> 1) % den;
    hash->add(fixed::fraction_bits(num, den, 20));
    hash->add(fixed::fraction_bits(num, den, 30));
    hash->add(fixed::fraction_bits(num, den, static_cast<uint8_t>(n % 33)));
  }
}

template <typename Before, typename After, typename Residual>
uint32_t run(uint16_t cases, Before before, After after, Residual residual) {
  Rng32 rng = {0x1234567u};
  Hash hash;
  hash_multiplies(&hash, 2000);
  const fixed::FixedParams params = fixed::fixed_params(RobotParams<float>());
  fixed::FixedController c;
  c.set_params(params);
  for (uint16_t n = 0; n < cases; ++n) {
    const Shape shape = static_cast<Shape>(rng.next() % kShapeCount);
    c.set_geometry(fixed::fixed_geometry(shape_geometry<float>(shape, 0.25f)));
    const uint32_t kind = rng.next() % 8;
    fixed::FixedTwist t = {rng.symmetric(39321), rng.symmetric(39321),
                           rng.symmetric(98304)};  // 0.6 m/s, 1.5 rad/s
    if (kind == 0) t.omega = 0;
    if (kind == 1) t.vx = t.vy = 0;
    if (kind == 2) t.vx = t.vy = t.omega = 0;
    if (kind == 3) t.omega = 0;  // with near-parallel angles: the parallel transient
    fixed::Angle beta[kModuleCount];
    const fixed::Angle common = static_cast<fixed::Angle>(rng.next());
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      beta[i] = (kind == 3) ? fixed::angle_add(common, rng.symmetric(1UL << 23))  // ~0.006 rad: parallel
                            : static_cast<fixed::Angle>(rng.next());
    }
    for (uint16_t k = 0; k < kTicksPerCase; ++k) {
      fixed::FixedCommand out;
      before();
      c.step(t, beta, 1311, &out);
      after(static_cast<uint8_t>(out.mode));
      hash.add(out);
      fixed::Angle phi[kModuleCount];
      for (uint8_t i = 0; i < kModuleCount; ++i) {
        beta[i] = fixed::angle_add(beta[i], out.delta[i]);
        phi[i] = fixed::angle_add(beta[i], c.geometry().alpha[i]);
      }
      residual(true);
      const fixed::Angle r =
          fixed::residual_angle(c.geometry().x, c.geometry().y, phi, out.moving, params.parallel_tolerance);
      residual(false);
      hash.add(static_cast<uint32_t>(r));
    }
  }
  return hash.h;
}

}  // namespace fixed_vectors
}  // namespace htetro
