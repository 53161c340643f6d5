// Layer 1 (paper section III-A): from the pose error, the desired ICR.
//
//   position error in F_b                    eq. (error)
//   gamma_d = atan(Y_dot_d / X_dot_d), in [-pi/2, pi/2], V = sign(X_dot_d)|v|  eq. (eqV)
//   theta_dot_d = k theta_e (capped at yaw_rate_max)
//   R_d = R_max tanh(V / (theta_dot_d R_max))                     eq. (alterradius)
//   omega = V / R_d  (the twist that rotates about ICR_d at speed V; eq. vicalculation, E10)
//
// Erratum E8: eq. (alterradius) divides by zero at theta_dot_d = 0. Here the
// argument's limit is taken explicitly: R_d -> sign(V) sign(theta_dot_d) R_max,
// with sign(0) = +1, so omega -> |V| / R_max sign(..). With R_max chosen from
// the encoder resolution (params.hpp) that residual yaw rate is below what the
// steering can resolve. V = 0 gives rotation in place, omega = theta_dot_d.
#pragma once

#include "htetro/params.hpp"
#include "htetro/pose.hpp"
#include "htetro/scalar_math.hpp"
#include "htetro/twist.hpp"

namespace htetro {

template <typename T>
struct IcrCommand {
  T gamma_d;           ///< desired driving angle in F_b, [-pi/2, pi/2] [rad]
  T speed;             ///< signed centroid speed V [m/s]
  T theta_dot_d;       ///< k theta_e, capped [rad/s]
  T radius_d;          ///< R_d of eq. (alterradius), |R_d| <= R_max; 0 for rotation in place [m]
  BodyTwist<T> twist;  ///< the equivalent body twist (v_x, v_y, omega)
};

// world_to_body (eq. (error)): htetro/pose.hpp.

/// R_d of eq. (alterradius) with the theta_dot_d -> 0 limit (E8) [m].
/// speed V [m/s], theta_dot_d [rad/s], radius_max [m].
template <typename T>
T capped_radius(T speed, T theta_dot_d, T radius_max) {
  const T zero = static_cast<T>(0);
  if (speed == zero) return zero;
  const T den = theta_dot_d * radius_max;
  // |x| = |V / den| > 20: tanh(x) == sign(x) to double precision.
  if (sm::abs(den) * static_cast<T>(20) < sm::abs(speed)) {
    return radius_max * sm::sign_nonneg(speed) * sm::sign_nonneg(theta_dot_d);
  }
  return radius_max * sm::tanh(speed / den);
}

/// Layer 1 from a desired centroid velocity in F_b [m/s] and the orientation
/// error theta_e = theta_d - theta [rad].
template <typename T>
IcrCommand<T> locate_icr(Vec2<T> velocity_d_body, T theta_e, const RobotParams<T>& p) {
  IcrCommand<T> c;
  const IcrForm<T> f = to_icr_form(BodyTwist<T>{velocity_d_body.x, velocity_d_body.y, static_cast<T>(0)});
  c.gamma_d = f.gamma;
  c.speed = f.speed;
  c.theta_dot_d = sm::clamp(p.k_theta * sm::wrap_pi(theta_e), -p.yaw_rate_max, p.yaw_rate_max);
  c.radius_d = capped_radius(c.speed, c.theta_dot_d, p.radius_max);
  const T omega = (c.radius_d == static_cast<T>(0)) ? c.theta_dot_d : c.speed / c.radius_d;
  c.twist = to_twist(IcrForm<T>{c.gamma_d, c.speed, omega});
  if (!sm::is_finite(c.twist.vx) || !sm::is_finite(c.twist.vy) || !sm::is_finite(c.twist.omega)) {
    // Non-finite or overflowing request: the command is to stand still.
    const T zero = static_cast<T>(0);
    c.gamma_d = zero;
    c.speed = zero;
    c.theta_dot_d = zero;
    c.radius_d = zero;
    c.twist = {zero, zero, zero};
  }
  return c;
}

/// Layer 1 read literally: gamma_d = atan(Y_e / X_e) from the position error
/// in F_b [m], the speed from a proportional gain k_pos [1/s] capped at
/// speed_max [m/s].
template <typename T>
IcrCommand<T> locate_icr_from_error(Vec2<T> error_body, T theta_e, T k_pos, T speed_max,
                                    const RobotParams<T>& p) {
  const T n = sm::hypot(error_body.x, error_body.y);
  const T speed = sm::min(k_pos * n, speed_max);
  Vec2<T> v = {static_cast<T>(0), static_cast<T>(0)};
  if (n > static_cast<T>(0) && sm::is_finite(n)) v = {speed * (error_body.x / n), speed * (error_body.y / n)};
  return locate_icr(v, theta_e, p);
}

/// Speeds of the paper's equivalent differential drive (eq. eqV) [m/s], for
/// the two extreme modules span = L(M, gamma) [m] apart. Erratum E12: eqV as
/// printed (V -+ L theta_dot) puts the wheels L apart from the centre and
/// slows the outer wheel; with wheels at +-L/2 and CCW positive,
/// right = V + (L/2) theta_dot, left = V - (L/2) theta_dot, so that eq. (radius)
/// R = (L/2)(v_r + v_l)/(v_r - v_l) = V / theta_dot holds.
template <typename T>
struct EquivalentWheels {
  T right;
  T left;
};

template <typename T>
EquivalentWheels<T> equivalent_wheels(T speed, T span, T theta_dot_d) {
  const T half = span / static_cast<T>(2);
  return {speed + half * theta_dot_d, speed - half * theta_dot_d};
}

}  // namespace htetro
