// Conversions the fixed-point core's tests share: the fixed formats
// (htetro/fixed/fixed_math.hpp) read back in double, for comparing a fixed
// tick with the double reference.
#pragma once

#include <stdint.h>

#include "htetro/fixed/fixed_math.hpp"

namespace htetro {
namespace fixed_test {

constexpr double kPi = 3.14159265358979323846;
/// The accuracy contract on steering angles: 0.05 degree [rad].
constexpr double kSteerTol = 0.05 * kPi / 180.0;

/// A binary angle (2^32 = one turn) in rad, in [0, 2 pi).
inline double angle_rad(fixed::Angle a) {
  return static_cast<double>(a) * (2.0 * kPi / 4294967296.0);
}
/// A Q16 value.
inline double q16(int32_t q) {
  return static_cast<double>(q) / 65536.0;
}
/// a wrapped into (-pi, pi] [rad].
inline double wrap(double a) {
  while (a > kPi) a -= 2.0 * kPi;
  while (a <= -kPi) a += 2.0 * kPi;
  return a;
}

}  // namespace fixed_test
}  // namespace htetro
