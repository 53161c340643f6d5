// The ICR-path transient (icr_path_transient.hpp) in fixed point, for the
// ATmega2560's tick: a function-by-function mirror of IcrPathTransient<T>
// (same names, same steps, same branches), so a change to the reference
// ports line by line. The reference stays the definition;
// tests/core/test_fixed_icr_path.cpp checks this tick against
// IcrPathTransient<double> on random cases over every shape, and tests/avr
// checks that the AVR build computes the same bits as the host.
//
// Formats (fixed_math.hpp): X (the scaled twist's direction) and unit
// vectors Q30; axis velocities u_i(X) and positions over L Q28 (|u| < 3);
// speeds [m/s], rates [rad/s], the command's norm and dt Q16; angles and
// steps binary; t, kappa and shares Q30. Differences from the reference, by
// design (all below the comparison test's tolerances):
//   - the braking bound's step r dt = decel dt (sqrt(dt^2 + 2 e / decel) - dt)
//     is computed as the equal 2 e D / (sqrt(D^2 + 2 e D) + D), D = decel dt^2
//     (no cancellation), with D capped at 8 rad;
//   - inverse iteration (fit_start) rescales by powers of two between its
//     steps and normalises once at the end (the direction is the same);
//   - largest_step scales a and d by a common power of two first (the
//     inequality is homogeneous in them);
//   - fit_speed_to_slew keeps its bounds as ratios compared by cross
//     products (one division at the end, as constrained_wheel_rates does);
//   - emit takes X(t) itself as the fit of its commanded lines where no
//     module is held and the lines fix their ICR (fixes_the_icr: the
//     reference's inverse iteration returns X(t) within 2e-6 there).
//
// Cost on the ATmega2560 (tests/avr/test_fixed_icr_avr.cpp, 700 random
// ticks, which also prints the cycles phase by phase): ~133,500 cycles
// median without the slew, ~169,000 with it and up to ~1.0 M where the
// slew's bisection runs (eight more path points, each an emit, ~34k, and a
// fit_speed_to_slew, ~18k): it does not fit the 320,000-cycle tick in the
// worst case and is not wired into the firmware (app/core_controller.cpp
// still runs the float ModuleController for this mode). Where a tick's
// cycles go (means): the fit of the measured lines ~29k (the normal matrix,
// the exact adjugate, four 3x3 products), the path step ~33k (four
// largest_step quadratics), emit ~32k (its fit is skipped where the
// commanded lines fix their ICR: fixes_the_icr), the end lines and the flip
// ~12k, the slew's braking bounds ~13k. The bisection's probes compute only
// what depends on their t (emit and fit_speed_to_slew); fewer probes need
// a different search in the reference.
#pragma once

#include <stdint.h>

#include "htetro/fixed/fixed_concurrency.hpp"
#include "htetro/fixed/fixed_controller.hpp"
#include "htetro/fixed/fixed_icr_math.hpp"
#include "htetro/fixed/fixed_math.hpp"
#include "htetro/params.hpp"
#include "htetro/shape.hpp"
#include "htetro/steering_transient.hpp"  // TransientMode

// HTETRO_ICR_PHASE(k): a hook at the end of each phase of step() (k =
// 0x30.., see tests/avr/test_fixed_icr_avr.cpp, which names them); the AVR
// vector program defines it as a GPIOR0 write, everything else as nothing.
#ifndef HTETRO_ICR_PHASE
#define HTETRO_ICR_PHASE(n)
#endif
namespace htetro {
namespace fixed {

/// RobotParams for the ICR path in fixed point (fixed_icr_params()).
struct FixedIcrParams {
  int32_t inv_L;             ///< 1 / block_side [1/m], Q16
  int32_t L;                 ///< block_side [m], Q16
  int32_t inv_wheel_radius;  ///< [1/m], Q16
  int32_t k_steer;           ///< d / r_w [-], Q16
  int32_t wheel_rate_max;    ///< [rad/s], Q16
  int32_t steer_rate_max;    ///< [rad/s], Q16
  int32_t kp;                ///< steer_kp [1/s], Q16
  int32_t sin_settle;        ///< sin(steer_settle), Q30
  int32_t speed_epsilon;     ///< [m/s], Q16 (at least 1)
  Angle parallel_tolerance;
};

/// Axis positions over the block side (x_i / L, y_i / L), Q28, with the Q14
/// positions and chassis offsets of fixed_geometry().
struct FixedIcrGeometry {
  int32_t px[kModuleCount];
  int32_t py[kModuleCount];
  FixedGeometry g;
};

/// Set-up time (float allowed): the parameters in fixed point.
template <typename T>
FixedIcrParams fixed_icr_params(const RobotParams<T>& p) {
  FixedIcrParams f;
  const FixedParams q = fixed_params(p);
  f.L = to_q16(static_cast<float>(p.block_side));
  f.inv_L = to_q16(1.0f / static_cast<float>(p.block_side));
  f.inv_wheel_radius = q.inv_wheel_radius;
  f.k_steer = q.k_steer;
  f.wheel_rate_max = q.wheel_rate_max;
  f.steer_rate_max = q.steer_rate_max;
  f.kp = q.kp;
  int32_t c;
  sincos(q.steer_settle, &f.sin_settle, &c);
  f.speed_epsilon = to_q16(static_cast<float>(p.speed_epsilon));
  if (f.speed_epsilon < 1) f.speed_epsilon = 1;
  f.parallel_tolerance = q.parallel_tolerance;
  return f;
}

/// The geometry over the block side, from the fixed core's (integers only:
/// the same bits on every target). L_q16: block_side [m], Q16.
inline FixedIcrGeometry fixed_icr_geometry(const FixedGeometry& g, int32_t L_q16) {
  FixedIcrGeometry f;
  f.g = g;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    // (x / 2^14) / (L / 2^16) 2^28 = x 2^30 / L.
    f.px[i] = sdiv_frac(g.x[i], static_cast<uint32_t>(L_q16), 30);
    f.py[i] = sdiv_frac(g.y[i], static_cast<uint32_t>(L_q16), 30);
  }
  return f;
}

struct FixedVec3 {
  int32_t x, y, z;
};
struct FixedVec2 {
  int32_t x, y;
};

/// WheelSlew in fixed point: the last applied wheel rates and the step, Q16 rad/s.
struct FixedSlew {
  int32_t left[kModuleCount];
  int32_t right[kModuleCount];
  int32_t step;
};

/// The wheel rates of constrained_wheel_rates (wheel_rates.hpp), Q16 rad/s.
struct FixedWheels {
  int32_t left[kModuleCount];
  int32_t right[kModuleCount];
  int32_t propulsion_scale;  ///< Q30
  bool steering_saturated;
};

/// One tick's output (the reference's TransientOutput, targets, speeds and wheels).
struct FixedIcrCommand {
  FixedWheels wheels;
  int32_t beta_dot[kModuleCount];  ///< [rad/s], Q16
  Angle delta[kModuleCount];       ///< steering step this tick (beta_dot dt)
  int32_t speed[kModuleCount];     ///< along the measured heading, before the common scale [m/s], Q16
  Angle beta_d[kModuleCount];      ///< targets
  int32_t speed_d[kModuleCount];   ///< signed target speeds [m/s], Q16
  bool moving[kModuleCount];
  Angle phi_next[kModuleCount];  ///< commanded headings at the end of the tick (F_b)
  bool use[kModuleCount];        ///< driving
  FixedTwist executed;           ///< the twist driven (before the common scale), Q16
  int32_t progress;              ///< t, Q30
  TransientMode mode;
  uint8_t reference;
};

/// The steering part of constrained_wheel_rates (wheel_rates.hpp): each
/// module's k_steer beta_dot [rad/s] Q16, scaled by one common factor to
/// wheel_rate_max when the largest exceeds it (*saturated then).
inline void fixed_steering_parts(const int32_t beta_dot[kModuleCount], const FixedIcrParams& p,
                                 int32_t steer[kModuleCount], bool* saturated) {
  int32_t steer_peak = 0;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    steer[i] = mul_s32<16>(p.k_steer, beta_dot[i]);
    steer_peak = max32(steer_peak, abs32(steer[i]));
  }
  *saturated = steer_peak > p.wheel_rate_max;
  if (*saturated) {
    const int32_t sc = ratio_q30(p.wheel_rate_max, steer_peak);
    for (uint8_t i = 0; i < kModuleCount; ++i) steer[i] = mul_s32<30>(steer[i], sc);
  }
}

