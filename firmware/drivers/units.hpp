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
float qpps_to_rad_s(int32_t qpps, float counts_per_wheel_rev);

}  // namespace fw
}  // namespace htetro
