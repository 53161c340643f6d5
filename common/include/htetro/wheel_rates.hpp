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
  T left[kModuleCount];   ///< left wheel rate, positive drives forward [rad/s]
  T right[kModuleCount];  ///< right wheel rate, positive drives forward [rad/s]
  T propulsion_scale;     ///< the common scale s applied to propulsion, (0, 1]
  bool steering_saturated;  ///< steering alone exceeded the limit and was scaled
};

/// Wheel rates from module speeds v[i] [m/s], steering rates beta_dot[i]
/// [rad/s] and the body yaw rate omega [rad/s], within p.wheel_rate_max.
template <typename T>
WheelRates<T> constrained_wheel_rates(const T v[kModuleCount], const T beta_dot[kModuleCount], T omega,
                                      const RobotParams<T>& p) {
  const T zero = static_cast<T>(0);
  const T one = static_cast<T>(1);
  const T w = p.wheel_rate_max;
  const T k = p.wheel_to_centre / p.wheel_radius;
  T prop_l[kModuleCount], prop_r[kModuleCount], steer[kModuleCount];
  T steer_peak = zero;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    prop_l[i] = v[i] / p.wheel_radius - k * omega;
    prop_r[i] = v[i] / p.wheel_radius + k * omega;
    steer[i] = k * beta_dot[i];  // right wheel +, left wheel -
    steer_peak = sm::max(steer_peak, sm::abs(steer[i]));
  }
  WheelRates<T> out;
  out.steering_saturated = steer_peak > w;
  const T steer_scale = out.steering_saturated ? w / steer_peak : one;
  T s = one;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    const T st = steer[i] * steer_scale;
    // Wheel = s P + S with S = -st (left) or +st (right); need |s P + S| <= w.
    const T pl = prop_l[i];
    const T pr = prop_r[i];
    if (pl != zero) s = sm::min(s, (w - sm::sign_nonneg(pl) * -st) / sm::abs(pl));
    if (pr != zero) s = sm::min(s, (w - sm::sign_nonneg(pr) * st) / sm::abs(pr));
  }
  s = sm::clamp(s, zero, one);
  out.propulsion_scale = s;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    const T st = steer[i] * steer_scale;
    out.left[i] = sm::clamp(s * prop_l[i] - st, -w, w);
    out.right[i] = sm::clamp(s * prop_r[i] + st, -w, w);
  }
  return out;
}

}  // namespace htetro
