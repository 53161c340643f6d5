// The core's layer-2 tick in fixed point, for the ATmega2560: the same
// algorithm as ModuleController<T>::step (module_controller.hpp,
// module_targets.hpp, steering_transient.hpp, wheel_rates.hpp), step for
// step, in the integer formats of fixed_math.hpp. The double reference stays
// the definition; tests/core/test_fixed_controller.cpp checks this tick
// against it on random cases over every shape and transient mode, and
// tests/avr checks that the AVR build computes the same bits as the host.
//
// Differences from the reference, by design:
//   - angles are binary (2^32 = 2 pi): wrap_pi is free, its range is
//     [-pi, pi) instead of (-pi, pi];
//   - the target heading's unit vector comes from the ratio atan2 reads its
//     table with (atan2_unit), the target speed from the projection of u
//     on it (no sqrt, one division per module);
//   - gamma_e's mean uses a reciprocal table instead of err / moving;
//   - the progress ratio w / f is not reported (nothing reads it);
//   - the non-concurrency measurement is not part of this tick.
// Units: see FixedTwist, FixedParams, FixedCommand.
#pragma once

#include <stdint.h>

#include "htetro/fixed/fixed_concurrency.hpp"  // heading_spread
#include "htetro/fixed/fixed_math.hpp"
#include "htetro/params.hpp"
#include "htetro/shape.hpp"
#include "htetro/steering_transient.hpp"  // TransientMode (the same enum)

