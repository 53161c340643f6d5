// Wheel-rate units: rad/s of the wheel <-> RoboClaw QPPS (quadrature
// pulses per second of the motor encoder).
//
//   counts_per_wheel_rev = encoder counts per motor revolution (quadrature,
//                          x4) * gear ratio (motor revolutions per wheel rev)
//   qpps  = omega [rad/s] * counts_per_wheel_rev / (2 pi), rounded to nearest
//   omega = qpps * 2 pi / counts_per_wheel_rev
// The result saturates at +-kQppsLimit.
//
// The tick's path is integer: wheel rates in mrad/s (app/supervisor.hpp
// WheelRates) times a QppsScale computed once per motor configuration
// (qpps_scale(), float at configuration time only): two 16x32-bit
// multiplies, no float, no division (mrad_s_to_qpps()).
#pragma once

#include <stdint.h>

#include "htetro/fixed/fixed_math.hpp"  // mul16

namespace htetro {
namespace fw {

constexpr int32_t kQppsLimit = 2000000000;

int32_t rad_s_to_qpps(float omega_rad_s, float counts_per_wheel_rev);
/// QPPS per rad/s of the wheel: counts_per_wheel_rev / (2 pi), by a multiply.
inline float qpps_per_rad_s(float counts_per_wheel_rev) {
  return counts_per_wheel_rev * 0.15915494309189535f;
}
/// rad_s_to_qpps with the factor of qpps_per_rad_s computed once (the
/// per-tick path: one multiply, no division, a rounding, a saturation).
int32_t rad_s_to_qpps_scaled(float omega_rad_s, float qpps_per_rad);
float qpps_to_rad_s(int32_t qpps, float counts_per_wheel_rev);

/// QPPS per mrad/s = whole + frac / 2^16; |mrad| >= sat_mrad saturates.
struct QppsScale {
  uint32_t whole;
  uint16_t frac;
  uint16_t sat_mrad;  ///< 32768 (never) unless the product can pass kQppsLimit
};
QppsScale qpps_scale(float counts_per_wheel_rev);
/// mrad [mrad/s] -> QPPS, rounded to nearest (within one count of the exact
/// product), saturated at +-kQppsLimit.
/// The products by inline 16 x 16 multiplies (fixed::mul16; the plain
/// expressions are library calls on the AVR, sixteen a tick); exact, the
/// same value as a * whole + ((a * frac + 2^15) >> 16).
HTETRO_FIXED_INLINE int32_t mrad_s_to_qpps(int16_t mrad, const QppsScale& s) {
  const uint16_t a = static_cast<uint16_t>(mrad < 0 ? -static_cast<int32_t>(mrad) : mrad);
  if (a >= s.sat_mrad) return mrad < 0 ? -kQppsLimit : kQppsLimit;
  uint32_t q = fixed::mul16(a, static_cast<uint16_t>(s.whole)) + ((fixed::mul16(a, s.frac) + 0x8000u) >> 16);
  // The high half of the scale is zero for any real motor (< 65,536 QPPS
  // per mrad/s): its multiply only when it is not.
  const uint16_t whole_hi = static_cast<uint16_t>(s.whole >> 16);
  if (whole_hi) q += fixed::mul16(a, whole_hi) << 16;
  return mrad < 0 ? -static_cast<int32_t>(q) : static_cast<int32_t>(q);
}

}  // namespace fw
}  // namespace htetro
