// The constrained velocity controller (paper section III-C, eqs.
// (vicalculation), (driverate), the adaptive k_p; errata E1, E2, E9).
//
// Each module is a differential pair: with both wheels positive forward,
//   w_L = (v_i - d (omega + beta_dot_i)) / r_w
//   w_R = (v_i + d (omega + beta_dot_i)) / r_w
// where omega is the body yaw rate (fed forward, E2) and beta_dot_i the
// steering rate against the chassis. Split each wheel rate into a propulsion
// part P = (v_i -+ d omega)/r_w and a steering part S = -+ d beta_dot_i / r_w.
// One common scale s in [0, 1] multiplies every propulsion part (E9: one
// scale for all eight wheels, not one per module) so that |s P + S| <= w_max
// for every wheel. Scaling v_i and omega together keeps the ICR; steering
// rates are not scaled. If the steering parts alone exceed the limit (only
// when steer_rate_max is inconsistent with wheel_rate_max) they are scaled
// down too and `steering_saturated` is set.
#pragma once

#include "htetro/params.hpp"
#include "htetro/scalar_math.hpp"
#include "htetro/shape.hpp"

namespace htetro {

template <typename T>
struct WheelRates {
  T left[kModuleCount];     ///< left wheel rate, positive drives forward [rad/s]
  T right[kModuleCount];    ///< right wheel rate, positive drives forward [rad/s]
  T propulsion_scale;       ///< the common scale s applied to propulsion, (0, 1]
  bool steering_saturated;  ///< steering alone exceeded the limit and was scaled
};

/// The firmware supervisor's wheel slew limit (firmware/app/supervisor.hpp,
/// limit_outputs) as the core sees it: the wheel rates the supervisor
/// applied on the last tick [rad/s] and the largest change of any wheel it
/// passes this tick (wheel_accel_max dt) [rad/s]. A set of wheel rates
/// within step of the last one reaches the wheels unchanged.
template <typename T>
struct WheelSlew {
  T left[kModuleCount];
  T right[kModuleCount];
  T step;
};

/// Wheel rates from module speeds v[i] [m/s], steering rates beta_dot[i]
/// [rad/s] and the body yaw rate omega [rad/s], within p.wheel_rate_max.
template <typename T>
WheelRates<T> constrained_wheel_rates(const T v[kModuleCount], const T beta_dot[kModuleCount], T omega,
                                      const RobotParams<T>& p) {
  const T zero = static_cast<T>(0);
  const T one = static_cast<T>(1);
  const T w = p.wheel_rate_max;
  const T inv_rw = one / p.wheel_radius;
  const T k = p.wheel_to_centre * inv_rw;
  const T k_omega = k * omega;
  T prop_l[kModuleCount], prop_r[kModuleCount], steer[kModuleCount];
  T steer_peak = zero;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    const T vi = v[i] * inv_rw;
    prop_l[i] = vi - k_omega;
    prop_r[i] = vi + k_omega;
    steer[i] = k * beta_dot[i];  // right wheel +, left wheel -
    steer_peak = sm::max(steer_peak, sm::abs(steer[i]));
  }
  WheelRates<T> out;
  bool finite = sm::is_finite(k_omega);
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    finite = finite && sm::is_finite(prop_l[i]) && sm::is_finite(prop_r[i]) && sm::is_finite(steer[i]);
  }
  if (!finite) {
    // A non-finite (or overflowing) speed, steering rate or yaw rate: stop all wheels.
    for (uint8_t i = 0; i < kModuleCount; ++i) out.left[i] = out.right[i] = zero;
    out.propulsion_scale = zero;
    out.steering_saturated = false;
    return out;
  }
  out.steering_saturated = steer_peak > w;
  const T steer_scale = out.steering_saturated ? w / steer_peak : one;
  // s = min(1, min over wheels of (w - sign(P) S) / |P|), kept as a ratio
  // num/den and compared by cross-multiplication: one division in all.
  T num = one, den = one;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    steer[i] *= steer_scale;
    const T pl = prop_l[i], pr = prop_r[i];
    // Left wheel = s P - st, right wheel = s P + st.
    const T nl = w + sm::sign_nonneg(pl) * steer[i], dl = sm::abs(pl);
    const T nr = w - sm::sign_nonneg(pr) * steer[i], dr = sm::abs(pr);
    if (dl > zero && nl * den < num * dl) {
      num = nl;
      den = dl;
    }
    if (dr > zero && nr * den < num * dr) {
      num = nr;
      den = dr;
    }
  }
  const T s = sm::clamp(num / den, zero, one);
  out.propulsion_scale = s;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    out.left[i] = sm::clamp(s * prop_l[i] - steer[i], -w, w);
    out.right[i] = sm::clamp(s * prop_r[i] + steer[i], -w, w);
  }
  return out;
}

}  // namespace htetro