namespace htetro {
namespace fixed {

/// Body twist: vx, vy [m/s], omega [rad/s], all Q16.
struct FixedTwist {
  int32_t vx;
  int32_t vy;
  int32_t omega;
};

/// RobotParams in fixed point (fixed_params()).
struct FixedParams {
  int32_t inv_wheel_radius;  ///< 1 / r_w [1/m], Q16
  int32_t k_steer;           ///< d / r_w [-], Q16
  int32_t wheel_rate_max;    ///< [rad/s], Q16
  int32_t steer_rate_max;    ///< [rad/s], Q16
  int32_t kp, ki, kd;        ///< PID gains, Q16 ([1/s], [1/s^2], [-])
  int32_t integral_max;      ///< [Angle s], Angle x Q16 s >> 16
  Angle steer_settle;
  Angle parallel_tolerance;
  Angle flip_hysteresis;       ///< 10 deg, the reference's fixed choice
  uint32_t speed_epsilon_q24;  ///< [m/s], Q24
};

/// Shape geometry: steering-axis positions [m, Q14: |x|, |y| < 2 m, the
/// longest shape at the largest block side reaches 1.5 m] and chassis offsets.
struct FixedGeometry {
  int16_t x[kModuleCount];
  int16_t y[kModuleCount];
  Angle alpha[kModuleCount];
};

struct FixedCommand {
  int32_t left[kModuleCount];  ///< wheel rates [rad/s], Q16
  int32_t right[kModuleCount];
  int32_t propulsion_scale;  ///< Q30, (0, 1]
  bool steering_saturated;
  Angle beta_d[kModuleCount];     ///< steering targets
  int32_t speed_d[kModuleCount];  ///< signed target speeds v_i,d [m/s], Q16
  bool moving[kModuleCount];
  Angle beta_error[kModuleCount];   ///< beta_d - beta
  int32_t alignment[kModuleCount];  ///< cos(beta_error), Q30
  Angle delta[kModuleCount];        ///< steering step this tick
  int32_t beta_dot[kModuleCount];   ///< steering rates [rad/s], Q16
  int32_t speed[kModuleCount];      ///< commanded module speeds after projection and scale [m/s], Q16
  TransientMode mode;
  uint8_t reference;
};

// --- conversions (set-up time and the firmware's boundary; float) ----------

/// x * 2^K, exactly as the float multiply computes it, by the exponent
/// bits when x and the result are normal (~15 cycles on the AVR against
/// ~120 for __mulsf3; the tick's boundary converts ~20 values), else by the
/// multiply (zero, denormals, overflow, infinities, NaN).
template <int K>
inline float scale_pow2(float x) {
  static_assert(K > -64 && K < 64 && K != 0, "scale_pow2: 0 < |K| < 64");
  uint32_t b;
  __builtin_memcpy(&b, &x, sizeof b);
  const int16_t e = static_cast<int16_t>(bits16<23>(b) & 0xFFu);  // biased exponent
  if (e > 0 && e < 255 && e + K > 0 && e + K < 255) {
    const uint32_t step = static_cast<uint32_t>(K > 0 ? K : -K) << 23;
    b = K > 0 ? b + step : b - step;
    float r;
    __builtin_memcpy(&r, &b, sizeof r);
    return r;
  }
  constexpr float kFactor =
      K > 0 ? static_cast<float>(1ULL << (K & 63)) : 1.0f / static_cast<float>(1ULL << ((-K) & 63));
  return x * kFactor;
}

/// x * 2^16 rounded to nearest, ties away from zero, from the float's bits
/// in integers (the float path, scale + add + convert, took ~600 cycles on
/// the AVR; the twist's three values cross here every tick). |x| >= 2^15
/// (and infinities, NaN) saturate to +-(2^31 - 1); zero and denormals give 0.
inline int32_t to_q16(float x) {
  uint32_t b;
  __builtin_memcpy(&b, &x, sizeof b);
  const bool negative = static_cast<uint8_t>(b >> 24) >= 0x80u;
  const int16_t e = static_cast<int16_t>(bits16<23>(b) & 0xFFu);  // biased exponent
  if (e == 0) return 0;                                           // zero, denormal: |x| < 2^-126
  uint32_t m = (b & 0x7FFFFFUL) | 0x800000UL;                     // x = +-m 2^(e - 150)
  // x 2^16 = m 2^(e - 134).
  int16_t shift = static_cast<int16_t>(e - 134);
  uint32_t r;
  if (shift > 7) {
    r = 0x7FFFFFFFUL;  // |x| >= 2^15 (m < 2^24: m << 7 still fits)
  } else if (shift >= 0) {
    r = m << shift;
  } else if (shift < -24) {
    r = 0;  // |x 2^16| < 2^-1: rounds to 0
  } else {
    // m >> (k - 1), then the last bit rounds: floor((m / 2^(k-1) + 1) / 2).
    // Byte moves first (a variable 32-bit shift is a bit loop on the AVR).
    uint8_t k1 = static_cast<uint8_t>(-shift - 1);  // 0..23
    if (k1 >= 16) {
      m >>= 16;
      k1 = static_cast<uint8_t>(k1 - 16);
    }
    if (k1 >= 8) {
      m >>= 8;
      k1 = static_cast<uint8_t>(k1 - 8);
    }
    for (; k1 != 0; --k1) m >>= 1;
    r = (m + 1u) >> 1;
  }
  return negative ? static_cast<int32_t>(0u - r) : static_cast<int32_t>(r);
}
/// q / 2^16 as a float, exact for |q| < 2^24 (built from its bits in
/// integers: __floatsisf and the scale cost ~300 cycles on the AVR), the
/// float conversion's rounding above.
inline float from_q16(int32_t q) {
  if (q == 0) return 0.0f;
  uint32_t a = magnitude(q);
  if (a >= (1UL << 24)) return scale_pow2<-16>(static_cast<float>(q));
  // Normalise a to [2^23, 2^24): exponent 2^(23 - 16) there, biased 134.
  uint8_t e = 134;
  if (a < (1UL << 16)) {
    a <<= 8;
    e = static_cast<uint8_t>(e - 8);
  }
  if (a < (1UL << 16)) {
    a <<= 8;
    e = static_cast<uint8_t>(e - 8);
  }
  while (a < (1UL << 23)) {
    a <<= 1;
    --e;
  }
  // sign | e << 23 | mantissa from bytes (e << 23 as a uint32 was a
  // 23-step shift loop on the AVR, ~110 cycles a call).
  const uint8_t top = static_cast<uint8_t>((q < 0 ? 0x80u : 0u) | shr8<1>(e));
  const uint8_t third = static_cast<uint8_t>((e & 1u) != 0 ? (static_cast<uint8_t>(a >> 16) | 0x80u)
                                                           : (static_cast<uint8_t>(a >> 16) & 0x7Fu));
  const uint32_t b =
      (static_cast<uint32_t>(top) << 24) | (static_cast<uint32_t>(third) << 16) | static_cast<uint16_t>(a);
  float r;
  __builtin_memcpy(&r, &b, sizeof r);
  return r;
}
/// rad in Q16 -> Angle: q16 * 2^32 / (2 pi 2^16) = q16 * 10430.378..., in integers.
inline Angle angle_from_rad_q16(int32_t q16) {
  return mul_shift<16>(q16, 683565276L);
}
inline Angle angle_from_rad(float rad) {
  return angle_from_rad_q16(to_q16(rad));
}
inline float angle_to_rad(Angle a) {
  return static_cast<float>(a) * 1.4629180792671596e-9f;
}
/// Steering angle in 1e-4 rad (the integer calibration's unit, an int16:
/// |e4| <= 31416) -> Angle, rounded down (within two Angle units, 3e-9 rad).
/// One inline 32 x 16 multiply (~60 cycles on the AVR; mul_shift's call
/// ~420, four a tick).
inline Angle angle_from_e4(int16_t e4) {
  // 2^32 / (2 pi 1e4) = 68356.5276..., as x 1,119,953,348 >> 14.
  return mul_s16<14>(1119953348L, e4);
}

template <typename T>
FixedParams fixed_params(const RobotParams<T>& p) {
  FixedParams f;
  const float rw = static_cast<float>(p.wheel_radius);
  f.inv_wheel_radius = to_q16(1.0f / rw);
  f.k_steer = to_q16(static_cast<float>(p.wheel_to_centre) / rw);
  f.wheel_rate_max = to_q16(static_cast<float>(p.wheel_rate_max));
  f.steer_rate_max = to_q16(static_cast<float>(p.steer_rate_max));
  f.kp = to_q16(static_cast<float>(p.steer_kp));
  f.ki = to_q16(static_cast<float>(p.steer_ki));
  f.kd = to_q16(static_cast<float>(p.steer_kd));
  f.integral_max = angle_from_rad(static_cast<float>(p.steer_integral_max));
  f.steer_settle = angle_from_rad(static_cast<float>(p.steer_settle));
  f.parallel_tolerance = angle_from_rad(static_cast<float>(p.parallel_tolerance));
  f.flip_hysteresis = angle_from_rad(10.0f * 3.14159265358979f / 180.0f);
  f.speed_epsilon_q24 = static_cast<uint32_t>(to_q16(static_cast<float>(p.speed_epsilon) * 256.0f));
  return f;
}

/// Positions rounded to Q14, chassis offsets snapped to multiples of 90 deg
/// (they are, by construction of the shapes).
template <typename T>
FixedGeometry fixed_geometry(const ShapeGeometry<T>& g) {
  FixedGeometry f;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    f.x[i] = static_cast<int16_t>(to_q16(static_cast<float>(g.axis[i].x) * 0.25f));
    f.y[i] = static_cast<int16_t>(to_q16(static_cast<float>(g.axis[i].y) * 0.25f));
    const float quarters = static_cast<float>(g.alpha[i]) * (2.0f / 3.14159265358979f);
    const int8_t q = static_cast<int8_t>(quarters >= 0.0f ? quarters + 0.5f : quarters - 0.5f);
    f.alpha[i] = static_cast<Angle>(static_cast<uint32_t>(static_cast<int32_t>(q)) << 30);
  }
  return f;
}

// --- the tick -----------------------------------------------------------------

class FixedController {
 public:
  FixedController() { reset(); }

