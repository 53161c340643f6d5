// Steering transients (paper section III-B-1 and III-B-2; errata E6, E7).
//
// Each tick, from the measured steering angles beta_i and the targets
// beta_i,d, the controller returns a steering rate per module.
//
// Parallel case (III-B-1): the current and the desired wheel headings are
// each parallel (spread below parallel_tolerance). One PID on the common
// heading error gamma_e gives one rate for all modules, so parallel headings
// stay parallel. A proportional term on each module's own deviation from
// gamma_e (zero when they agree) removes a residual spread.
//
// Concurrent case (III-B-2), the lambda synchronisation. The reference module
// m is the one with the largest |beta_e|; a PID on its error gives its step
// Delta_m this tick (rate-limited, never past its target). Every module then
// moves along one family of headings parameterised by w in [0, 1]:
//     tan(phi_i') = (1 - w) tan(phi_i) + w tan(phi_i,d)          (*)
// with w chosen so that the reference lands on phi_m + Delta_m:
//     w = sin(Delta_m) cos(phi_m,d) / (cos(phi_m + Delta_m) sin(beta_m,e)).
// (*) is the paper's lambda rule, generalised to both ends being concurrent:
//   - desired headings parallel to the tan axis (tan phi_d = 0): (*) reads
//     tan(phi_i') = lambda tan(phi_i) with lambda = 1 - w, which is (c2), and
//     w then equals the tangent-addition lambda of eq. (lambda) written
//     correctly (E7): lambda = (1 + tan D / tan p) / (1 - tan p tan D);
//   - current headings parallel to the tan axis: tan(phi_i') = w tan(phi_i,d),
//     which is (c3) with lambda = w.
// Because w reaches 1 exactly when the reference arrives, every module
// arrives on the same tick (constraint c1). Headings tan-affine in the module
// position stay so under (*): with collinear modules (shape I, on the body x
// axis) the normals stay exactly concurrent. For other shapes they do not
// (E6); the controller measures the non-concurrency of what it commands.
//
// tan is singular at 90 deg, so (*) is evaluated in homogeneous form (no tan
// is taken) and only when no module's short arc from phi_i to phi_i,d crosses
// the tan axis' normal. Otherwise the same rule runs in the cot frame (the
// body frame turned by 90 deg), and if that is singular too, every module
// moves the same fraction f = Delta_m / beta_m,e of its own error.
#pragma once

#include "htetro/concurrency.hpp"
#include "htetro/module_targets.hpp"
#include "htetro/params.hpp"
#include "htetro/pid.hpp"
#include "htetro/scalar_math.hpp"
#include "htetro/shape.hpp"

namespace htetro {

enum class TransientMode : uint8_t {
  Idle = 0,          ///< no module is moving: nothing to coordinate, rates are zero
  Parallel = 1,      ///< section III-B-1
  LambdaTan = 2,     ///< section III-B-2, rule (*) in the body frame
  LambdaCot = 3,     ///< rule (*) in the body frame turned by 90 deg
  Proportional = 4,  ///< both frames singular: equal fractions of each error
  IcrPath = 5        ///< icr_path_transient.hpp: every commanded set from one ICR
};

template <typename T>
struct TransientOutput {
  T beta_dot[kModuleCount];    ///< commanded steering rates [rad/s]
  T beta_error[kModuleCount];  ///< beta_d - beta, wrapped to (-pi, pi] [rad]
  T alignment[kModuleCount];   ///< cos(beta_error): current heading . target heading [-]
  TransientMode mode;
  uint8_t reference;  ///< index of the reference module (lambda modes)
  T progress;         ///< w of rule (*), or f in Proportional mode, in [0, 1]
  /// Concurrency of the headings after this step; lines == 0 when not
  /// measured (see set_measure_concurrency).
  Concurrency<T> commanded;
};

template <typename T>
class SteeringTransient {
 public:
  /// Whether step() measures the non-concurrency of what it commands (four
  /// sincos and a 2x2 solve per tick). On by default; the firmware may turn
  /// it off to save cycles and measure on demand.
  void set_measure_concurrency(bool on) { measure_ = on; }

  void reset() {
    pid_.reset();
    last_mode_ = TransientMode::Idle;
    last_reference_ = 0xFF;
  }

