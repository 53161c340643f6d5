// Deterministic test vectors for the fixed-point tick, shared by the AVR
// program (fixed_vectors_avr.cpp, run under simavr) and the host test
// (test_fixed_core_avr.cpp): the same integer generator, the same cases,
// and an FNV-1a hash of every output field, so "bit-identical" is one
// comparison. Plain C++14, <stdint.h> only (it compiles for the AVR).
#pragma once

#include <stdint.h>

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
  int32_t symmetric(uint32_t range) { return static_cast<int32_t>(next() % (2UL * range + 1UL)) - static_cast<int32_t>(range); }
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
/// before() and after(mode) (the AVR program's probe markers). Returns the hash.
template <typename Before, typename After>
uint32_t run(uint16_t cases, Before before, After after) {
  Rng32 rng = {0x1234567u};
  Hash hash;
  const fixed::FixedParams params = fixed::fixed_params(RobotParams<float>());
  fixed::FixedController c;
  c.set_params(params);
  for (uint16_t n = 0; n < cases; ++n) {
    const Shape shape = static_cast<Shape>(rng.next() % kShapeCount);
    c.set_geometry(fixed::fixed_geometry(shape_geometry<float>(shape, 0.25f)));
    const uint32_t kind = rng.next() % 8;
    fixed::FixedTwist t = {rng.symmetric(39321), rng.symmetric(39321), rng.symmetric(98304)};  // 0.6 m/s, 1.5 rad/s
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
      for (uint8_t i = 0; i < kModuleCount; ++i) beta[i] = fixed::angle_add(beta[i], out.delta[i]);
    }
  }
  return hash.h;
}

}  // namespace fixed_vectors
}  // namespace htetro