  void set_params(const FixedParams& p) {
    p_ = p;
    k_steer_x4_ = p.k_steer * 4;
    dt_q16_ = 0;  // the per-dt constants follow the gains
    reset();
  }
  void set_geometry(const FixedGeometry& g) {
    g_ = g;
    reset();
  }
  void reset() {
    integral_ = 0;
    previous_ = 0;
    has_previous_ = false;
    last_mode_ = TransientMode::Idle;
    last_reference_ = 0xFF;
  }
  const FixedParams& params() const { return p_; }
  const FixedGeometry& geometry() const { return g_; }

  /// One tick toward the twist from the measured steering angles; dt [s] in
  /// Q16, > 0 (the firmware's period x ticks).
  void step(const FixedTwist& cmd, const Angle beta[kModuleCount], int32_t dt_q16, FixedCommand* out) {
    int32_t dir_x[kModuleCount], dir_y[kModuleCount];
    targets(cmd, beta, out, dir_x, dir_y);
    set_dt(dt_q16);
    transient(beta, dir_x, dir_y, out);
    wheel_rates(cmd.omega, out);
  }

 private:
  // Layer 2: beta_i,d, v_i,d and the target heading's unit vector.
  void targets(const FixedTwist& t, const Angle beta[kModuleCount], FixedCommand* out,
               int32_t dir_x[kModuleCount], int32_t dir_y[kModuleCount]) const {
    // omega in Q24 (|omega| < 64 rad/s): omega x [Q24 x Q14 >> 14 = Q24].
    const int32_t omega_q24 = t.omega * 256;
    // The heading and speed of the last u computed: a pure translation gives
    // every module the same u, and then one atan2 serves all four.
    int32_t last_ux = 0, last_uy = 0, c = kQ30One, s = 0, speed = 0;
    Angle heading = 0;
    bool have_last = false;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      // u = (vx - omega y, vy + omega x) [m/s] in Q24 (slow modules keep
      // their heading's precision: at 1e-4 m/s a Q16 u would have 6
      // significant bits); |u| < 2^7 m/s.
      const int32_t ux = t.vx * 256 - mul_s16<14>(omega_q24, g_.y[i]);
      const int32_t uy = t.vy * 256 + mul_s16<14>(omega_q24, g_.x[i]);
      if (!at_least(ux, uy, p_.speed_epsilon_q24)) {
        out->beta_d[i] = beta[i];
        out->speed_d[i] = 0;
        dir_x[i] = kQ30One;
        dir_y[i] = 0;
        out->moving[i] = false;
        continue;
      }
      if (!have_last || ux != last_ux || uy != last_uy) {
        heading = atan2_unit(uy, ux, &c, &s);
        // |u| as the projection of u on its own heading: Q24 x Q15 >> 15 = Q24,
        // then Q16 (a shift: avr-gcc calls the library divide for / 256).
        speed = (mul_s16<15>(ux, q15(c)) + mul_s16<15>(uy, q15(s))) >> 8;
        last_ux = ux;
        last_uy = uy;
        have_last = true;
      }
      const Angle beta_fwd = angle_sub(heading, g_.alpha[i]);
      const Angle err = angle_sub(beta_fwd, beta[i]);
      const bool reverse = angle_abs(err) > angle_add(kAngleQuarter, p_.flip_hysteresis);
      out->beta_d[i] = reverse ? angle_add(beta_fwd, kInt32Min) : beta_fwd;
      out->speed_d[i] = reverse ? -speed : speed;
      dir_x[i] = reverse ? -c : c;
      dir_y[i] = reverse ? -s : s;
      out->moving[i] = true;
    }
  }