  /// One control tick. beta[i]: measured steering angles [rad]; target[i]
  /// from module_targets(); alpha from g; dt [s] > 0.
  TransientOutput<T> step(const ShapeGeometry<T>& g, const T beta[kModuleCount],
                          const ModuleTarget<T> target[kModuleCount], T dt, const RobotParams<T>& p) {
    const T zero = static_cast<T>(0);
    const T one = static_cast<T>(1);
    TransientOutput<T> out;
    T phi[kModuleCount], phi_d[kModuleCount];
    // Steering works on lines: a module reaches its target heading or the
    // opposite one, whichever is nearer; the speed's sign follows through
    // the projection in ModuleController. err[] is the error as a line.
    T err[kModuleCount];
    bool use[kModuleCount];
    uint8_t moving = 0;
    uint8_t m = 0;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      out.beta_error[i] = sm::wrap_pi(target[i].beta_d - beta[i]);
      err[i] = sm::wrap_half_pi(out.beta_error[i]);
      out.beta_dot[i] = zero;
      phi[i] = beta[i] + g.alpha[i];
      phi_d[i] = target[i].beta_d + g.alpha[i];
      use[i] = target[i].moving;
      if (use[i]) {
        if (moving == 0 || sm::abs(err[i]) > sm::abs(err[m])) m = i;
        ++moving;
      }
    }
    out.reference = m;
    out.progress = zero;
    // Unit vectors of the current headings; cos of each error from them.
    Vec2<T> h[kModuleCount];
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      h[i] = {one, zero};
      out.alignment[i] = one;
      if (!use[i]) continue;
      sm::sincos(phi[i], &h[i].y, &h[i].x);
      out.alignment[i] = h[i].x * target[i].dir.x + h[i].y * target[i].dir.y;
    }
    const PidGains<T> gains = {p.steer_kp, p.steer_ki, p.steer_kd, p.steer_integral_max};
    const T step_max = p.steer_rate_max * dt;
    T delta[kModuleCount] = {zero, zero, zero, zero};

    if (moving == 0) {
      out.mode = TransientMode::Idle;
      pid_.reset();
    } else if (heading_spread(phi, use) <= p.parallel_tolerance &&
               heading_spread(phi_d, use) <= p.parallel_tolerance) {
      out.mode = TransientMode::Parallel;
      if (last_mode_ != TransientMode::Parallel) pid_.reset();
      T gamma_e = zero;
      for (uint8_t i = 0; i < kModuleCount; ++i) {
        if (use[i]) gamma_e += err[i] / static_cast<T>(moving);
      }
      const T common = limit_step(pid_.step(gamma_e, dt, gains) * dt, gamma_e, step_max);
      out.progress = gamma_e == zero ? one : common / gamma_e;
      T remaining = zero;
      for (uint8_t i = 0; i < kModuleCount; ++i) {
        if (!use[i]) continue;
        const T own_error = err[i] - gamma_e;
        const T own = limit_step(p.steer_kp * own_error * dt, own_error, step_max);
        delta[i] = sm::clamp(common + own, -step_max, step_max);
        remaining = sm::max(remaining, sm::abs(err[i] - delta[i]));
      }
      // Settled: every module steps onto its target on this same tick.
      if (remaining < p.steer_settle) {
        for (uint8_t i = 0; i < kModuleCount; ++i) {
          if (use[i] && sm::abs(err[i]) <= step_max) delta[i] = err[i];
        }
      }
    } else {
      if (last_mode_ == TransientMode::Idle || last_mode_ == TransientMode::Parallel ||
          last_reference_ != m) {
        pid_.reset();
      }
      const T em = err[m];
      T dm = limit_step(pid_.step(em, dt, gains) * dt, em, step_max);
      if (sm::abs(em - dm) < p.steer_settle && sm::abs(em) <= step_max) dm = em;
      const T f = (em == zero) ? one : dm / em;
      if (f >= one) {
        // The reference arrives this tick, and with it every module (c1).
        out.mode = TransientMode::LambdaTan;
        out.progress = one;
        for (uint8_t i = 0; i < kModuleCount; ++i) {
          if (use[i]) delta[i] = sm::clamp(err[i], -step_max, step_max);
        }
      } else if (lambda_steps(h, target, err, use, m, dm, false, step_max, delta, &out.progress)) {
        out.mode = TransientMode::LambdaTan;
      } else if (lambda_steps(h, target, err, use, m, dm, true, step_max, delta, &out.progress)) {
        out.mode = TransientMode::LambdaCot;
      } else {
        out.mode = TransientMode::Proportional;
        out.progress = f;
        for (uint8_t i = 0; i < kModuleCount; ++i) {
          if (use[i]) delta[i] = sm::clamp(f * err[i], -step_max, step_max);
        }
      }
    }
    last_mode_ = out.mode;
    last_reference_ = m;

