// The body twist and its ICR form, and conversions both ways.
//
// Body twist (v_x, v_y, omega): velocity of the centroid O_b in F_b [m/s] and
// yaw rate [rad/s]. ICR form (paper section III-A): driving angle gamma in
// [-pi/2, pi/2], signed speed V = sign(v_x) |v| (eq. eqV, sign(0) = +1), and
// the yaw rate omega. The centroid moves along (cos gamma, sin gamma) at V;
// the ICR is at R (-sin gamma, cos gamma) with R = V / omega (eq. radius),
// i.e. the radius is measured to the left of the driving direction.
// (Erratum E4: the paper's "ICR at polar (R_d, gamma_d)" is not what its
// eq. (betaCal) computes; the project's convention is the one above.)
#pragma once

#include "htetro/scalar_math.hpp"
#include "htetro/shape.hpp"

namespace htetro {

template <typename T>
struct BodyTwist {
  T vx;     ///< centroid velocity along body x [m/s]
  T vy;     ///< centroid velocity along body y [m/s]
  T omega;  ///< yaw rate theta_dot, CCW positive [rad/s]
};

template <typename T>
struct IcrForm {
  T gamma;  ///< driving angle in F_b, in [-pi/2, pi/2] [rad]
  T speed;  ///< signed centroid speed V [m/s]
  T omega;  ///< yaw rate [rad/s]

  /// True when the ICR is at infinity (omega == 0: pure translation).
  bool is_translation() const { return omega == static_cast<T>(0); }
  /// Signed radius R = V / omega [m]; only valid when !is_translation().
  T radius() const { return speed / omega; }
  /// ICR position in F_b [m]; only valid when !is_translation().
  Vec2<T> icr() const {
    const T r = radius();
    return {-r * sm::sin(gamma), r * sm::cos(gamma)};
  }
};

/// Twist -> ICR form. gamma in [-pi/2, pi/2]; V carries the sign (paper's
/// sign(X_dot_d) trick). Zero velocity gives gamma = 0, V = 0.
template <typename T>
IcrForm<T> to_icr_form(const BodyTwist<T>& t) {
  const T zero = static_cast<T>(0);
  IcrForm<T> f;
  f.omega = t.omega;
  if (t.vx == zero && t.vy == zero) {
    f.gamma = zero;
    f.speed = zero;
    return f;
  }
  const T s = sm::sign_nonneg(t.vx);
  f.gamma = sm::atan2(s * t.vy, s * t.vx);  // in [-pi/2, pi/2]
  f.speed = s * sm::hypot(t.vx, t.vy);
  return f;
}

/// ICR form -> twist.
template <typename T>
BodyTwist<T> to_twist(const IcrForm<T>& f) {
  return {f.speed * sm::cos(f.gamma), f.speed * sm::sin(f.gamma), f.omega};
}

/// ICR given as a point c in F_b [m] and the yaw rate omega [rad/s] -> twist.
/// A rigid body rotating about c: v(O_b) = omega z x (O_b - c).
template <typename T>
BodyTwist<T> twist_from_icr_point(Vec2<T> c, T omega) {
  return {omega * c.y, -omega * c.x, omega};
}

/// Velocity of a point p of the body [m] under twist t, in F_b [m/s].
template <typename T>
Vec2<T> point_velocity(const BodyTwist<T>& t, Vec2<T> p) {
  return {t.vx - t.omega * p.y, t.vy + t.omega * p.x};
}

}  // namespace htetro