  HTETRO_FIXED_INLINE static Angle clamp_angle(Angle x, Angle lo, Angle hi) {
    return x < lo ? lo : (x > hi ? hi : x);
  }
  /// Clamps a step to +-step_max and never past the remaining error.
  HTETRO_FIXED_INLINE static Angle limit_step(int32_t proposed, Angle remaining, Angle step_max) {
    const Angle s = clamp_angle(proposed, -step_max, step_max);
    return remaining >= 0 ? clamp_angle(s, 0, remaining) : clamp_angle(s, remaining, 0);
  }

  /// The PID's step for this tick, pid(e) * dt [Angle], saturated to int32
  /// (limit_step clamps it to +-step_max anyway):
  /// (kp e + ki integral + kd (e - prev) / dt) dt = kp dt e + ki dt integral + kd (e - prev).
  /// No 64-bit arithmetic: avr-gcc calls library routines for every int64
  /// compare and add.
  HTETRO_FIXED_INLINE int32_t pid_step(Angle e) {
    // integral += e dt, clamped [Angle s].
    integral_ = clamp32(sat_add32(integral_, mul_s16<16>(e, dt16_)), -p_.integral_max, p_.integral_max);
    // Saturating: kp dt reaches 5 (kp 50, dt 0.1 s).
    int32_t step = mul_kp_dt(e);
    if (p_.ki != 0) step = sat_add32(step, mul_shift_sat<16>(integral_, ki_dt_));
    if (p_.kd != 0 && has_previous_)
      step = sat_add32(step, mul_shift_sat<16>(angle_sub(e, previous_), p_.kd));
    previous_ = e;
    has_previous_ = true;
    return step;
  }

  /// e kp dt [Angle], saturated: one 32 x 16 multiply while kp dt < 0.5
  /// (kp 10, dt 0.02 s: 0.2), where the product cannot overflow.
  HTETRO_FIXED_INLINE int32_t mul_kp_dt(Angle e) const {
    return kp_dt_small_ ? mul_s16<16>(e, static_cast<int16_t>(kp_dt_)) : mul_shift_sat<16>(e, kp_dt_);
  }

  /// The per-dt constants, recomputed only when dt changes (the firmware's dt
  /// is the period times 1..5 ticks): gains x dt, step_max and 2 pi / dt.
  void set_dt(int32_t dt_q16) {
    if (dt_q16 == dt_q16_) return;
    dt_q16_ = dt_q16;
    kp_dt_ = mul_q16(p_.kp, dt_q16);
    kp_dt_small_ = kp_dt_ >= 0 && kp_dt_ < 32768;
    dt16_ =
        static_cast<int16_t>(dt_q16 < 32768 ? dt_q16 : 32767);  // dt < 0.5 s (the firmware caps it at 0.1 s)
    ki_dt_ = mul_q16(p_.ki, dt_q16);
    step_max_ = angle_from_rad_q16(mul_q16(p_.steer_rate_max, dt_q16));
    sincos(step_max_, &sin_step_max_, &cos_step_max_);  // the lambda rule's rate limits
    // beta_dot [rad/s, Q16] = delta [Angle] x (2 pi / 2^32) / dt x 2^16 = delta x k / 2^32,
    // k = 2 pi 2^32 / dt_q16 (one 64-bit division per dt change).
    rate_per_angle_ = static_cast<int32_t>(26986075409LL / dt_q16);
  }