    T phi_next[kModuleCount];
    const T inv_dt = one / dt;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      out.beta_dot[i] = delta[i] * inv_dt;
      phi_next[i] = phi[i] + delta[i];
    }
    if (measure_) {
      out.commanded = normals_concurrency(g, phi_next, use, p.parallel_tolerance);
    } else {
      out.commanded = Concurrency<T>{{zero, zero}, zero, zero, false, 0};
    }
    return out;
  }

 private:
  /// Clamps a proposed step to +-step_max and never past the remaining error.
  static T limit_step(T proposed, T remaining, T step_max) {
    const T s = sm::clamp(proposed, -step_max, step_max);
    return remaining >= static_cast<T>(0) ? sm::clamp(s, static_cast<T>(0), remaining)
                                          : sm::clamp(s, remaining, static_cast<T>(0));
  }

  /// Rule (*) in the body frame (cot = false) or the frame turned by 90 deg
  /// (cot = true). h[i]: current heading unit vectors; target[i].dir: target
  /// heading unit vectors; err[i]: the line errors [rad]. Writes every used
  /// module's step into delta and w into *w_out; returns false (writing
  /// nothing) when the frame is singular for this transient.
  static bool lambda_steps(const Vec2<T> h[kModuleCount], const ModuleTarget<T> target[kModuleCount],
                           const T err[kModuleCount], const bool use[kModuleCount], uint8_t m, T dm, bool cot,
                           T step_max, T delta[kModuleCount], T* w_out) {
    const T zero = static_cast<T>(0);
    const T one = static_cast<T>(1);
    // cos of a heading within ~3 deg of the frame's singular direction.
    const T near_singular = static_cast<T>(0.05);
    // (s, c): sin and cos of the heading as a line in the frame, c >= 0.
    T s[kModuleCount], c[kModuleCount], sd[kModuleCount], cd[kModuleCount];
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (!use[i]) continue;
      in_frame(h[i], cot, &s[i], &c[i]);
      in_frame(target[i].dir, cot, &sd[i], &cd[i]);
      if (c[i] < near_singular || cd[i] < near_singular) return false;
      // The short arc between the two lines crosses the frame's +-90 deg.
      if (c[i] * cd[i] + s[i] * sd[i] < zero) return false;
    }
    T sin_dm, cos_dm;
    sm::sincos(dm, &sin_dm, &cos_dm);
    const T cos_next = c[m] * cos_dm - s[m] * sin_dm;  // cos(a_m + dm)
    const T sin_e = sd[m] * c[m] - cd[m] * s[m];       // sin(a_m,d - a_m)
    if (cos_next < near_singular || sm::abs(sin_e) < static_cast<T>(1e-6)) return false;
    const T w_ref = sm::clamp(sin_dm * cd[m] / (cos_next * sin_e), zero, one);
    T w = w_ref;
    // A module whose error exceeds one step must not pass the rate limit:
    // rule (*) is monotone in w, and the w that moves module i by exactly
    // +-step_max has the same closed form as the reference's.
    T sin_st = zero, cos_st = one;
    bool have_st = false;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (!use[i] || i == m || sm::abs(err[i]) <= step_max) continue;
      if (!have_st) {
        sm::sincos(step_max, &sin_st, &cos_st);
        have_st = true;
      }
      const T sst = err[i] > zero ? sin_st : -sin_st;
      const T cn = c[i] * cos_st - s[i] * sst;  // cos(a_i + st)
      if (cn < near_singular) return false;
      const T wi = sst * cd[i] / (cn * (sd[i] * c[i] - cd[i] * s[i]));
      if (wi >= zero && wi < w) w = wi;
    }
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (!use[i]) continue;
      if (i == m && w == w_ref) {
        delta[i] = dm;  // exactly the PID's step (rule (*) gives it up to rounding)
        continue;
      }
      // tan(a') = (1 - w) s/c + w sd/cd: the new line is (den, num), c, cd > 0;
      // the step is the angle from (c, s) to it.
      const T num = (one - w) * s[i] * cd[i] + w * sd[i] * c[i];
      const T den = c[i] * cd[i];
      delta[i] = sm::clamp(sm::atan2(num * c[i] - den * s[i], den * c[i] + num * s[i]), -step_max, step_max);
    }
    *w_out = w;
    return true;
  }

  /// A heading unit vector v as a line in the body frame (cot = false) or the
  /// frame turned by +90 deg: (sin, cos) of its angle there, folded to cos >= 0.
  static void in_frame(Vec2<T> v, bool cot, T* s, T* c) {
    // Turning the frame by +90 deg maps angle a to a - 90 deg: (sin, cos) = (-x, y).
    T ss = cot ? -v.x : v.y;
    T cc = cot ? v.y : v.x;
    if (cc < static_cast<T>(0)) {
      ss = -ss;
      cc = -cc;
    }
    *s = ss;
    *c = cc;
  }

  Pid<T> pid_;
  bool measure_ = true;
  TransientMode last_mode_ = TransientMode::Idle;
  uint8_t last_reference_ = 0xFF;
};

}  // namespace htetro