/// constrained_wheel_rates for given steering parts (fixed_steering_parts):
/// v [m/s] and omega [rad/s], Q16.
inline FixedWheels fixed_wheels_with_steering(const int32_t v[kModuleCount],
                                              const int32_t steer[kModuleCount], bool steering_saturated,
                                              int32_t omega, const FixedIcrParams& p) {
  const int32_t w = p.wheel_rate_max;
  const int32_t k_omega = mul_s32<16>(p.k_steer, omega);
  int32_t prop_l[kModuleCount], prop_r[kModuleCount];
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    const int32_t vi = mul_s32<16>(v[i], p.inv_wheel_radius);
    prop_l[i] = sat_add32(vi, -k_omega);
    prop_r[i] = sat_add32(vi, k_omega);
  }
  FixedWheels out;
  out.steering_saturated = steering_saturated;
  // s = min(1, min (w - sign(P) S) / |P|) as a ratio num / den.
  int32_t num = 1, den = 1;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    const int32_t pl = prop_l[i], pr = prop_r[i];
    const int32_t nl = w + (pl < 0 ? -steer[i] : steer[i]), dl = abs32(pl);
    const int32_t nr = w - (pr < 0 ? -steer[i] : steer[i]), dr = abs32(pr);
    // n / d >= 1 >= num / den (n >= d) cannot lower s: no products then.
    if (dl > 0 && nl < dl && ratio_less(nl, static_cast<uint32_t>(dl), num, static_cast<uint32_t>(den))) {
      num = nl;
      den = dl;
    }
    if (dr > 0 && nr < dr && ratio_less(nr, static_cast<uint32_t>(dr), num, static_cast<uint32_t>(den))) {
      num = nr;
      den = dr;
    }
  }
  const int32_t s = ratio_q30(num, den);
  out.propulsion_scale = s;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    // s = 1 (no propulsion limit): the products are the parts themselves.
    const int32_t sl = s == kQ30One ? prop_l[i] : mul_s32<30>(prop_l[i], s);
    const int32_t sr = s == kQ30One ? prop_r[i] : mul_s32<30>(prop_r[i], s);
    out.left[i] = clamp32(sat_add32(sl, -steer[i]), -w, w);
    out.right[i] = clamp32(sat_add32(sr, steer[i]), -w, w);
  }
  return out;
}

/// constrained_wheel_rates in fixed point: v [m/s] and beta_dot [rad/s],
/// omega [rad/s], all Q16.
inline FixedWheels fixed_constrained_wheel_rates(const int32_t v[kModuleCount],
                                                 const int32_t beta_dot[kModuleCount], int32_t omega,
                                                 const FixedIcrParams& p) {
  int32_t steer[kModuleCount];
  bool saturated = false;
  fixed_steering_parts(beta_dot, p, steer, &saturated);
  return fixed_wheels_with_steering(v, steer, saturated, omega, p);
}

/// constrained_wheel_rates of a module set with no propulsion: the steering
/// parts alone (left -S, right +S; the propulsion scale 1).
inline FixedWheels fixed_steering_wheel_rates(const int32_t steer[kModuleCount], bool steering_saturated,
                                              const FixedIcrParams& p) {
  FixedWheels out;
  out.steering_saturated = steering_saturated;
  out.propulsion_scale = kQ30One;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    out.left[i] = clamp32(-steer[i], -p.wheel_rate_max, p.wheel_rate_max);
    out.right[i] = clamp32(steer[i], -p.wheel_rate_max, p.wheel_rate_max);
  }
  return out;
}

class FixedIcrPath {
 public:
  void set_params(const FixedIcrParams& p) {
    p_ = p;
    dt_q16_ = 0;
    reset();
  }
  void set_geometry(const FixedIcrGeometry& g) {
    g_ = g;
    reset();
  }
  const FixedIcrParams& params() const { return p_; }
  const FixedIcrGeometry& geometry() const { return g_; }
  void reset() { have_prev_ = false; }
  uint32_t transients_started() const { return started_; }
  uint32_t infeasible_ticks() const { return infeasible_; }
  uint32_t slew_waits() const { return slew_waits_; }
  FixedVec3 commanded_icr() const { return lines_icr_; }
  FixedVec3 executed_icr() const { return prev_; }
  /// The least-squares ICR of unit lines h (Q30) of this geometry, by
  /// inverse iteration from `from` (step's fit of the measured lines), and
  /// whether lines known to meet in one point fix it well enough that
  /// this fit is that point within 2e-6 (emit then takes X(t) itself).
  FixedVec3 fit_of_lines(const FixedVec2 h[kModuleCount], const FixedVec3& from) const {
    return fit_start(h, from);
  }
  bool lines_fix_their_icr(const FixedVec2 h[kModuleCount]) const { return fixes_the_icr(normal_matrix(h)); }

  /// One tick (IcrPathTransient::step): cmd Q16, measured angles, dt Q16 s
  /// (> 0), slew (nullptr: none).
  void step(const FixedTwist& cmd, const Angle beta[kModuleCount], int32_t dt_q16, const FixedSlew* slew,
            FixedIcrCommand* out) {
    set_dt(dt_q16);
    Plan pl;
    pl.step_max = step_max_;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      pl.phi[i] = angle_add(beta[i], g_.g.alpha[i]);
      sincos(pl.phi[i], &pl.h[i].y, &pl.h[i].x);
      out->beta_dot[i] = 0;
      out->delta[i] = 0;
      out->speed[i] = 0;
      out->beta_d[i] = beta[i];
      out->speed_d[i] = 0;
      out->moving[i] = false;
      out->phi_next[i] = pl.phi[i];
      out->use[i] = false;
    }
    out->mode = TransientMode::Idle;
    out->reference = 0;
    out->progress = 0;
    out->executed = FixedTwist{0, 0, 0};
    const int32_t zeros[kModuleCount] = {0, 0, 0, 0};
    out->wheels = fixed_steering_wheel_rates(zeros, false, p_);