  void transient(const Angle beta[kModuleCount], const int32_t dir_x[kModuleCount],
                 const int32_t dir_y[kModuleCount], FixedCommand* out) {
    // One short loop a quantity: a loop over many arrays keeps a pointer
    // per array, more than the AVR's registers hold, and spilled pointers
    // beyond the frame's 64-byte reach cost ~16 cycles an access.
    // phi holds the target headings for their spread, then the current ones
    // (steer_reference's); phi and err are members, first in the object (a
    // frame beyond the 64 bytes Y+q reaches costs ~16 cycles a spill).
    Angle* phi = scratch_phi_;
    Angle* err = scratch_err_;
    const bool* use = out->moving;
    for (uint8_t i = 0; i < kModuleCount; ++i) out->beta_error[i] = angle_sub(out->beta_d[i], beta[i]);
    for (uint8_t i = 0; i < kModuleCount; ++i) err[i] = angle_half_wrap(out->beta_error[i]);
    for (uint8_t i = 0; i < kModuleCount; ++i) phi[i] = angle_add(out->beta_d[i], g_.alpha[i]);
    const bool targets_parallel = heading_spread(phi, use) <= p_.parallel_tolerance;
    for (uint8_t i = 0; i < kModuleCount; ++i) phi[i] = angle_add(beta[i], g_.alpha[i]);
    for (uint8_t i = 0; i < kModuleCount; ++i) out->delta[i] = 0;
    uint8_t moving = 0, m = 0;
    Angle m_error = 0;  // |err[m]|
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (!use[i]) continue;
      const Angle e = angle_abs(err[i]);
      if (moving == 0 || e > m_error) {
        m = i;
        m_error = e;
      }
      ++moving;
    }
    out->reference = m;
    // alignment = current heading . target heading = cos(beta_error): one
    // table read; the heading vectors themselves only for the lambda rule.
    for (uint8_t i = 0; i < kModuleCount; ++i)
      out->alignment[i] = use[i] ? cos_q30(out->beta_error[i]) : kQ30One;
    const Angle step_max = step_max_;
    Angle* delta = out->delta;

