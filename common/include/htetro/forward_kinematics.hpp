// Forward kinematics (paper eq. (foward_kinematics)): the body twist that
// best explains the measured module velocities, by least squares.
//
// Module i at p_i = (x_i, y_i) with wheel heading phi_i (F_b) and speed v_i
// gives two equations for the twist (v_x, v_y, omega):
//   v_x - omega y_i = v_i cos phi_i,   v_y + omega x_i = v_i sin phi_i.
// The 8x3 system A xi = b is solved through its 3x3 normal equations in
// closed form (no Eigen; runs on the AVR). This is the pseudo-inverse the
// paper names; note its printed G third row, p_i^perp / (4 |p_i|^2), averages
// per-module yaw estimates instead and is not the least-squares solution.
#pragma once

#include "htetro/scalar_math.hpp"
#include "htetro/shape.hpp"
#include "htetro/twist.hpp"

namespace htetro {

/// Least-squares body twist from module headings phi[i] [rad, F_b] and
/// signed speeds v[i] [m/s]. Returns false (and a zero twist) when the
/// geometry is degenerate (all axes at one point).
template <typename T>
bool forward_kinematics(const ShapeGeometry<T>& g, const T phi[kModuleCount], const T v[kModuleCount],
                        BodyTwist<T>* out) {
  const T zero = static_cast<T>(0);
  const T n = static_cast<T>(kModuleCount);
  T sx = zero, sy = zero, q = zero, a0 = zero, a1 = zero, a2 = zero;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    const T a = v[i] * sm::cos(phi[i]);
    const T b = v[i] * sm::sin(phi[i]);
    const T x = g.axis[i].x;
    const T y = g.axis[i].y;
    sx += x;
    sy += y;
    q += x * x + y * y;
    a0 += a;
    a1 += b;
    a2 += x * b - y * a;
  }
  // Normal equations [[n,0,-sy],[0,n,sx],[-sy,sx,q]] xi = [a0,a1,a2]:
  // eliminate v_x, v_y, then omega (sx = sy = 0 for a centred shape).
  const T schur = q - (sx * sx + sy * sy) / n;
  if (!(schur > static_cast<T>(1e-12))) {
    *out = {zero, zero, zero};
    return false;
  }
  const T omega = (a2 + (sy * a0 - sx * a1) / n) / schur;
  *out = {(a0 + sy * omega) / n, (a1 - sx * omega) / n, omega};
  if (!sm::is_finite(out->vx) || !sm::is_finite(out->vy) || !sm::is_finite(omega)) {
    *out = {zero, zero, zero};  // non-finite or overflowing headings/speeds
    return false;
  }
  return true;
}

/// Module speed along its heading from its wheel rates [rad/s] (erratum E1):
/// v = r_w (w_L + w_R) / 2 [m/s].
template <typename T>
T module_speed_from_wheels(T wheel_left, T wheel_right, T wheel_radius) {
  return wheel_radius * (wheel_left + wheel_right) / static_cast<T>(2);
}

/// Module yaw rate in the world from its wheel rates (E1, E2):
/// r_w (w_R - w_L) / (2 d) [rad/s] = theta_dot + beta_dot.
template <typename T>
T module_yaw_rate_from_wheels(T wheel_left, T wheel_right, T wheel_radius, T wheel_to_centre) {
  return wheel_radius * (wheel_right - wheel_left) / (static_cast<T>(2) * wheel_to_centre);
}

}  // namespace htetro
