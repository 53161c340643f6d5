// Concurrency of the wheel normals (paper eq. (lines) and [A|b]; errata E6, E11).
//
// The line through module i's steering axis p_i perpendicular to its wheel
// heading h_i = (cos phi_i, sin phi_i) is {q : (q - p_i) . h_i = 0}. When all
// lines meet in one point, that point is the ICR and no wheel scrubs. This
// header finds the least-squares intersection
//   q* = argmin sum_i ((q - p_i) . h_i)^2      (2x2 normal equations)
// and reports two non-concurrency residuals:
//   residual_m:   the largest distance from q* to a line [m] (E6's measure);
//   residual_rad: the largest angle between a wheel heading and the heading
//                 that q* asks of it, (-pi/2, pi/2] folded [rad]. It stays
//                 meaningful when q* is far away.
// Parallel lines are concurrent at infinity: when the headings' spread (mod
// pi) is within `parallel_tolerance` [rad] (or the normal matrix is rank 1),
// the result is at_infinity, residual_m is 0 and residual_rad is measured
// against the dominant heading. Without that tolerance, nearly parallel or
// coincident lines (encoder noise on straight driving; shape I driving
// sideways, whose normals all lie on its own axis) would put q* anywhere
// and report meaningless residuals.
#pragma once

#include "htetro/scalar_math.hpp"
#include "htetro/shape.hpp"

namespace htetro {

template <typename T>
struct Concurrency {
  Vec2<T> icr;       ///< least-squares intersection in F_b [m]; undefined when at_infinity
  T residual_m;      ///< max distance from icr to a normal line [m]
  T residual_rad;    ///< max heading error against the heading icr requires [rad]
  bool at_infinity;  ///< the lines are parallel to working precision
  uint8_t lines;     ///< number of lines used
};

/// Largest spread of the headings phi[i] [rad] taken as lines (modulo pi),
/// over the used modules, measured from the first used one [rad].
template <typename T>
T heading_spread(const T phi[kModuleCount], const bool use[kModuleCount]) {
  T lo = static_cast<T>(0), hi = static_cast<T>(0), base = static_cast<T>(0);
  bool first = true;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    if (!use[i]) continue;
    if (first) {
      base = phi[i];
      first = false;
    }
    const T d = sm::wrap_half_pi(phi[i] - base);
    lo = sm::min(lo, d);
    hi = sm::max(hi, d);
  }
  return hi - lo;
}

/// Least-squares ICR of the wheel normals. phi[i]: wheel heading of module i
/// in F_b [rad]; use[i]: whether module i counts (a module at rest does not
/// constrain the ICR).
template <typename T>
Concurrency<T> normals_concurrency(const ShapeGeometry<T>& g, const T phi[kModuleCount],
                                   const bool use[kModuleCount], T parallel_tolerance = static_cast<T>(0)) {
  const T zero = static_cast<T>(0);
  T c[kModuleCount];
  T s[kModuleCount];
  T m00 = zero, m01 = zero, m11 = zero, b0 = zero, b1 = zero;
  Concurrency<T> r;
  r.lines = 0;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    c[i] = sm::cos(phi[i]);
    s[i] = sm::sin(phi[i]);
    if (!use[i]) continue;
    const T hp = c[i] * g.axis[i].x + s[i] * g.axis[i].y;
    m00 += c[i] * c[i];
    m01 += c[i] * s[i];
    m11 += s[i] * s[i];
    b0 += c[i] * hp;
    b1 += s[i] * hp;
    ++r.lines;
  }
  r.residual_m = zero;
  r.residual_rad = zero;
  r.icr = {zero, zero};
  // det(M) = m00 m11 - m01^2 by Lagrange's identity as the sum over pairs of
  // the squared cross products (sin^2 of the angle between two normals):
  // exactly zero for exactly parallel headings, where the difference form
  // cancels to rounding noise in float and reports a made-up ICR.
  T det = zero;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    if (!use[i]) continue;
    for (uint8_t j = static_cast<uint8_t>(i + 1); j < kModuleCount; ++j) {
      if (!use[j]) continue;
      const T cross = c[i] * s[j] - s[i] * c[j];
      det += cross * cross;
    }
  }
  const T trace = m00 + m11;
  const bool finite = sm::is_finite(det) && sm::is_finite(b0) && sm::is_finite(b1);
  // det / trace^2 ~ sin^2(heading spread)/n: 1e-12 ~ a spread of 1e-6 rad.
  r.at_infinity = r.lines < 2 || !finite || !(det > static_cast<T>(1e-12) * trace * trace);
  if (!finite) {
    r.residual_rad = sm::pi<T>() / static_cast<T>(2);  // non-finite headings: the worst line error
    return r;
  }
  if (!r.at_infinity && parallel_tolerance > zero) {
    r.at_infinity = heading_spread(phi, use) <= parallel_tolerance;
  }
  if (r.at_infinity) {
    // The dominant heading is the eigenvector of M with the larger eigenvalue.
    const T mean = sm::atan2(static_cast<T>(2) * m01, m00 - m11) / static_cast<T>(2);
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (use[i]) r.residual_rad = sm::max(r.residual_rad, sm::abs(sm::wrap_half_pi(phi[i] - mean)));
    }
    return r;
  }
  r.icr = {(m11 * b0 - m01 * b1) / det, (m00 * b1 - m01 * b0) / det};
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    if (!use[i]) continue;
    const T dx = r.icr.x - g.axis[i].x;
    const T dy = r.icr.y - g.axis[i].y;
    r.residual_m = sm::max(r.residual_m, sm::abs(dx * c[i] + dy * s[i]));
    // The heading q* asks for is perpendicular to (q* - p_i).
    const T need = sm::atan2(dx, -dy);
    r.residual_rad = sm::max(r.residual_rad, sm::abs(sm::wrap_half_pi(phi[i] - need)));
  }
  return r;
}

}  // namespace htetro
