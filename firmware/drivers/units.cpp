#include "drivers/units.hpp"

#include "htetro/scalar_math.hpp"

namespace htetro {
namespace fw {

int32_t rad_s_to_qpps(float omega_rad_s, float counts_per_wheel_rev) {
  return rad_s_to_qpps_scaled(omega_rad_s, qpps_per_rad_s(counts_per_wheel_rev));
}

int32_t rad_s_to_qpps_scaled(float omega_rad_s, float qpps_per_rad) {
  const float q = omega_rad_s * qpps_per_rad;
  if (!(q == q)) return 0;  // NaN
  if (q >= static_cast<float>(kQppsLimit)) return kQppsLimit;
  if (q <= -static_cast<float>(kQppsLimit)) return -kQppsLimit;
  return static_cast<int32_t>(q >= 0.0f ? q + 0.5f : q - 0.5f);
}

float qpps_to_rad_s(int32_t qpps, float counts_per_wheel_rev) {
  return static_cast<float>(qpps) * (2.0f * sm::pi<float>()) / counts_per_wheel_rev;
}

QppsScale qpps_scale(float counts_per_wheel_rev) {
  const float per_mrad = qpps_per_rad_s(counts_per_wheel_rev) * 1e-3f;
  QppsScale s = {0, 0, 32768};
  if (!(per_mrad > 0.0f)) return s;  // NaN, zero or negative: every rate sends 0
  if (per_mrad * 32767.0f >= static_cast<float>(kQppsLimit)) {
    s.sat_mrad = static_cast<uint16_t>(static_cast<float>(kQppsLimit) / per_mrad);
  }
  // The fraction truncated (< 2^-16 per mrad/s: under 0.5 count at 32,767 mrad/s).
  s.whole = static_cast<uint32_t>(per_mrad);
  s.frac = static_cast<uint16_t>((per_mrad - static_cast<float>(s.whole)) * 65536.0f);
  return s;
}

}  // namespace fw
}  // namespace htetro