    if (moving == 0) {
      out->mode = TransientMode::Idle;
      integral_ = 0;
      has_previous_ = false;
    } else if (targets_parallel && heading_spread(phi, use) <= p_.parallel_tolerance) {
      out->mode = TransientMode::Parallel;
      if (last_mode_ != TransientMode::Parallel) reset_pid();
      // gamma_e = mean of the used errors: the sum of quarters (|err| <=
      // pi/2 = 2^30, so four quarters fit), times 4 / moving by shifts (4/3
      // as 1 + 21845 / 2^16).
      Angle quarters = 0;
      for (uint8_t i = 0; i < kModuleCount; ++i) {
        if (use[i]) quarters += err[i] >> 2;
      }
      const Angle gamma_e = moving == 4   ? quarters
                            : moving == 2 ? quarters * 2
                            : moving == 1 ? quarters * 4
                                          : quarters + mul_s16<16>(quarters, 21845);  // 4/3 - 5e-6
      const Angle common = limit_step(pid_step(gamma_e), gamma_e, step_max);
      Angle remaining = 0;
      for (uint8_t i = 0; i < kModuleCount; ++i) {
        if (!use[i]) continue;
        const Angle own_error = err[i] - gamma_e;  // both within +-pi/2: no overflow
        const Angle own = limit_step(mul_kp_dt(own_error), own_error, step_max);
        delta[i] = clamp_angle(sat_add32(common, own), -step_max, step_max);
        const Angle rem = angle_abs(err[i] - delta[i]);
        remaining = rem > remaining ? rem : remaining;
      }
      if (remaining < p_.steer_settle) {
        for (uint8_t i = 0; i < kModuleCount; ++i) {
          if (use[i] && angle_abs(err[i]) <= step_max) delta[i] = err[i];
        }
      }
    } else {
      steer_reference(phi, err, use, dir_x, dir_y, m, out);
    }
    last_mode_ = out->mode;
    last_reference_ = m;
    // beta_dot = delta / dt [rad/s, Q16] (set_dt).
    for (uint8_t i = 0; i < kModuleCount; ++i) out->beta_dot[i] = mul_s32<32>(delta[i], rate_per_angle_);
  }

  /// The moving, non-parallel tick: the reference module's PID step, then
  /// the lambda rule in the body frame, the cot frame, or the proportional
  /// fallback (out->mode). Out of line: its vectors stay off the parallel
  /// tick's frame.
  HTETRO_FIXED_NOINLINE void steer_reference(const Angle phi[kModuleCount], const Angle err[kModuleCount],
                                             const bool use[kModuleCount], const int32_t dir_x[kModuleCount],
                                             const int32_t dir_y[kModuleCount], uint8_t m,
                                             FixedCommand* out) {
    const Angle step_max = step_max_;
    Angle* delta = out->delta;
    if (last_mode_ == TransientMode::Idle || last_mode_ == TransientMode::Parallel || last_reference_ != m) {
      reset_pid();
    }
    const Angle em = err[m];
    Angle dm = limit_step(pid_step(em), em, step_max);
    if (angle_abs(em - dm) < p_.steer_settle && angle_abs(em) <= step_max) dm = em;
    if (em == 0 || dm == em) {
      // f >= 1: the reference arrives this tick, and with it every module (c1).
      out->mode = TransientMode::LambdaTan;
      for (uint8_t i = 0; i < kModuleCount; ++i) {
        if (use[i]) delta[i] = clamp_angle(err[i], -step_max, step_max);
      }
    } else {
      int32_t hx[kModuleCount], hy[kModuleCount];
      heading_vectors(phi, use, hx, hy);
      if (lambda_steps(hx, hy, dir_x, dir_y, err, use, m, dm, false, step_max, delta)) {
        out->mode = TransientMode::LambdaTan;
      } else if (lambda_steps(hx, hy, dir_x, dir_y, err, use, m, dm, true, step_max, delta)) {
        out->mode = TransientMode::LambdaCot;
      } else {
        out->mode = TransientMode::Proportional;
        // f err_i with f = dm / em in [0, 1) (dm has em's sign, |dm| < |em|).
        const int32_t f = ratio_q30(static_cast<int32_t>(magnitude(dm)), static_cast<int32_t>(magnitude(em)));
        for (uint8_t i = 0; i < kModuleCount; ++i) {
          if (use[i]) delta[i] = clamp_angle(mul_q30_shared(err[i], f), -step_max, step_max);
        }
      }
    }
  }

  /// Unit vectors of the current headings (Q30).
  static void heading_vectors(const Angle phi[kModuleCount], const bool use[kModuleCount],
                              int32_t hx[kModuleCount], int32_t hy[kModuleCount]) {
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      hx[i] = kQ30One;
      hy[i] = 0;
      if (use[i]) sincos(phi[i], &hy[i], &hx[i]);
    }
  }

  void reset_pid() {
    integral_ = 0;
    has_previous_ = false;
  }

  /// A unit vector as a line in the body frame (cot = false) or the frame
  /// turned by +90 deg: (sin, cos) there, folded to cos >= 0. Q30.
  static void in_frame(int32_t x, int32_t y, bool cot, int32_t* s, int32_t* c) {
    int32_t ss = cot ? -x : y;
    int32_t cc = cot ? y : x;
    if (cc < 0) {
      ss = -ss;
      cc = -cc;
    }
    *s = ss;
    *c = cc;
  }

  /// Rule (*) of steering_transient.hpp in the body or the cot frame.
  bool lambda_steps(const int32_t hx[kModuleCount], const int32_t hy[kModuleCount],
                    const int32_t dir_x[kModuleCount], const int32_t dir_y[kModuleCount],
                    const Angle err[kModuleCount], const bool use[kModuleCount], uint8_t m, Angle dm,
                    bool cot, Angle step_max, Angle delta[kModuleCount]) const {
    // sin and cos of step_max (set_dt), for the rate limits.
    const int32_t sin_st = sin_step_max_, cos_st = cos_step_max_;
    const int32_t near_singular = 53687091L;  // 0.05 in Q30
    // e[i] = sin(a_i,d - a_i) = sd c - cd s, shared by the rate limits and the steps.
    int32_t s[kModuleCount], c[kModuleCount], sd[kModuleCount], cd[kModuleCount], e[kModuleCount];
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (!use[i]) continue;
      in_frame(hx[i], hy[i], cot, &s[i], &c[i]);
      in_frame(dir_x[i], dir_y[i], cot, &sd[i], &cd[i]);
      if (c[i] < near_singular || cd[i] < near_singular) return false;
      // c cd + s sd < 0 needs s and sd of opposite signs (c, cd >= 0.05 here,
      // and the products round toward zero): otherwise no products.
      if ((s[i] < 0) != (sd[i] < 0) && s[i] != 0 && sd[i] != 0 &&
          mul_q30_shared(c[i], cd[i]) + mul_q30_shared(s[i], sd[i]) < 0) {
        return false;
      }
      e[i] = mul_q30_shared(sd[i], c[i]) - mul_q30_shared(cd[i], s[i]);
    }
    int32_t sin_dm, cos_dm;
    sincos(dm, &sin_dm, &cos_dm);
    const int32_t cos_next = mul_q30_shared(c[m], cos_dm) - mul_q30_shared(s[m], sin_dm);
    const int32_t sin_e = e[m];
    if (cos_next < near_singular || abs32(sin_e) < 1074) return false;  // 1e-6 in Q30
    // w_ref = clamp(sin_dm cd_m / (cos_next sin_e), 0, 1), Q30.
    const int32_t n_ref = mul_q30_shared(sin_dm, cd[m]);
    const int32_t d_ref = mul_q30_shared(cos_next, sin_e);  // != 0: cos_next >= 0.05, |sin_e| >= 1e-6
    int32_t w_ref = 0;
    if (n_ref != 0 && d_ref != 0 && (n_ref > 0) == (d_ref > 0)) {
      w_ref = ratio_q30(static_cast<int32_t>(magnitude(n_ref)), static_cast<int32_t>(magnitude(d_ref)));
    }
    int32_t w = w_ref;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (!use[i] || i == m || angle_abs(err[i]) <= step_max) continue;
      const int32_t sst = err[i] > 0 ? sin_st : -sin_st;
      const int32_t cn = mul_q30_shared(c[i], cos_st) - mul_q30_shared(s[i], sst);
      if (cn < near_singular) return false;
      const int32_t n = mul_q30_shared(sst, cd[i]);
      const int32_t d = mul_q30_shared(cn, e[i]);
      if (d == 0) continue;                          // +-inf or NaN in the reference: never taken
      if (n != 0 && ((n > 0) != (d > 0))) continue;  // wi < 0
      const int32_t an = static_cast<int32_t>(magnitude(n)), ad = static_cast<int32_t>(magnitude(d));
      if (an >= mul_q30_shared(ad, w)) continue;  // wi >= w
      w = ratio_q30(an, ad);
    }
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (!use[i]) continue;
      if (i == m && w == w_ref) {
        delta[i] = dm;
        continue;
      }
      // The reference's step atan2(num c - den s, den c + num s) with
      // num = (1 - w) s cd + w sd c, den = c cd reduces (c^2 + s^2 = 1) to
      // atan2(c w e, cd + s w e), e = sd c - cd s: 4 multiplies instead of 9.
      const int32_t we = mul_q30_shared(w, e[i]);
      delta[i] =
          clamp_angle(atan2(mul_q30_shared(c[i], we), cd[i] + mul_q30_shared(s[i], we)), -step_max, step_max);
    }
    return true;
  }

  /// n / d < num / den for n >= 0, d > 0, num >= 0, den > 0 (exact).
  static bool scale_below(int32_t n, int32_t d, int32_t num, int32_t den) {
    if (num == den) return n < d;  // against 1: no products
    return product_less(static_cast<uint32_t>(n), static_cast<uint32_t>(den), static_cast<uint32_t>(num),
                        static_cast<uint32_t>(d));
  }

  // Section III-C: wheel rates with one common propulsion scale.
  //
  // The per-module terms in one pass; in the common case (no steering
  // saturation, no wheel that limits the propulsion: scale 1) the rates
  // straight from them, any other tick through wheel_rates_limited (out of
  // line: its products and divisions stay off the common path's registers).
  void wheel_rates(int32_t omega, FixedCommand* out) const {
    const int32_t w = p_.wheel_rate_max;
    const int32_t k_omega = mul_s32<16>(p_.k_steer, omega);
    // Short loops, a few arrays each (transient's note: no spilled pointers).
    // The propulsion terms in out->left / right themselves, each replaced by
    // its wheel's rate at the end: the frame stays within Y+q's 64 bytes.
    int32_t* prop_l = out->left;
    int32_t* prop_r = out->right;
    int32_t steer[kModuleCount];
    for (uint8_t i = 0; i < kModuleCount; ++i)
      out->speed[i] = mul_s16<15>(out->speed_d[i], q15(out->alignment[i]));  // m/s Q16
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      const int32_t v = out->speed[i];
      // v / r_w [rad/s Q16]: one 32 x 16 multiply with v in Q15 while
      // |v| < 1 m/s (within 2^-15 m/s), the full one above.
      const int32_t vi = (v > -65536 && v < 65536)
                             ? mul_s16<15>(p_.inv_wheel_radius, static_cast<int16_t>(v >> 1))
                             : mul_s32<16>(v, p_.inv_wheel_radius);
      prop_l[i] = vi - k_omega;
      prop_r[i] = vi + k_omega;
    }
    int32_t steer_peak = 0;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      // k beta_dot [rad/s Q16]: beta_dot in Q12 (|beta_dot| <= steer_rate_max
      // <= 6 rad/s < 8, within 2.4e-4 rad/s), k_steer x 4 (d / r_w <= 100).
      const int32_t st =
          mul_s16<14>(k_steer_x4_, static_cast<int16_t>(bits16<4>(static_cast<uint32_t>(out->beta_dot[i]))));
      steer[i] = st;
      steer_peak = max32(steer_peak, abs32(st));
    }
    bool limited = false;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      const int32_t pl = prop_l[i], pr = prop_r[i], st = steer[i];
      // The wheel limits the scale when |P| > w -+ sign(P) S (what
      // wheel_rates_limited's search finds, while |S| <= w).
      limited = limited || (pl < 0 ? w - st : w + st) < abs32(pl) || (pr < 0 ? w + st : w - st) < abs32(pr);
    }
    out->steering_saturated = steer_peak > w;
    if (out->steering_saturated || limited) {
      wheel_rates_limited(prop_l, prop_r, steer, steer_peak, out);
      return;
    }
    out->propulsion_scale = kQ30One;
    for (uint8_t i = 0; i < kModuleCount; ++i) prop_l[i] = clamp32(prop_l[i] - steer[i], -w, w);
    for (uint8_t i = 0; i < kModuleCount; ++i) prop_r[i] = clamp32(prop_r[i] + steer[i], -w, w);
  }

  /// The steering terms scaled into the limit when one exceeds it (peak >
  /// w), then s = min(1, min over wheels of (w -+ sign(P) S) / |P|) on the
  /// propulsion terms and the speeds. prop_l, prop_r may be out->left,
  /// out->right (each element read before its wheel's rate replaces it).
  HTETRO_FIXED_NOINLINE void wheel_rates_limited(const int32_t prop_l[kModuleCount],
                                                 const int32_t prop_r[kModuleCount],
                                                 int32_t steer[kModuleCount], int32_t steer_peak,
                                                 FixedCommand* out) const {
    const int32_t w = p_.wheel_rate_max;
    if (out->steering_saturated) {
      const int32_t scale = ratio_q30(w, steer_peak);
      for (uint8_t i = 0; i < kModuleCount; ++i) steer[i] = mul_q30_shared(steer[i], scale);
    }
    // As num/den; while no wheel has limited it (num = den = 1) the
    // comparison is n < d.
    int32_t num = 1, den = 1;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      const int32_t pl = prop_l[i], pr = prop_r[i];
      const int32_t nl = pl < 0 ? w - steer[i] : w + steer[i], dl = abs32(pl);
      const int32_t nr = pr < 0 ? w + steer[i] : w - steer[i], dr = abs32(pr);
      // nl, nr >= 0: |steer| <= w after the steering scale.
      if (dl > 0 && scale_below(nl, dl, num, den)) {
        num = nl;
        den = dl;
      }
      if (dr > 0 && scale_below(nr, dr, num, den)) {
        num = nr;
        den = dr;
      }
    }
    const int32_t s = ratio_q30(num, den);  // clamp(num / den, 0, 1)
    out->propulsion_scale = s;
    const bool full = s == kQ30One;  // no wheel limits the propulsion: no multiplies
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      out->left[i] = clamp32((full ? prop_l[i] : mul_q30_shared(prop_l[i], s)) - steer[i], -w, w);
      out->right[i] = clamp32((full ? prop_r[i] : mul_q30_shared(prop_r[i], s)) + steer[i], -w, w);
      if (!full) out->speed[i] = mul_q30_shared(out->speed[i], s);
    }
  }

  Angle scratch_phi_[kModuleCount] = {0, 0, 0, 0};  ///< transient's headings (no state: scratch)
  Angle scratch_err_[kModuleCount] = {0, 0, 0, 0};  ///< transient's folded errors (scratch)
  FixedParams p_ = FixedParams();
  FixedGeometry g_ = FixedGeometry();
  int32_t integral_ = 0;  ///< [Angle s]
  Angle previous_ = 0;
  bool has_previous_ = false;
  int32_t dt_q16_ = 0;                                 ///< dt of the cached constants (0: none)
  int32_t kp_dt_ = 0, ki_dt_ = 0;                      ///< gains x dt, Q16
  bool kp_dt_small_ = false;                           ///< kp_dt_ fits int16 (mul_kp_dt)
  int16_t dt16_ = 0;                                   ///< dt [s] Q16 as int16
  Angle step_max_ = 0;                                 ///< steer_rate_max dt
  int32_t sin_step_max_ = 0, cos_step_max_ = kQ30One;  ///< of step_max_, Q30
  int32_t rate_per_angle_ = 0;                         ///< 2 pi 2^32 / dt_q16 (set_dt)
  int32_t k_steer_x4_ = 0;                             ///< d / r_w, Q18 (wheel_rates)
  TransientMode last_mode_ = TransientMode::Idle;
  uint8_t last_reference_ = 0xFF;
};

}  // namespace fixed
}  // namespace htetro
