// Steering transients (paper section III-B-1 and III-B-2; errata E6, E7).
//
// Each tick, from the measured steering angles beta_i and the targets
// beta_i,d, the controller returns a steering rate per module:
//
// Parallel case (III-B-1): the current and the desired wheel headings are
// each parallel (spread below parallel_tolerance). One PID on the common
// heading error gamma_e gives one rate for all modules, so parallel headings
// stay parallel. A proportional term on each module's own deviation from
// gamma_e (zero when they agree) removes a residual spread.
//
// Concurrent case (III-B-2): the reference module m is the one with the
// largest |beta_e|. A PID on its error gives its step Delta_m this tick
// (rate-limited, never past its target). lambda follows from the tangent
// addition formula (E7, corrected):
//   lambda = tan(phi_ref + Delta_m) / tan(phi_ref)
//          = (1 + tan Delta_m / tan phi_ref) / (1 - tan phi_ref tan Delta_m)
// and every other module takes the angle with tan(phi_i') = lambda tan(phi_i)
// (constraint (c2), relative to the current headings) or tan(phi_i') =
// lambda tan(phi_i,d) (constraint (c3), relative to the desired headings,
// with phi_ref = phi_m,d). The form whose reference angle is farther from
// tan's degeneracies (0 and pi/2, measured by |sin 2 phi|) is used.
// lambda is kept as the ratio N/D of sines and cosines, so no tan is taken
// and no division by zero can occur.
//
// Same-tick arrival (c1): each non-reference module's lambda step is blended
// toward its own remaining error by the reference's progress fraction
// f = Delta_m / beta_m,e: Delta_i = (1 - f) Delta_i^lambda + f beta_i,e. When
// the reference arrives (f = 1) every module arrives on the same tick.
//
// The lambda rule keeps the normals concurrent only in special geometry (E6):
// the controller measures the non-concurrency of the headings it commands and
// reports it.
#pragma once

#include "htetro/concurrency.hpp"
#include "htetro/module_targets.hpp"
#include "htetro/params.hpp"
#include "htetro/pid.hpp"
#include "htetro/scalar_math.hpp"
#include "htetro/shape.hpp"

namespace htetro {

enum class TransientMode : uint8_t {
  Idle = 0,      ///< no module is moving: nothing to coordinate, rates are zero
  Parallel = 1,  ///< section III-B-1
  LambdaCurrent = 2,  ///< section III-B-2, constraint (c2)
  LambdaDesired = 3,  ///< section III-B-2, constraint (c3)
};

template <typename T>
struct TransientOutput {
  T beta_dot[kModuleCount];  ///< commanded steering rates [rad/s]
  T beta_error[kModuleCount];  ///< beta_d - beta, wrapped [rad]
  TransientMode mode;
  uint8_t reference;       ///< index of the reference module (lambda modes)
  T lambda_num;            ///< lambda = lambda_num / lambda_den (lambda modes)
  T lambda_den;
  Concurrency<T> commanded;  ///< concurrency of the headings after this step
};

template <typename T>
class SteeringTransient {
 public:
  void reset() {
    pid_.reset();
    last_mode_ = TransientMode::Idle;
    last_reference_ = 0xFF;
  }

  /// One control tick. beta[i]: measured steering angles [rad]; target[i]
  /// from module_targets(); dt [s] > 0.
  TransientOutput<T> step(const ShapeGeometry<T>& g, const T beta[kModuleCount],
                          const ModuleTarget<T> target[kModuleCount], T dt, const RobotParams<T>& p) {
    const T zero = static_cast<T>(0);
    TransientOutput<T> out;
    T phi[kModuleCount], phi_d[kModuleCount];
    bool use[kModuleCount];
    uint8_t moving = 0;
    uint8_t m = 0;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      out.beta_error[i] = sm::wrap_pi(target[i].beta_d - beta[i]);
      out.beta_dot[i] = zero;
      phi[i] = beta[i] + g.alpha[i];
      phi_d[i] = target[i].beta_d + g.alpha[i];
      use[i] = target[i].moving;
      if (use[i]) {
        if (moving == 0 || sm::abs(out.beta_error[i]) > sm::abs(out.beta_error[m])) m = i;
        ++moving;
      }
    }
    out.reference = m;
    out.lambda_num = static_cast<T>(1);
    out.lambda_den = static_cast<T>(1);
    const PidGains<T> gains = {p.steer_kp, p.steer_ki, p.steer_kd, p.steer_integral_max};
    const T step_max = p.steer_rate_max * dt;