    // (v_x, v_y, omega L) in Q24 (omega L rounded in Q16 would move the
    // ICR of a slow command by 1e-4).
    const int32_t kQ24Max = (1L << 23) - 1;  // |v| < 128 m/s in Q16 before the shift
    const int32_t raw[3] = {clamp32(cmd.vx, -kQ24Max, kQ24Max) * 256,
                            clamp32(cmd.vy, -kQ24Max, kQ24Max) * 256,
                            mul_s32<16>(clamp32(cmd.omega, -kQ24Max, kQ24Max), p_.L * 256)};
    int32_t x1[3];
    uint32_t norm = 0;  // Q24
    if (!unit_vector(raw, 3, x1, &norm) || (norm >> 8) < static_cast<uint32_t>(p_.speed_epsilon) ||
        norm > static_cast<uint32_t>(kInt32Max)) {
      reset();
      return;
    }
    pl.norm = static_cast<int32_t>(norm >> 4);  // Q20
    pl.x1 = {x1[0], x1[1], x1[2]};
    HTETRO_ICR_PHASE(0x30);

    // 1. Where the path starts.
    FixedVec3 xs = fit_start(pl.h, pl.x1);
    HTETRO_ICR_PHASE(0x31);
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      pl.b[i] = axis_velocity(pl.x1, i);
      pl.b_norm[i] = static_cast<int32_t>(hypot2(pl.b[i].x, pl.b[i].y));
    }

    // 2. The flip.
    const bool jumped = have_prev_ && dot(pl.x1, target_) < kRestartCos;
    const bool fresh = !have_prev_ || jumped;
    if (!fresh && dot(xs, prev_) < 0) xs = neg(xs);
    if (fresh) {
      xs = choose_flip(xs, pl.x1, pl.b, pl.b_norm);
      ++started_;
    }

    HTETRO_ICR_PHASE(0x32);
    // The per-module step limit (braking bound with the slew).
    const Braking brake = braking(slew != nullptr ? slew->step : 0);
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      pl.step_i[i] = pl.step_max;
      if (slew == nullptr || !(p_.k_steer > 0) || pl.b_norm[i] < kAtIcr) continue;
      const int32_t cr = abs32(cross(pl.h[i], pl.b[i]));
      const int32_t dp = abs32(mul_s32<30>(pl.h[i].x, pl.b[i].x) + mul_s32<30>(pl.h[i].y, pl.b[i].y));
      const Angle e = atan2(cr, dp);  // in [0, pi/2]
      pl.step_i[i] = min32(pl.step_max, max32(braking_step(e, brake), mul_s32<30>(pl.step_max, kMinStep)));
    }

    // 3./4. Time scaling.
    bool settled = true;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (pl.b_norm[i] < kAtIcr) continue;
      if (abs32(cross(pl.h[i], pl.b[i])) > mul_s32<30>(p_.sin_settle, pl.b_norm[i])) settled = false;
    }
    int32_t t_cap = kQ30One;
    if (!settled && p_.kp > 0) t_cap = min32(kQ30One, kp_dt_q30_);
    int32_t s_i[kModuleCount];
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      int32_t c;
      if (pl.step_i[i] == step_max_) {
        s_i[i] = sin_step_max_;  // set_dt's
      } else {
        sincos(pl.step_i[i], &s_i[i], &c);
      }
    }
    HTETRO_ICR_PHASE(0x33);
    uint8_t limiting = 0;
    // First within the braking-bounded steps (X_s, then the last commanded
    // ICR); if neither, the same starts held with the rate limit's step.
    const FixedVec3 xs0 = xs;
    int32_t t = -kQ30One;
    for (uint8_t pass = 0; pass < 2 && t < 0; ++pass) {
      const bool hold = pass == 1;
      t = path_step(pl.h, xs0, pl.b, s_i, hold, t_cap, &limiting);
      xs = xs0;
      if (t < 0 && have_prev_) {
        FixedVec3 xm = lines_icr_;
        if (dot(xm, xs0) < 0) xm = neg(xm);
        const int32_t tm = path_step(pl.h, xm, pl.b, s_i, hold, t_cap, &limiting);
        if (tm >= 0) {
          xs = xm;
          t = tm;
        }
      }
    }
    bool wait = false;
    if (t < 0) {
      wait = true;
      t = 0;
    }
    pl.xs = xs;
    for (uint8_t i = 0; i < kModuleCount; ++i) pl.a[i] = axis_velocity(xs, i);

    HTETRO_ICR_PHASE(0x34);
    // 5./6. The commanded lines of X(t) and the twist driven.
    Emit e;
    emit(pl, t, wait, &e);
    HTETRO_ICR_PHASE(0x35);
    FixedWheels wheels = fixed_constrained_wheel_rates(e.speed, e.beta_dot, e.executed.omega, p_);
    HTETRO_ICR_PHASE(0x36);
    if (slew != nullptr && !within_slew(wheels, *slew)) {
      bool ok = !wait && fit_speed_to_slew(&e, *slew, &wheels);
      if (!ok && !wait && t > 0) {
        Emit e0;
        emit(pl, 0, false, &e0);
        FixedWheels w0;
        if (fit_speed_to_slew(&e0, *slew, &w0)) {
          int32_t lo = 0, hi = t;
          e = e0;
          wheels = w0;
          for (uint8_t k = 0; k < kBisections; ++k) {
            const int32_t mid = (lo >> 1) + (hi >> 1) + (lo & hi & 1);
            Emit em;
            HTETRO_ICR_PHASE(0x3a);
            emit(pl, mid, false, &em);
            HTETRO_ICR_PHASE(0x3b);
            FixedWheels wm;
            const bool fits = fit_speed_to_slew(&em, *slew, &wm);
            HTETRO_ICR_PHASE(0x3c);
            if (fits) {
              lo = mid;
              e = em;
              wheels = wm;
            } else {
              hi = mid;
            }
          }
          t = lo;
          ok = true;
        }
      }
      if (!ok) {
        if (!wait) {
          wait = true;
          t = 0;
          emit(pl, 0, true, &e);
        }
        wait_within_slew(*slew, &e, &wheels);
        ++slew_waits_;
      }
    }
    HTETRO_ICR_PHASE(0x37);
    if (wait) ++infeasible_;

    // State for the next tick.
    if (e.valid) {
      lines_icr_ = e.lines;
      prev_ = e.xh;
      have_prev_ = true;
    }
    target_ = pl.x1;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      out->beta_dot[i] = e.beta_dot[i];
      out->delta[i] = e.delta[i];
      out->speed[i] = e.speed[i];
      out->phi_next[i] = e.phi_next[i];
      out->use[i] = e.use[i];
    }
    out->executed = e.executed;
    out->wheels = wheels;

    // Targets: the end lines, pointing the way continuity along the arc leads.
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (pl.b_norm[i] < kAtIcr) continue;
      const bool back = mul_s32<30>(pl.a[i].x, pl.h[i].x) + mul_s32<30>(pl.a[i].y, pl.h[i].y) < 0;
      const int32_t bx = back ? -pl.b[i].x : pl.b[i].x, by = back ? -pl.b[i].y : pl.b[i].y;
      out->beta_d[i] = angle_sub(atan2(by, bx), g_.g.alpha[i]);
      const int32_t sn = mul_s32<32>(pl.b_norm[i], pl.norm);  // Q28 x Q20 >> 32: Q16
      out->speed_d[i] = back ? -sn : sn;
      out->moving[i] = true;
    }
    out->mode = TransientMode::IcrPath;
    out->reference = limiting;
    out->progress = t;
  }

 private:
  struct Plan {
    FixedVec2 h[kModuleCount];  ///< measured headings, Q30
    Angle phi[kModuleCount];
    FixedVec2 a[kModuleCount];  ///< u_i(X_s), Q28
    FixedVec2 b[kModuleCount];  ///< u_i(X_1), Q28
    int32_t b_norm[kModuleCount];
    Angle step_i[kModuleCount];
    FixedVec3 xs, x1;
    int32_t norm;  ///< [m/s], Q20
    Angle step_max;
  };
  struct Emit {
    int32_t beta_dot[kModuleCount];
    Angle delta[kModuleCount];
    int32_t speed[kModuleCount];
    int32_t speed_full[kModuleCount];
    FixedTwist executed_full;
    int32_t kappa;  ///< Q30
    Angle phi_next[kModuleCount];
    bool use[kModuleCount];
    FixedTwist executed;
    FixedVec3 lines, xh;
    bool valid;
  };

  // The reference's constants.
  static constexpr int32_t kRestartCos = 1068373114L;  ///< 0.995, Q30
  static constexpr int32_t kPlanShare = 1L << 29;      ///< 0.5, Q30
  static constexpr int32_t kMinStep = 214748365L;      ///< 0.2, Q30
  static constexpr uint8_t kBisections = 8;
  static constexpr int32_t kAtIcr = 26844;            ///< 1e-4 per unit X, Q28
  static constexpr int32_t kAtIcrQ30 = 107374;        ///< 1e-4, Q30
  static constexpr int32_t kSameLinesTol = 1073742L;  ///< 1e-3, Q30
  static constexpr int32_t kFlipTie = 107374L;        ///< 1e-4, Q30: choose_flip's unrefined margin

  /// An angle x [rad] in Q (16 <= Q <= 28, |x| < pi) as an Angle:
  /// x 2^(32 - Q) / (2 pi) = mul_s32<Q>(x, 683565276), 683565276 = 2^28 16 / (2 pi).
  template <uint8_t Q>
  static Angle angle_from_rad_q(int32_t x) {
    return mul_s32<Q>(x, 683565276L);
  }

  void set_dt(int32_t dt_q16) {
    if (dt_q16 == dt_q16_) return;
    dt_q16_ = dt_q16 > 0 ? dt_q16 : 1;
    // steer_rate_max dt [rad] -> Angle.
    // dt as Angle per rad (dt 2^32 / (2 pi)), then steer_rate_max dt as an Angle.
    dt_angle_ = mul_s32<16>(dt_q16_, 683565276L);
    step_max_ = mul_s32<16>(p_.steer_rate_max, dt_angle_);
    int32_t c;
    sincos(step_max_, &sin_step_max_, &c);
    kp_dt_q30_ = static_cast<int32_t>(min32(kQ30One, sat32(static_cast<int64_t>(p_.kp) * dt_q16_ >> 2)));
    // 2 pi 2^32 / dt_q16: Angle -> rad/s Q16 by mul_s32<32> (2 pi 2^28 = 1686629713).
    rate_per_angle_ = sdiv_frac(1686629713L, static_cast<uint32_t>(dt_q16_), 4);
  }

  static int32_t dot(const FixedVec3& u, const FixedVec3& v) {
    return mul_s32<30>(u.x, v.x) + mul_s32<30>(u.y, v.y) + mul_s32<30>(u.z, v.z);
  }
  static FixedVec3 neg(const FixedVec3& u) { return {-u.x, -u.y, -u.z}; }
  /// u x v for a Q30 u: in v's format.
  static int32_t cross(FixedVec2 u, FixedVec2 v) { return mul_s32<30>(u.x, v.y) - mul_s32<30>(u.y, v.x); }

  /// u_i(X), Q28.
  FixedVec2 axis_velocity(const FixedVec3& x, uint8_t i) const {
    return {(x.x >> 2) - mul_s32<30>(x.z, g_.py[i]), (x.y >> 2) + mul_s32<30>(x.z, g_.px[i])};
  }

  /// D = kPlanShare slew_step / k_steer [rad] (decel dt^2), once a tick:
  /// in Q28 for D < 1 rad, else in Q24 capped at 8 rad; 0 without braking.
  struct Braking {
    int32_t D;
    bool q28;
  };
  Braking braking(int32_t slew_step) const {
    if (slew_step <= 0 || p_.k_steer <= 0) return {0, true};
    const uint32_t st = static_cast<uint32_t>(slew_step), k = static_cast<uint32_t>(p_.k_steer);
    // D = kPlanShare step / k = step / (2 k): D < 1 iff step < 2 k.
    if (st < 2u * k) return {static_cast<int32_t>(udiv_frac(st, k, 27)), true};  // Q28
    return {(st >> 4) >= k ? static_cast<int32_t>(8L << 24) : static_cast<int32_t>(udiv_frac(st, k, 23)),
            false};  // Q24
  }
  /// The braking bound's step [Angle] for the remaining turn e: 2 e D /
  /// (sqrt(D^2 + 2 e D) + D), D from braking().
  static Angle braking_step(Angle e, const Braking& b) {
    if (b.D <= 0) return 0;
    if (b.q28) {
      const int32_t e28 =
          mul_s32<29>(e >> 3, 1686629713L);  // [rad] Q28 = e pi / 2^3: (e / 8) (pi / 2) 2^30 / 2^29
      return braking_step_q<28>(e28, b.D);
    }
    const int32_t e24 = mul_s32<29>(e >> 7, 1686629713L);  // [rad] Q24 = e pi / 2^7
    return braking_step_q<24>(e24, b.D);
  }
  /// 2 e D / (sqrt(D^2 + 2 e D) + D) for e, D [rad] in Q (D^2 + 2 e D < 2^(31 - Q)).
  template <uint8_t Q>
  static Angle braking_step_q(int32_t e, int32_t D) {
    if (D <= 0) return 0;
    const int32_t two_e_d = mul_s32<Q>(e * 2, D);
    const int32_t sq = static_cast<int32_t>(sqrt_q<Q>(static_cast<uint32_t>(mul_s32<Q>(D, D) + two_e_d)));
    const int32_t den = sq + D;
    if (den <= 0) return 0;
    const int32_t r =
        static_cast<int32_t>(udiv_frac(static_cast<uint32_t>(two_e_d), static_cast<uint32_t>(den), Q));
    return angle_from_rad_q<Q>(r);
  }

  /// One Newton step on |v| (Q28, v's components Q28 below 2^30): (n + |v|^2 / n) / 2.
  static int32_t refine_norm(int32_t n, const FixedVec2& v) {
    const int32_t n2 = mul_s32<28>(v.x, v.x) + mul_s32<28>(v.y, v.y);  // Q28
    if (n <= 0 || n2 <= 0) return n;
    const uint32_t q = udiv_frac(static_cast<uint32_t>(n2), static_cast<uint32_t>(n), 28);  // |v|^2 / n, Q28
    return static_cast<int32_t>((static_cast<uint32_t>(n) + q) >> 1);
  }

  FixedVec3 choose_flip(FixedVec3 xs, const FixedVec3& x1, const FixedVec2 b[kModuleCount],
                        const int32_t b_norm[kModuleCount]) const {
    if (dot(xs, x1) < 0) xs = neg(xs);
    // (a . b) / (|a| |b|), Q30: Q28 x Q28 >> 28 over Q28 x Q28 >> 28. The
    // sign of cmin + cmax decides a flip of pi, and a near tie needs more
    // than the table's 4e-6: the norms refined by a Newton step, unless
    // every norm is >= 1/16 (then each cosine is within 1.5e-5 either way)
    // and the unrefined sum is more than 1e-4 from the tie.
    FixedVec2 a[kModuleCount];
    int32_t an[kModuleCount], ab[kModuleCount];
    bool use[kModuleCount];
    bool large = true;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      a[i] = axis_velocity(xs, i);
      an[i] = static_cast<int32_t>(hypot2(a[i].x, a[i].y));
      use[i] = !(an[i] < kAtIcr || b_norm[i] < kAtIcr);
      if (!use[i]) continue;
      ab[i] = mul_s32<28>(a[i].x, b[i].x) + mul_s32<28>(a[i].y, b[i].y);
      large = large && an[i] >= (1L << 24) && b_norm[i] >= (1L << 24);
    }
    for (uint8_t refined = large ? 0 : 1; refined < 2; ++refined) {
      int32_t cmin = kQ30One, cmax = -kQ30One;
      bool any = false;
      for (uint8_t i = 0; i < kModuleCount; ++i) {
        if (!use[i]) continue;
        const int32_t nn = refined ? mul_s32<28>(refine_norm(an[i], a[i]), refine_norm(b_norm[i], b[i]))
                                   : mul_s32<28>(an[i], b_norm[i]);
        const int32_t c =
            nn > 0 ? clamp32(sdiv_frac(ab[i], static_cast<uint32_t>(nn), 30), -kQ30One, kQ30One) : 0;
        cmin = min32(cmin, c);
        cmax = max32(cmax, c);
        any = true;
      }
      const int32_t sum = (cmin >> 1) + (cmax >> 1);  // halves: 1 + 1 overflows Q30
      if (!refined && any && abs32(sum) <= kFlipTie) continue;
      if (any && sum < 0) xs = neg(xs);
      return xs;
    }
    return xs;
  }

  /// IcrPathTransient::path_step (s_max: sin_step_max_).
  int32_t path_step(const FixedVec2 h[kModuleCount], const FixedVec3& xs, const FixedVec2 b[kModuleCount],
                    const int32_t s_i[kModuleCount], bool hold, int32_t t_cap, uint8_t* limiting) const {
    int32_t t = t_cap;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      const FixedVec2 a = axis_velocity(xs, i);
      const FixedVec2 d = {b[i].x - a.x, b[i].y - a.y};
      if (!at_least(a.x, a.y, static_cast<uint32_t>(kAtIcr))) {  // |a| < kAtIcr
        const int32_t dn = static_cast<int32_t>(hypot2(d.x, d.y));
        if (dn >= kAtIcr && abs32(cross(h[i], d)) > mul_s32<30>(s_i[i], dn) && t > 0) {
          t = 0;
          *limiting = i;
        }
        continue;
      }
      const int32_t ti = largest_step(h[i], a, d, s_i[i], hold ? sin_step_max_ : s_i[i]);
      if (ti < 0) return -kQ30One;
      if (ti < t) {
        t = ti;
        *limiting = i;
      }
    }
    return t;
  }

  /// num 2^k / den as a t in Q30 (den != 0), saturated to +-(2^31 - 1)
  /// (2: "beyond [0, 1]"); k >= 0 may exceed 31 (the roots' scale).
  static int32_t root_q30(int32_t num, int32_t den, int8_t k) {
    const bool negative = (num < 0) != (den < 0);
    const int32_t m = static_cast<int32_t>(magnitude(num) >> (num == kInt32Min ? 1 : 0));
    const uint32_t dm = magnitude(den);
    int32_t r = sdiv_frac(m, dm, static_cast<uint8_t>(k < 0 ? 0 : (k > 31 ? 31 : k)));
    if (k > 31) {
      const uint8_t extra = static_cast<uint8_t>(k - 31);
      r = extra >= 31 || r > (kInt32Max >> extra) ? kInt32Max
                                                  : static_cast<int32_t>(static_cast<uint32_t>(r) << extra);
    } else if (k < 0) {
      r >>= (k < -31 ? 31 : -k);
    }
    return negative ? -r : r;
  }

  /// Largest t in [0, 1] (Q30) such that the line of a + t' d stays within
  /// asin(s) of the line h for t' in [0, t]; -1 when it is farther than
  /// asin(s_hold) at 0 (s <= s_hold); between the two, within the start's
  /// own offset (IcrPathTransient::largest_step).
  static int32_t largest_step(FixedVec2 h, FixedVec2 a, FixedVec2 d, int32_t s, int32_t s_hold) {
    const int32_t kTwo = kInt32Max;  // "none in (0, 1]": 2 - 2^-30
    // a and d each times a power of two (largest component in [2^27,
    // 2^28)): a + t d = 2^-sa (a' + tau d'), tau = t 2^(sa - sd), so the
    // quadratic is solved in tau with both at full precision (a module
    // close to the start's ICR has |a| << |d| and a small t) and t = tau
    // 2^(sd - sa).
    int32_t va[2] = {a.x, a.y}, vd[2] = {d.x, d.y};
    int8_t sa = 0, sd = 0;
    if (!scale_to_q28(va, 2, &sa)) return kQ30One;  // not reached: |a| >= kAtIcr
    if (!scale_to_q28(vd, 2, &sd)) sd = sa;
    a = {va[0] >> 1, va[1] >> 1};
    d = {vd[0] >> 1, vd[1] >> 1};
    const int8_t to_t = static_cast<int8_t>(sd - sa);  // t = tau 2^to_t
    const int32_t c0 = cross(h, a), c1 = cross(h, d);  // Q28
    int32_t s2 = mul_s32<30>(s, s);                    // Q30
    const int32_t dd = mul_s32<28>(d.x, d.x) + mul_s32<28>(d.y, d.y);
    const int32_t ad = mul_s32<28>(a.x, d.x) + mul_s32<28>(a.y, d.y);
    const int32_t aa = mul_s32<28>(a.x, a.x) + mul_s32<28>(a.y, a.y);
    const int32_t c00 = mul_s32<28>(c0, c0);
    int32_t C = c00 - mul_s32<30>(s2, aa);
    if (C > 0) {
      if (c00 - mul_s32<30>(mul_s32<30>(s_hold, s_hold), aa) > 0) return -kQ30One;
      s2 = sdiv_frac(c00, static_cast<uint32_t>(aa), 30);  // the start's offset, sin^2 (c00 < aa)
      C = 0;
    }
    int32_t A = mul_s32<28>(c1, c1) - mul_s32<30>(s2, dd);  // Q28
    int32_t B = 2 * (mul_s32<28>(c0, c1) - mul_s32<30>(s2, ad));
    // The roots do not change with a common scale of A, B, C: the largest in
    // [2^28, 2^29) (they are of the order of s^2, small), so the
    // discriminant keeps its bits.
    int32_t abc[3] = {A, B, C};
    if (scale_to_q28(abc, 3)) {
      A = abc[0];
      B = abc[1];
      C = abc[2];
    }
    int32_t first = kTwo;
    if (A == 0) {
      if (B > 0) first = root_q30(-C, B, 30 + to_t);
    } else {
      // disc = B^2 - 4 A C, Q26.
      const int32_t disc = mul_s32<30>(B, B) - mul_s32<28>(A, C);
      if (disc >= 0) {
        const int32_t sq = static_cast<int32_t>(sqrt_q<26>(static_cast<uint32_t>(disc)));  // Q26
        const int32_t b26 = B >> 2;
        const int32_t q = -((b26 >= 0 ? b26 + sq : b26 - sq) >> 1);  // Q26
        // r1 = C / q (Q28 / Q26 -> Q30: C 2^28 / q), r2 = q / A (Q26 / Q28 -> Q30, via Q29).
        const int32_t r1 = q != 0 ? root_q30(C, q, 28 + to_t) : kTwo;
        const int32_t r2 = root_q30(q, A, 32 + to_t);
        if (r1 >= 0) first = min32(first, r1);
        if (r2 >= 0) first = min32(first, r2);
        if (C == 0 && B <= 0 && first == 0) {
          first = kTwo;
          if (r1 > 0) first = min32(first, r1);
          if (r2 > 0) first = min32(first, r2);
        }
      }
    }
    return min32(first, kQ30One);
  }

  /// The normal matrix M = sum r_i r_i^T of the lines h (fit_start), Q26
  /// (entries <= ~10).
  struct Normal {
    int32_t m00, m01, m02, m11, m12, m22;
  };
  Normal normal_matrix(const FixedVec2 h[kModuleCount]) const {
    Normal m = {0, 0, 0, 0, 0, 0};
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      const int32_t r0 = -(h[i].y >> 2), r1 = h[i].x >> 2;  // Q28
      const int32_t r2 = mul_s32<30>(h[i].y, g_.py[i]) + mul_s32<30>(h[i].x, g_.px[i]);
      m.m00 += mul_s32<30>(r0, r0);
      m.m01 += mul_s32<30>(r0, r1);
      m.m02 += mul_s32<30>(r0, r2);
      m.m11 += mul_s32<30>(r1, r1);
      m.m12 += mul_s32<30>(r1, r2);
      m.m22 += mul_s32<30>(r2, r2);
    }
    return m;
  }

  /// For lines known to meet in one point (M's null vector is that ICR):
  /// true when M's two other eigenvalues are both at least 1/64 of its
  /// trace (lambda2 lambda3 = the sum of M's principal 2x2 minors >=
  /// trace^2 / 64 - 1/64^2 trace^2, i.e. lambda2 >= ~0.016 trace), so that
  /// fit_start's inverse iteration (shift 1e-4 / 3 of the trace, three
  /// steps) leaves less than (2.1e-3)^3 of any other direction, times the
  /// start's tangent to the point (< ~200: a start nearer orthogonal is
  /// replaced by the adjugate's column): the fit is that point within 2e-6.
  static bool fixes_the_icr(const Normal& m) {
    const int32_t tr = m.m00 + m.m11 + m.m22;
    if (tr <= 0) return false;
    // Q52: minors, and tr^2 (1/64 - 1/4096) = tr^2 63 / 4096.
    const Wide minors = wide_add(wide_add(wide_sub(wide_mul(m.m11, m.m22), wide_mul(m.m12, m.m12)),
                                          wide_sub(wide_mul(m.m00, m.m22), wide_mul(m.m02, m.m02))),
                                 wide_sub(wide_mul(m.m00, m.m11), wide_mul(m.m01, m.m01)));
    const Wide bar = wide_mul(tr, mul_s32<16>(tr, 1008));  // tr (tr 63 / 4096): 1008 / 2^16 = 63 / 4096
    return !wide_negative(wide_sub(minors, bar));
  }

  /// The least-squares ICR of the lines h (inverse iteration from `from`).
  FixedVec3 fit_start(const FixedVec2 h[kModuleCount], const FixedVec3& from) const {
    return fit_normal(normal_matrix(h), from);
  }
  /// fit_start for the normal matrix of its lines.
  static FixedVec3 fit_normal(Normal nm, const FixedVec3& from) {
    int32_t m00 = nm.m00, m01 = nm.m01, m02 = nm.m02, m11 = nm.m11, m12 = nm.m12, m22 = nm.m22;
    // 1e-4 of the mean eigenvalue (1e-4 / 3 = 35791 / 2^30).
    const int32_t eps = mul_s32<30>(m00 + m11 + m22, 35791L);
    m00 += eps;
    m11 += eps;
    m22 += eps;
    // Adjugate, exact (Q52 in 64 bits), then all six entries times one
    // power of two, the largest in [2^28, 2^29): the inverse iteration's
    // direction does not depend on the scale, and a near-singular M (a
    // family of ICRs: entries ~1e-4) keeps its bits.
    const Wide w[6] = {
        wide_sub(wide_mul(m11, m22), wide_mul(m12, m12)), wide_sub(wide_mul(m02, m12), wide_mul(m01, m22)),
        wide_sub(wide_mul(m01, m12), wide_mul(m02, m11)), wide_sub(wide_mul(m00, m22), wide_mul(m02, m02)),
        wide_sub(wide_mul(m01, m02), wide_mul(m00, m12)), wide_sub(wide_mul(m00, m11), wide_mul(m01, m01))};
    uint8_t bits = 0;
    for (uint8_t k = 0; k < 6; ++k) {
      const uint8_t b = wide_bits(w[k]);
      bits = b > bits ? b : bits;
    }
    if (bits == 0) return from;
    const int8_t sh = static_cast<int8_t>(static_cast<int8_t>(bits) - 29);
    const int32_t c00 = wide_shift(w[0], sh), c01 = wide_shift(w[1], sh), c02 = wide_shift(w[2], sh);
    const int32_t c11 = wide_shift(w[3], sh), c12 = wide_shift(w[4], sh), c22 = wide_shift(w[5], sh);
    int32_t x[3] = {from.x, from.y, from.z};  // any scale: only the direction counts
    {
      const int32_t col[3][3] = {{c00, c01, c02}, {c01, c11, c12}, {c02, c12, c22}};
      // The squared norms exactly, as the reference compares them.
      uint8_t best = 0;
      Wide best_n = {0, 0};
      for (uint8_t k = 0; k < 3; ++k) {
        const Wide n = sum_squares(col[k], 3);
        if (wide_below(best_n, n)) {
          best_n = n;
          best = k;
        }
      }
      int32_t y[3];
      apply(c00, c01, c02, c11, c12, c22, x, y);
      // |y|^2 < 1e-4 |col|^2 (y = C from, from unit), in units of 2^28:
      // |col|^2 >= 2^56 (its largest entry >= 2^28), so the bar keeps 15
      // bits; |y|^2 >= 2^60 is far above it.
      const Wide yn = sum_squares(y, 3);
      uint32_t bar_hi, bar_lo;
      umul32(shift_pair<28>(best_n.hi, best_n.lo), 107374UL, &bar_hi, &bar_lo);  // 1e-4 in Q30
      if (yn.hi < (1UL << 28) && shift_pair<28>(yn.hi, yn.lo) < shift_pair<30>(bar_hi, bar_lo)) {
        const FixedVec3 cb = {col[best][0], col[best][1], col[best][2]};
        const bool flip = dot(cb, from) < 0;
        for (uint8_t j = 0; j < 3; ++j) x[j] = flip ? -col[best][j] : col[best][j];
      }
    }
    scale_to_q28(x, 3);
    for (uint8_t k = 0; k < 3; ++k) {
      int32_t y[3];
      apply(c00, c01, c02, c11, c12, c22, x, y);
      if (!scale_to_q28(y, 3)) break;
      for (uint8_t j = 0; j < 3; ++j) x[j] = y[j];
    }
    int32_t u[3];
    uint32_t n;
    if (!unit_vector(x, 3, u, &n)) return from;
    return {u[0], u[1], u[2]};
  }

  /// y = C x 2^-30 for the symmetric adjugate C (entries < 2^29) and x in
  /// (-2^30, 2^30): |y| < 3 2^29.
  static void apply(int32_t c00, int32_t c01, int32_t c02, int32_t c11, int32_t c12, int32_t c22,
                    const int32_t x[3], int32_t y[3]) {
    y[0] = mul_s32<30>(c00, x[0]) + mul_s32<30>(c01, x[1]) + mul_s32<30>(c02, x[2]);
    y[1] = mul_s32<30>(c01, x[0]) + mul_s32<30>(c11, x[1]) + mul_s32<30>(c12, x[2]);
    y[2] = mul_s32<30>(c02, x[0]) + mul_s32<30>(c12, x[1]) + mul_s32<30>(c22, x[2]);
  }

  /// Steps 5 and 6 for the path point t (Q30).
  void emit(const Plan& pl, int32_t t, bool wait, Emit* e) const {
    const int32_t omt = kQ30One - t;
    const int32_t xnv[3] = {mul_s32<30>(omt, pl.xs.x) + mul_s32<30>(t, pl.x1.x),
                            mul_s32<30>(omt, pl.xs.y) + mul_s32<30>(t, pl.x1.y),
                            mul_s32<30>(omt, pl.xs.z) + mul_s32<30>(t, pl.x1.z)};
    int32_t xu[3] = {0, 0, 0};
    uint32_t xn_norm = 0;  // Q30
    const bool xn_ok = unit_vector(xnv, 3, xu, &xn_norm);
    const int32_t at_icr_xn = mul_s32<30>(kAtIcr, static_cast<int32_t>(xn_norm));
    FixedVec2 h_next[kModuleCount];
    bool held[kModuleCount];
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      e->beta_dot[i] = 0;
      e->delta[i] = 0;
      e->speed[i] = 0;
      e->speed_full[i] = 0;
      e->use[i] = false;
      e->phi_next[i] = pl.phi[i];
      h_next[i] = pl.h[i];
      FixedVec2 u = {mul_s32<30>(omt, pl.a[i].x) + mul_s32<30>(t, pl.b[i].x),
                     mul_s32<30>(omt, pl.a[i].y) + mul_s32<30>(t, pl.b[i].y)};
      // |u| < kAtIcr |X(t)| (exactly, by squares), or u = 0.
      held[i] = (u.x == 0 && u.y == 0) || !at_least(u.x, u.y, static_cast<uint32_t>(at_icr_xn));
      Angle angle_u;
      if (held[i]) {
        u = {pl.b[i].x - pl.a[i].x, pl.b[i].y - pl.a[i].y};
        if (!at_least(u.x, u.y, static_cast<uint32_t>(kAtIcr))) continue;
        angle_u = atan2(u.y, u.x);
      } else {
        e->use[i] = !wait;
        // u's line and its unit vector from one ratio (atan2_unit).
        angle_u = atan2_unit(u.y, u.x, &h_next[i].x, &h_next[i].y);
      }
      // The turn from the measured line to u's line: atan2(h x u, h . u)
      // folded to a line is angle(u) - phi folded to [-pi/2, pi/2); from
      // angle(u) itself, so modules with one u get bit-identical lines
      // (a translation's set is exactly parallel).
      Angle delta = angle_half_wrap(angle_sub(angle_u, pl.phi[i]));
      // Driving: the rate limit's step (a held path's catch-up; within
      // the braking bound's otherwise); else the braking bound's.
      const Angle lim = e->use[i] ? pl.step_max : pl.step_i[i];
      delta = clamp32(delta, -lim, lim);
      e->delta[i] = delta;
      e->beta_dot[i] = mul_s32<32>(delta, rate_per_angle_);
      e->phi_next[i] = angle_add(pl.phi[i], delta);
    }
    e->executed = FixedTwist{0, 0, 0};
    e->executed_full = e->executed;
    e->kappa = 0;
    e->valid = xn_ok;
    if (!e->valid) return;
    FixedVec3 xn = {xu[0], xu[1], xu[2]};
    FixedVec3 xh = xn;
    // With no module held every line is u_i(X(t))'s, all through X(t)'s
    // ICR: where they fix it, the fit is X(t) (fixes_the_icr) and is not run.
    bool any_held = false;
    for (uint8_t i = 0; i < kModuleCount; ++i) any_held = any_held || held[i];
    const Normal nm = normal_matrix(h_next);
    if (any_held || !fixes_the_icr(nm)) {
      FixedVec3 xf = fit_normal(nm, pl.x1);
      if (dot(xf, xn) < 0) xf = neg(xf);
      bool same_lines = true;
      for (uint8_t i = 0; i < kModuleCount && same_lines; ++i) {
        if (held[i]) continue;
        const FixedVec2 uf = axis_velocity(xf, i);
        same_lines = abs32(cross(h_next[i], uf)) <=
                     mul_s32<30>(kSameLinesTol, static_cast<int32_t>(hypot2(uf.x, uf.y)));
      }
      if (same_lines) xh = xf;
    }
    e->lines = xn;
    e->xh = xh;
    e->kappa = wait ? 0 : max32(0, dot(xh, pl.x1));
    const int32_t scale = mul_s32<30>(pl.norm, e->kappa);  // Q20
    e->executed = twist_of(xh, scale);
    e->executed_full = twist_of(xh, pl.norm);
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (held[i] || wait) continue;
      // point_velocity(executed_full, p_i) . h_i = norm (u_i(xh) . h_i).
      const FixedVec2 v = axis_velocity(xh, i);
      const int32_t vh = mul_s32<30>(v.x, pl.h[i].x) + mul_s32<30>(v.y, pl.h[i].y);  // Q28
      e->speed_full[i] = mul_s32<32>(pl.norm, vh);                                   // Q20 x Q28 >> 32: Q16
      e->speed[i] = mul_s32<30>(e->speed_full[i], e->kappa);
    }
  }

  /// The body twist (Q16) scale x of the unit scaled twist x, scale [m/s] Q20.
  FixedTwist twist_of(const FixedVec3& x, int32_t scale) const {
    return {mul_s32<30>(scale, x.x) >> 4, mul_s32<30>(scale, x.y) >> 4,
            mul_s32<20>(mul_s32<30>(scale, x.z), p_.inv_L)};
  }

  static bool within_slew(const FixedWheels& w, const FixedSlew& slew) {
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (!(abs32(w.left[i] - slew.left[i]) <= slew.step)) return false;
      if (!(abs32(w.right[i] - slew.right[i]) <= slew.step)) return false;
    }
    return true;
  }

  /// The share sigma in [0, 1] (Q30) nearest kappa that keeps every wheel
  /// within the slew and wheel_rate_max; bounds kept as ratios n / d, d > 0.
  bool fit_speed_to_slew(Emit* e, const FixedSlew& slew, FixedWheels* w) const {
    int32_t steer[kModuleCount];
    bool saturated = false;
    fixed_steering_parts(e->beta_dot, p_, steer, &saturated);
    if (saturated) return false;
    const FixedWheels s = fixed_steering_wheel_rates(steer, false, p_);
    const FixedWheels f = fixed_wheels_with_steering(e->speed_full, steer, false, e->executed_full.omega, p_);
    int32_t lo_n = 0, hi_n = 1;
    uint32_t lo_d = 1, hi_d = 1;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      for (uint8_t side = 0; side < 2; ++side) {
        const int32_t st = side ? s.right[i] : s.left[i];
        const int32_t pr = (side ? f.right[i] : f.left[i]) - st;
        const int32_t prev = side ? slew.right[i] : slew.left[i];
        const int32_t bounds[2][2] = {{prev - slew.step, prev + slew.step},
                                      {-p_.wheel_rate_max, p_.wheel_rate_max}};
        for (uint8_t b = 0; b < 2; ++b) {
          const int32_t l = bounds[b][0] - st, u = bounds[b][1] - st;
          // lo >= 0 and hi <= 1 throughout: a candidate bound <= 0 for lo,
          // or >= 1 for hi, changes nothing (no products then).
          if (pr > 0) {
            const uint32_t d = static_cast<uint32_t>(pr);
            if (l > 0 && ratio_less(lo_n, lo_d, l, d)) {
              lo_n = l;
              lo_d = d;
            }
            if (u < pr && ratio_less(u, d, hi_n, hi_d)) {
              hi_n = u;
              hi_d = d;
            }
          } else if (pr < 0) {
            const uint32_t d = magnitude(pr);  // u / pr = -u / |pr|
            if (u < 0 && ratio_less(lo_n, lo_d, -u, d)) {
              lo_n = -u;
              lo_d = d;
            }
            if (-l < -pr && ratio_less(-l, d, hi_n, hi_d)) {
              hi_n = -l;
              hi_d = d;
            }
          } else if (!(l <= 0 && 0 <= u)) {
            return false;
          }
        }
      }
    }
    if (ratio_less(hi_n, hi_d, lo_n, lo_d)) return false;
    // sigma = clamp(kappa, lo, hi).
    int32_t sigma = e->kappa;
    if (ratio_less(sigma, static_cast<uint32_t>(kQ30One), lo_n, lo_d)) {
      sigma = ratio_q30(lo_n, static_cast<int32_t>(lo_d));
    } else if (ratio_less(hi_n, hi_d, sigma, static_cast<uint32_t>(kQ30One))) {
      sigma = ratio_q30(hi_n, static_cast<int32_t>(hi_d));
    }
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      w->left[i] = s.left[i] + mul_s32<30>(f.left[i] - s.left[i], sigma);
      w->right[i] = s.right[i] + mul_s32<30>(f.right[i] - s.right[i], sigma);
      e->speed[i] = e->speed_full[i];
    }
    e->executed = e->executed_full;
    w->propulsion_scale = mul_s32<30>(sigma, f.propulsion_scale);
    w->steering_saturated = false;
    return true;
  }

  void wait_within_slew(const FixedSlew& slew, Emit* e, FixedWheels* w) const {
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      const int32_t p0 = (slew.left[i] >> 1) + (slew.right[i] >> 1);
      const int32_t s0 = (slew.right[i] >> 1) - (slew.left[i] >> 1);
      const int32_t budget = slew.step - abs32(p0);
      int32_t pn = 0, sn = s0;
      if (budget >= 0) {
        sn = s0 + clamp32(mul_s32<16>(p_.k_steer, e->beta_dot[i]) - s0, -budget, budget);
      } else {
        pn = p0 - (p0 > 0 ? slew.step : -slew.step);
      }
      w->left[i] = pn - sn;
      w->right[i] = pn + sn;
      // rate = sn / k_steer [rad/s], Q16.
      const int32_t rate = p_.k_steer > 0 ? sdiv_frac(sn, static_cast<uint32_t>(p_.k_steer), 16) : 0;
      // phi_next += (rate - beta_dot) dt: the step of the new rate, rate dt as an Angle.
      const Angle step = mul_s32<16>(rate, dt_angle_);
      e->phi_next[i] = angle_add(angle_sub(e->phi_next[i], e->delta[i]), step);
      e->delta[i] = step;
      e->beta_dot[i] = rate;
      e->speed[i] = 0;
      e->use[i] = pn != 0;
    }
    e->executed = FixedTwist{0, 0, 0};
    w->propulsion_scale = 0;
    w->steering_saturated = false;
  }

  FixedIcrParams p_ = FixedIcrParams();
  FixedIcrGeometry g_ = FixedIcrGeometry();
  int32_t dt_q16_ = 0;
  Angle step_max_ = 0;
  int32_t sin_step_max_ = 0;  ///< sin(step_max_), Q30
  int32_t dt_angle_ = 0;      ///< dt 2^32 / (2 pi) [Angle per rad/s]
  int32_t kp_dt_q30_ = 0;
  int32_t rate_per_angle_ = 0;
  FixedVec3 prev_ = {kQ30One, 0, 0};
  FixedVec3 lines_icr_ = {kQ30One, 0, 0};
  FixedVec3 target_ = {kQ30One, 0, 0};
  bool have_prev_ = false;
  uint32_t started_ = 0;
  uint32_t infeasible_ = 0;
  uint32_t slew_waits_ = 0;
};

}  // namespace fixed
}  // namespace htetro
