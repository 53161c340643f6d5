// Layer 2 (paper section III-B): per-module steering target and speed.
//
// For module i at p_i = (x_i, y_i) in F_b, the desired module velocity is the
// rigid-body velocity of its steering axis, u_i = (v_x - omega y_i,
// v_y + omega x_i) (erratum E3: no arctan, no division by sin beta_d).
// The wheel heading in F_b is phi_i = beta_i + alpha_i, and the target is
//   phi_i,d = atan2(u_iy, u_ix)            (heading _|_ (ICR - p_i), erratum E4)
//   beta_i,d = phi_i,d - alpha_i          (eq. betaCal, corrected)
//   v_i,d = |u_i| = r_i theta_dot          (eq. vicalculation, E10)
// The signed radius r_i places the ICR at p_i + r_i n_i, with n_i the left
// normal (-sin phi_i, cos phi_i) of the wheel heading, so v_i = r_i omega.
//
// A differential module may drive either way, so the target heading is taken
// modulo pi: of phi_d and phi_d + pi, the one nearer the current heading is
// chosen (with hysteresis) and the speed's sign follows.
#pragma once

#include "htetro/params.hpp"
#include "htetro/scalar_math.hpp"
#include "htetro/shape.hpp"
#include "htetro/twist.hpp"

namespace htetro {

template <typename T>
struct ModuleTarget {
  T beta_d;     ///< desired steering angle, relative to the module's chassis, (-pi, pi] [rad]
  T speed;      ///< desired signed module speed along the wheel heading [m/s]
  Vec2<T> dir;  ///< unit vector of the target heading phi_d = beta_d + alpha in F_b
  bool moving;  ///< false when |u_i| < speed_epsilon: no heading is defined, hold the angle
};

/// Steering target for one module. beta_now [rad] is the current steering
/// angle; flip_hysteresis [rad] widens the +-pi/2 boundary at which the target
/// heading switches between phi_d and phi_d + pi (0 gives the nearest one).
template <typename T>
ModuleTarget<T> module_target(const BodyTwist<T>& t, Vec2<T> axis, T alpha, T beta_now, T speed_epsilon,
                              T flip_hysteresis = static_cast<T>(0)) {
  const Vec2<T> u = point_velocity(t, axis);
  const T speed = sm::hypot(u.x, u.y);
  ModuleTarget<T> m;
  // Hold (no heading defined) below speed_epsilon, at exactly zero speed
  // (speed_epsilon = 0 at the ICR), and for a non-finite request.
  if (!(speed >= speed_epsilon && speed > static_cast<T>(0) && sm::is_finite(speed))) {
    m.beta_d = sm::is_finite(beta_now) ? sm::wrap_pi(beta_now) : static_cast<T>(0);
    m.speed = static_cast<T>(0);
    m.dir = {static_cast<T>(1), static_cast<T>(0)};
    m.moving = false;
    return m;
  }
  const T inv = static_cast<T>(1) / speed;
  const T beta_fwd = sm::wrap_pi(sm::atan2(u.y, u.x) - alpha);
  const T err = sm::wrap_pi(beta_fwd - beta_now);
  const T half = sm::pi<T>() / static_cast<T>(2);
  const bool reverse = sm::abs(err) > half + flip_hysteresis;
  m.beta_d = reverse ? sm::wrap_pi(beta_fwd + sm::pi<T>()) : beta_fwd;
  m.speed = reverse ? -speed : speed;
  m.dir = reverse ? Vec2<T>{-u.x * inv, -u.y * inv} : Vec2<T>{u.x * inv, u.y * inv};
  m.moving = true;
  return m;
}

/// Signed radius r_i [m] of a module with wheel heading phi [rad, F_b] about
/// the ICR c [m]: the ICR is at p + r n, n = (-sin phi, cos phi). Exact when
/// the heading is perpendicular to (c - p).
template <typename T>
T signed_radius(Vec2<T> axis, T phi, Vec2<T> icr) {
  return (icr.x - axis.x) * -sm::sin(phi) + (icr.y - axis.y) * sm::cos(phi);
}

/// All four targets for a shape.
template <typename T>
void module_targets(const BodyTwist<T>& t, const ShapeGeometry<T>& g, const T beta_now[kModuleCount],
                    T speed_epsilon, T flip_hysteresis, ModuleTarget<T> out[kModuleCount]) {
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    out[i] = module_target(t, g.axis[i], g.alpha[i], beta_now[i], speed_epsilon, flip_hysteresis);
  }
}

}  // namespace htetro