    if (moving == 0) {
      out.mode = TransientMode::Idle;
      pid_.reset();
    } else if (spread_mod_pi(phi, use) <= p.parallel_tolerance &&
               spread_mod_pi(phi_d, use) <= p.parallel_tolerance) {
      out.mode = TransientMode::Parallel;
      if (last_mode_ != TransientMode::Parallel) pid_.reset();
      T gamma_e = zero;
      for (uint8_t i = 0; i < kModuleCount; ++i) {
        if (use[i]) gamma_e += out.beta_error[i] / static_cast<T>(moving);
      }
      const T common = limit_step(pid_.step(gamma_e, dt, gains) * dt, gamma_e, step_max);
      for (uint8_t i = 0; i < kModuleCount; ++i) {
        if (!use[i]) continue;
        const T own = limit_step(p.steer_kp * (out.beta_error[i] - gamma_e) * dt,
                                 out.beta_error[i] - gamma_e, step_max);
        out.beta_dot[i] = sm::clamp(common + own, -step_max, step_max) / dt;
      }
    } else {
      if (last_mode_ == TransientMode::Idle || last_mode_ == TransientMode::Parallel ||
          last_reference_ != m) {
        pid_.reset();
      }
      const T em = out.beta_error[m];
      const T dm = limit_step(pid_.step(em, dt, gains) * dt, em, step_max);
      const T f = (em == zero) ? static_cast<T>(1) : dm / em;  // progress, in [0, 1]
      const bool use_desired = sm::abs(sm::sin(static_cast<T>(2) * phi_d[m])) >=
                               sm::abs(sm::sin(static_cast<T>(2) * phi[m]));
      out.mode = use_desired ? TransientMode::LambdaDesired : TransientMode::LambdaCurrent;
      const T ref = use_desired ? phi_d[m] : phi[m];
      const T next = phi[m] + dm;
      // lambda = tan(next) / tan(ref) = N / D.
      const T num = sm::sin(next) * sm::cos(ref);
      const T den = sm::cos(next) * sm::sin(ref);
      out.lambda_num = num;
      out.lambda_den = den;
      const bool degenerate = sm::abs(num) + sm::abs(den) < static_cast<T>(1e-9);
      for (uint8_t i = 0; i < kModuleCount; ++i) {
        if (!use[i]) continue;
        T di;
        if (i == m) {
          di = dm;
        } else {
          T d_lambda = dm;
          if (!degenerate) {
            const T base = use_desired ? phi_d[i] : phi[i];
            const T psi = sm::atan2(num * sm::sin(base), den * sm::cos(base));
            d_lambda = sm::wrap_half_pi(psi - phi[i]);
          }
          di = (static_cast<T>(1) - f) * d_lambda + f * out.beta_error[i];
        }
        out.beta_dot[i] = sm::clamp(di, -step_max, step_max) / dt;
      }
    }
    last_mode_ = out.mode;
    last_reference_ = m;

    T phi_next[kModuleCount];
    for (uint8_t i = 0; i < kModuleCount; ++i) phi_next[i] = phi[i] + out.beta_dot[i] * dt;
    out.commanded = normals_concurrency(g, phi_next, use);
    return out;
  }

  /// Largest spread of the headings phi[i] (modulo pi) over the used modules [rad].
  static T spread_mod_pi(const T phi[kModuleCount], const bool use[kModuleCount]) {
    T lo = static_cast<T>(0), hi = static_cast<T>(0);
    bool first = true;
    T base = static_cast<T>(0);
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (!use[i]) continue;
      if (first) {
        base = phi[i];
        first = false;
        continue;
      }
      const T d = sm::wrap_half_pi(phi[i] - base);
      lo = sm::min(lo, d);
      hi = sm::max(hi, d);
    }
    return hi - lo;
  }

 private:
  /// Clamps a proposed step to +-step_max and never past the remaining error.
  static T limit_step(T proposed, T remaining, T step_max) {
    T s = sm::clamp(proposed, -step_max, step_max);
    if (remaining >= static_cast<T>(0)) {
      s = sm::clamp(s, static_cast<T>(0), remaining);
    } else {
      s = sm::clamp(s, remaining, static_cast<T>(0));
    }
    return s;
  }

  Pid<T> pid_;
  TransientMode last_mode_ = TransientMode::Idle;
  uint8_t last_reference_ = 0xFF;
};

}  // namespace htetro
