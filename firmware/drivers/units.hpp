// Wheel-rate units: rad/s of the wheel <-> RoboClaw QPPS (quadrature
// pulses per second of the motor encoder).
//
//   counts_per_wheel_rev = encoder counts per motor revolution (quadrature,
//                          x4) * gear ratio (motor revolutions per wheel rev)
//   qpps  = omega [rad/s] * counts_per_wheel_rev / (2 pi), rounded to nearest
//   omega = qpps * 2 pi / counts_per_wheel_rev
// The result saturates at +-kQppsLimit.
#pragma once

#include <stdint.h>

namespace htetro {
namespace fw {

constexpr int32_t kQppsLimit = 2000000000;

int32_t rad_s_to_qpps(float omega_rad_s, float counts_per_wheel_rev);
/// QPPS per rad/s of the wheel: counts_per_wheel_rev / (2 pi), by a multiply.
inline float qpps_per_rad_s(float counts_per_wheel_rev) { return counts_per_wheel_rev * 0.15915494309189535f; }
/// rad_s_to_qpps with the factor of qpps_per_rad_s computed once (the
/// per-tick path: one multiply, no division, a rounding, a saturation).
int32_t rad_s_to_qpps_scaled(float omega_rad_s, float qpps_per_rad);
float qpps_to_rad_s(int32_t qpps, float counts_per_wheel_rev);

}  // namespace fw
}  // namespace htetro
