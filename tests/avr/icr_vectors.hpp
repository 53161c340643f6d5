// Deterministic test vectors for the ICR path's fixed-point tick
// (htetro/fixed/fixed_icr_path.hpp), shared by the AVR program
// (icr_vectors_avr.cpp, run under simavr) and the host test
// (test_fixed_icr_avr.cpp): the same integer generator, the same cases and
// one FNV-1a hash of every output field, as fixed_vectors.hpp does for the
// lambda core. Each case: a shape (in turn), start lines concurrent at a
// start ICR (the lambda core's targets for a start twist, sometimes with
// noise, sometimes random), a target twist, kTicksPerCase ticks of the ICR
// path (every other case with the supervisor's slew, the wheel rates of the
// tick before as applied) and, on the same start, the lambda core's tick
// (the transients study's other rule). Plain C++14, <stdint.h> only.
#pragma once

#include <stdint.h>

#include "fixed_vectors.hpp"
#include "htetro/fixed/fixed_icr_path.hpp"

namespace htetro {
namespace icr_vectors {

constexpr uint16_t kTicksPerCase = 5;

inline void hash_command(fixed_vectors::Hash* h, const fixed::FixedIcrCommand& c) {
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    h->add(static_cast<uint32_t>(c.wheels.left[i]));
    h->add(static_cast<uint32_t>(c.wheels.right[i]));
    h->add(static_cast<uint32_t>(c.beta_d[i]));
    h->add(static_cast<uint32_t>(c.delta[i]));
    h->add(static_cast<uint32_t>(c.beta_dot[i]));
    h->add(static_cast<uint32_t>(c.speed[i]));
    h->add(static_cast<uint32_t>(c.phi_next[i]));
    h->add((c.use[i] ? 1u : 0u) | (c.moving[i] ? 2u : 0u));
  }
  h->add(static_cast<uint32_t>(c.wheels.propulsion_scale));
  h->add(static_cast<uint32_t>(c.progress));
  h->add(static_cast<uint32_t>(c.executed.vx));
  h->add(static_cast<uint32_t>(c.executed.omega));
  h->add(static_cast<uint32_t>(c.mode) | (static_cast<uint32_t>(c.reference) << 8));
}

/// A random twist (Q16): kind 0 about a point within ~1.5 m, 1 a
/// translation, 2 about a point near a module's axis (~2-30 mm), 3 a
/// rotation in place.
inline fixed::FixedTwist random_twist(fixed_vectors::Rng32* rng, const fixed::FixedGeometry& g) {
  const uint32_t kind = rng->next() % 4;
  fixed::FixedTwist t = {rng->symmetric(39321), rng->symmetric(39321), rng->symmetric(98304)};
  if (kind == 1) t.omega = 0;
  if (kind == 3) t.vx = t.vy = 0;
  if (kind == 2) {
    // ICR c = p_m + r: v = omega (c_y, -c_x) [Q14 m x Q16 rad/s >> 14].
    const uint8_t m = static_cast<uint8_t>(rng->next() % kModuleCount);
    const int32_t cx = g.x[m] + rng->symmetric(492), cy = g.y[m] + rng->symmetric(492);  // +-30 mm in Q14
    const int32_t w = rng->symmetric(65536);
    t.omega = w;
    t.vx = static_cast<int32_t>((static_cast<int64_t>(w) * cy) >> 14);
    t.vy = static_cast<int32_t>(-(static_cast<int64_t>(w) * cx) >> 14);
  }
  return t;
}

/// Runs `cases` cases; around every tick calls before() and
/// after(rule, shape, slewed) (rule 0 the lambda core, 1 the ICR path; the
/// AVR program's probe markers). Returns the hash.
template <typename Before, typename After>
uint32_t run(uint16_t cases, Before before, After after) {
  fixed_vectors::Rng32 rng = {0xC0FFEEu};
  fixed_vectors::Hash hash;
  const RobotParams<float> p;
  const fixed::FixedParams lp = fixed::fixed_params(p);
  const fixed::FixedIcrParams ip = fixed::fixed_icr_params(p);
  fixed::FixedController lambda;
  lambda.set_params(lp);
  fixed::FixedIcrPath icr;
  icr.set_params(ip);
  for (uint16_t n = 0; n < cases; ++n) {
    const uint8_t shape = static_cast<uint8_t>(n % kShapeCount);
    const fixed::FixedGeometry g =
        fixed::fixed_geometry(shape_geometry<float>(static_cast<Shape>(shape), 0.25f));
    lambda.set_geometry(g);
    icr.set_geometry(fixed::fixed_icr_geometry(g, ip.L));
    // Start lines: the lambda core's targets for a start twist.
    fixed::Angle beta[kModuleCount];
    for (uint8_t i = 0; i < kModuleCount; ++i) beta[i] = static_cast<fixed::Angle>(rng.next());
    fixed::FixedCommand start;
    lambda.step(random_twist(&rng, g), beta, 1311, &start);
    const uint32_t noise = rng.next() % 4;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (noise == 3) continue;  // random lines
      beta[i] = start.beta_d[i];
      if (rng.next() & 1u)
        beta[i] = fixed::angle_add(beta[i], static_cast<fixed::Angle>(1UL << 31));    // reversed
      if (noise == 1) beta[i] = fixed::angle_add(beta[i], rng.symmetric(1UL << 23));  // ~6 mrad
    }
    const fixed::FixedTwist target = random_twist(&rng, g);
    // The lambda rule from the same start (one tick: the study's other column).
    lambda.reset();
    fixed::FixedCommand lc;
    before();
    lambda.step(target, beta, 1311, &lc);
    after(0, shape, false);
    hash.add(lc);
    // The ICR path.
    const bool slewed = (n & 1u) != 0;
    fixed::FixedSlew slew = {
        {0, 0, 0, 0}, {0, 0, 0, 0}, 196608};  // 3 rad/s: wheel_accel_max 150 rad/s^2 x 20 ms
    icr.reset();
    for (uint16_t k = 0; k < kTicksPerCase; ++k) {
      fixed::FixedIcrCommand c;
      before();
      icr.step(target, beta, 1311, slewed ? &slew : nullptr, &c);
      after(1, shape, slewed);
      hash_command(&hash, c);
      for (uint8_t i = 0; i < kModuleCount; ++i) {
        beta[i] = fixed::angle_add(beta[i], c.delta[i]);
        slew.left[i] = c.wheels.left[i];
        slew.right[i] = c.wheels.right[i];
      }
    }
  }
  return hash.h;
}

}  // namespace icr_vectors
}  // namespace htetro
