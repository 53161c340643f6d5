// The core's only door to libm: every transcendental call in the kinematics
// core goes through these overloads, so a faster approximation can replace one
// function for one scalar type without touching the controller code.
//
// Contract: C++14, no C++ standard-library headers (avr-gcc ships none), only
// <math.h>. Angles are radians.
#pragma once

#include <math.h>

namespace htetro {
namespace sm {

// float: avr-libc's hand-written assembly is as fast as any C polynomial on
// the ATmega2560 (measured in simavr: sinf + cosf 3,580 cycles, atan2f 2,931;
// C polynomials of equal accuracy took 3,067 and 3,393), so the float build
// calls libm. Speed comes from calling it less often (see docs/kinematics.md).
inline void sincos(float x, float* s, float* c) {
  *s = ::sinf(x);
  *c = ::cosf(x);
}
inline float sin(float x) {
  return ::sinf(x);
}
inline float cos(float x) {
  return ::cosf(x);
}
inline float tan(float x) {
  return ::tanf(x);
}
inline float atan2(float y, float x) {
  return ::atan2f(y, x);
}
inline float sqrt(float x) {
  return ::sqrtf(x);
}
inline float tanh(float x) {
  return ::tanhf(x);
}
inline float abs(float x) {
  return ::fabsf(x);
}

inline void sincos(double x, double* s, double* c) {
  *s = ::sin(x);
  *c = ::cos(x);
}
inline double sin(double x) {
  return ::sin(x);
}
inline double cos(double x) {
  return ::cos(x);
}
inline double tan(double x) {
  return ::tan(x);
}
inline double atan2(double y, double x) {
  return ::atan2(y, x);
}
inline double sqrt(double x) {
  return ::sqrt(x);
}
inline double tanh(double x) {
  return ::tanh(x);
}
inline double abs(double x) {
  return ::fabs(x);
}

template <typename T>
constexpr T pi() {
  return static_cast<T>(3.14159265358979323846);
}

template <typename T>
constexpr T deg(T degrees) {
  return degrees * pi<T>() / static_cast<T>(180);
}

template <typename T>
constexpr T to_deg(T radians) {
  return radians * static_cast<T>(180) / pi<T>();
}

template <typename T>
constexpr T min(T a, T b) {
  return a < b ? a : b;
}

template <typename T>
constexpr T max(T a, T b) {
  return a > b ? a : b;
}

/// x limited to [lo, hi]; always in range: NaN gives 0 when 0 is in
/// [lo, hi] (a NaN request means "nothing"), else lo.
template <typename T>
constexpr T clamp(T x, T lo, T hi) {
  return x < lo ? lo
                : (x > hi ? hi
                          : (x == x ? x
                                    : (lo <= static_cast<T>(0) && static_cast<T>(0) <= hi ? static_cast<T>(0)
                                                                                          : lo)));
}

/// sign with sign(0) = +1, as the paper's sign(Xdot_d) (eq. eqV).
template <typename T>
constexpr T sign_nonneg(T x) {
  return x < static_cast<T>(0) ? static_cast<T>(-1) : static_cast<T>(1);
}

/// Wraps an angle to (-pi, pi]. Loops at most a few times for sane inputs;
/// inputs beyond +-1e6 rad are reduced with fmod first.
template <typename T>
T wrap_pi(T a) {
  const T two_pi = static_cast<T>(2) * pi<T>();
  if (a > static_cast<T>(1e6) || a < static_cast<T>(-1e6)) a = static_cast<T>(::fmod(a, two_pi));
  while (a > pi<T>()) a -= two_pi;
  while (a <= -pi<T>()) a += two_pi;
  return a;
}

/// Wraps an angle to (-pi/2, pi/2]: the equivalence class of a line direction.
template <typename T>
T wrap_half_pi(T a) {
  const T half = pi<T>() / static_cast<T>(2);
  a = wrap_pi(a);
  if (a > half) a -= pi<T>();
  if (a <= -half) a += pi<T>();
  return a;
}

template <typename T>
bool is_finite(T x) {
  return x == x && x - x == static_cast<T>(0);
}

/// sqrt(x^2 + y^2) without overflow or underflow in the squares (scaled by
/// the larger magnitude); +inf if either is infinite, NaN if either is NaN
/// and neither infinite.
template <typename T>
T hypot(T x, T y) {
  const T ax = abs(x), ay = abs(y);
  const T m = ax > ay ? ax : ay;
  const T n = ax > ay ? ay : ax;
  if (!is_finite(ax) || !is_finite(ay)) {
    if (ax == ax && !is_finite(ax)) return ax;  // +inf
    if (ay == ay && !is_finite(ay)) return ay;
    return ax + ay;  // NaN
  }
  if (m == static_cast<T>(0)) return static_cast<T>(0);
  const T r = n / m;
  return m * sqrt(static_cast<T>(1) + r * r);
}

}  // namespace sm
}  // namespace htetro
